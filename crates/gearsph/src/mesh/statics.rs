//! Static equilibrium of a total-Lagrangian model by Newton's method: the residual is the particles' net force
//! (elastic, hourglass and contact) from the solver's own force evaluation, so the equilibrium is that of the
//! same SPH discretisation and surface contact as a dynamic run. The hub rings are prescribed (their angles
//! fixed); every other particle is free.
//!
//! The tangent stiffness is the sum of the bodies' (elastic and hourglass) and the contact's,
//! `K = K_body + K_contact` ([`TangentMode::Split`]):
//! - `K_body` is assembled once by finite differences of the internal forces with a colouring: the internal
//!   force on a particle depends only on particles within two kernel supports, so every particle of one colour,
//!   all further than twice that apart, is displaced at once, and each changed force is attributed to the one
//!   displaced particle within reach. A colour costs one force evaluation per direction. At the small strains
//!   of a loaded mesh it hardly changes with the load, and a body turned rigidly since it was assembled has the
//!   assembled tangent turned with it, `R K R^T`, so it serves every position.
//! - `K_contact` couples only the particles that carry the surface points in contact: it is built by finite
//!   differences of the contact forces alone ([`TotalLagrangianSolver::contact_accelerations_at`]), displacing
//!   only those particles, at a small part of the cost of a full force evaluation.
//!
//! The symmetric part of the sum is factored by sparse Cholesky (faer; the whole sum by sparse LU for graded
//! models, whose consistency correction leaves the tangent unsymmetric and its symmetric part indefinite) and
//! reused (modified Newton) while the
//! residual falls by 30% per iteration; when it does not, the contact block is rebuilt at the new configuration
//! and the sum factored again, and after repeated stalls with a fresh contact block the body tangent is
//! assembled again too. As the residual is always the full force, the equilibrium does not depend on the
//! tangent, only the path to it. [`TangentMode::Full`] assembles the whole tangent (contact included) by the
//! coloured differences of the full forces every time instead: the reference the split tangent is checked
//! against.

use faer::prelude::*;
use faer::sparse::linalg::solvers::{Llt, Lu, SymbolicLlt, SymbolicLu};
use faer::sparse::{ops, SparseColMat, Triplet};
use sph::total_lagrangian::TotalLagrangianSolver;
use sph::{Kernel, Simulation, Vector};
use std::collections::HashMap;
use std::time::Instant;

/// How a static solve ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticSolution {
    /// Newton iterations (force evaluations besides the tangents').
    pub iterations: usize,
    /// Tangent assemblies by the full-force differences (the body tangent's in [`TangentMode::Split`]).
    pub assemblies: usize,
    /// Contact blocks built ([`TangentMode::Split`]).
    pub contact_blocks: usize,
    /// The residual at the end: the sum of the free particles' net forces over the load, `sum_i |f_i| / F`.
    pub residual: f64,
}

/// Why a static solve failed.
#[derive(Debug, Clone, PartialEq)]
pub enum StaticError {
    /// The tangent could not be factored (a free particle or a free body without support).
    Singular(String),
    /// No convergence within the iterations allowed.
    NotConverged {
        /// Residual reached.
        residual: f64,
    },
}

impl std::fmt::Display for StaticError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StaticError::Singular(why) => write!(f, "the tangent stiffness is singular ({why})"),
            StaticError::NotConverged { residual } => write!(
                f,
                "the static solve did not converge (residual {residual:.3e} of the load)"
            ),
        }
    }
}

/// How the tangent stiffness is built.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TangentMode {
    /// The bodies' tangent assembled once and turned with them, plus the contact's block by differences of the
    /// contact forces alone, rebuilt when the contact changes (the default).
    #[default]
    Split,
    /// The whole tangent by coloured differences of the full forces, assembled again whenever the residual
    /// stalls (the reference: some 30 times the cost).
    Full,
}

/// Time spent in the parts of the static solves, s, and how often.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StaticCost {
    /// Full-force tangent assemblies (the body tangent's in [`TangentMode::Split`]).
    pub assemblies: usize,
    /// Their time, s.
    pub assembly_time: f64,
    /// Contact blocks built.
    pub contact_blocks: usize,
    /// Their time, s.
    pub contact_time: f64,
    /// Cholesky factorisations (with building the matrix).
    pub factorisations: usize,
    /// Their time, s.
    pub factor_time: f64,
    /// Newton iterations.
    pub iterations: usize,
    /// Their time (solve, placement and force evaluation), s.
    pub iteration_time: f64,
}

/// The bodies' tangent: the lower half of its symmetric part, in the frame of each body when it was assembled.
struct BodyTangent {
    matrix: SparseColMat<usize, f64>,
}

/// The static problem: the solver, its free particles and the coupling radii.
pub struct StaticProblem<'a, K: Kernel> {
    solver: &'a mut TotalLagrangianSolver<K, 2>,
    /// Solver indices of the free particles.
    free: Vec<usize>,
    /// Index of each particle among the free ones (`usize::MAX` for a hub particle).
    slot: Vec<usize>,
    /// Cell size of the colouring, m: the smallest particle spacing.
    cell: f64,
    /// Coupling radius of the full forces, m: two kernel supports and the contact's reach.
    reach: f64,
    /// Coupling radius of the internal forces, m: two kernel supports.
    body_reach: f64,
    mode: TangentMode,
    body_tangent: Option<BodyTangent>,
    tangent: Option<Factor>,
    /// The symbolic factorisation of the last tangent ([`TangentMode::Split`]: kept while the body tangent and
    /// the contact block's pattern stay).
    symbolic: Option<Symbolic>,
    /// The tangent is factored whole by LU, not its symmetric part by Cholesky: graded models, whose
    /// zeroth-order consistency correction is not the gradient of an energy, so that the symmetric part of
    /// their tangent need not be positive definite.
    unsymmetric: bool,
    /// The union of the contact blocks' patterns since the contact last moved, zero-valued.
    contact_pattern: Option<SparseColMat<usize, f64>>,
    /// The angle each body has been turned rigidly since the (body) tangent was assembled, rad: the elastic
    /// tangent of a turned body is the assembled one turned with it, `R K R^T`.
    turned: Vec<f64>,
    cost: StaticCost,
}

/// Which forces a finite-difference assembly differences.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Differenced {
    /// Elastic, hourglass and contact.
    Total,
    /// Elastic and hourglass.
    Internal,
}

impl<'a, K: Kernel> StaticProblem<'a, K> {
    /// The problem of `solver` with the hub rings prescribed; `contact_reach` is how far (m) the contact
    /// couples particles of the two bodies.
    pub fn new(
        solver: &'a mut TotalLagrangianSolver<K, 2>,
        contact_reach: f64,
        mode: TangentMode,
    ) -> Self {
        let n = solver.particles().len();
        let mut member = vec![false; n];
        for hub in solver.hubs() {
            for &i in hub.members() {
                member[i as usize] = true;
            }
        }
        let free: Vec<usize> = (0..n).filter(|&i| !member[i]).collect();
        let mut slot = vec![usize::MAX; n];
        for (k, &i) in free.iter().enumerate() {
            slot[i] = k;
        }
        let support = 2.0 * solver.radii().h;
        let smallest = solver
            .smoothing_lengths()
            .map(|h| h.iter().cloned().fold(f64::INFINITY, f64::min))
            .unwrap_or(solver.radii().h);
        let cell = smallest / solver.settings().smoothing_ratio;
        let unsymmetric = smallest < solver.radii().h;
        let bodies = solver.bodies().len();
        StaticProblem {
            solver,
            free,
            slot,
            cell,
            reach: 2.0 * support + contact_reach,
            body_reach: 2.0 * support,
            mode,
            body_tangent: None,
            tangent: None,
            symbolic: None,
            unsymmetric,
            contact_pattern: None,
            turned: vec![0.0; bodies],
            cost: StaticCost::default(),
        }
    }

    /// The solver.
    pub fn solver(&self) -> &TotalLagrangianSolver<K, 2> {
        self.solver
    }

    /// What the solves have cost so far.
    pub fn cost(&self) -> StaticCost {
        self.cost
    }

    /// Turns `body` rigidly by `angle` about `centre` (its hub with it); the tangent turns with it.
    pub fn turn_body(&mut self, body: usize, centre: [f64; 2], angle: f64) {
        self.solver.turn_body(body, centre, angle);
        self.turned[body] += angle;
    }

    /// Drops the factored tangent where only its contact block is to be rebuilt (a new roll position: the
    /// contact has moved along the flanks); the full-force tangent of [`TangentMode::Full`] is kept.
    pub fn contact_moved(&mut self) {
        if self.mode == TangentMode::Split {
            self.tangent = None;
            self.contact_pattern = None;
        }
    }

    /// Rotates each free particle's pair of components by its body's turned angle times `sign`.
    fn rotate_by_body(&self, v: &mut [f64], sign: f64) {
        let body = &self.solver.particles().body;
        for (k, &i) in self.free.iter().enumerate() {
            let a = sign * self.turned[body[i] as usize];
            if a != 0.0 {
                let (s, c) = a.sin_cos();
                let (x, y) = (v[2 * k], v[2 * k + 1]);
                v[2 * k] = c * x - s * y;
                v[2 * k + 1] = s * x + c * y;
            }
        }
    }

    /// Net force of each free particle, interleaved x, y, N/m.
    fn forces(&self) -> Vec<f64> {
        self.forces_of(Differenced::Total)
    }

    /// The total or the internal force of each free particle, interleaved x, y, N/m.
    fn forces_of(&self, which: Differenced) -> Vec<f64> {
        let p = self.solver.particles();
        let a = self.solver.accelerations();
        let mut f = Vec::with_capacity(2 * self.free.len());
        for &i in &self.free {
            let ai = match which {
                Differenced::Total => a[i].total,
                Differenced::Internal => a[i].total - a[i].contact,
            };
            let fi = ai * p.mass[i];
            f.extend([fi[0], fi[1]]);
        }
        f
    }

    /// `sum_i |f_i| / load` over the free particles.
    pub fn residual(&self, load: f64) -> f64 {
        let f = self.forces();
        f.chunks(2).map(|c| c[0].hypot(c[1])).sum::<f64>() / load
    }

    /// The lower half of the symmetric part of the tangent of the `which` forces at the current configuration,
    /// by coloured finite differences with coupling radius `reach`.
    fn difference(&mut self, which: Differenced, reach: f64) -> Vec<Triplet<usize, usize, f64>> {
        let x0: Vec<Vector<2>> = self.solver.particles().position.clone();
        let f0 = self.forces_of(which);
        let period = (2.0 * reach / self.cell).ceil() as i64 + 2;
        let cell_of = |x: &Vector<2>| {
            (
                (x[0] / self.cell).floor() as i64,
                (x[1] / self.cell).floor() as i64,
            )
        };
        let colour_of = |x: &Vector<2>| {
            let (a, b) = cell_of(x);
            (a.rem_euclid(period) * period + b.rem_euclid(period)) as usize
        };
        // Each colour class is split into passes by a particle's rank within its cell, so that no two displaced
        // particles share a cell.
        let mut cells: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
        for &i in &self.free {
            cells.entry(cell_of(&x0[i])).or_default().push(i);
        }
        let mut passes: HashMap<(usize, usize), Vec<usize>> = HashMap::new();
        for list in cells.values() {
            let colour = colour_of(&x0[list[0]]);
            for (rank, &i) in list.iter().enumerate() {
                passes.entry((colour, rank)).or_default().push(i);
            }
        }
        let mut keys: Vec<(usize, usize)> = passes.keys().copied().collect();
        keys.sort_unstable();
        // A displacement small against the spacing and large against rounding.
        let eps = 1e-6 * self.cell;
        let reach2 = reach * reach;
        let mut triplets: Vec<Triplet<usize, usize, f64>> = Vec::new();
        let mut moved = x0.clone();
        for key in &keys {
            let members = &passes[key];
            // The displaced cells of this colour lie at (cx + m P, cy + n P): a particle's candidates are the
            // four around it.
            let (cx, cy) = ((key.0 as i64) / period, (key.0 as i64) % period);
            let mut grid: HashMap<(i64, i64), usize> = HashMap::with_capacity(members.len());
            for &i in members {
                grid.insert(cell_of(&x0[i]), i);
            }
            for d in 0..2 {
                for &i in members {
                    moved[i][d] += eps;
                }
                self.solver.place_particles(&moved);
                let f = self.forces_of(which);
                for (k, &j) in self.free.iter().enumerate() {
                    let df = [
                        (f[2 * k] - f0[2 * k]) / eps,
                        (f[2 * k + 1] - f0[2 * k + 1]) / eps,
                    ];
                    if df[0] == 0.0 && df[1] == 0.0 {
                        continue;
                    }
                    let (a, b) = cell_of(&x0[j]);
                    let (ma, mb) = ((a - cx).div_euclid(period), (b - cy).div_euclid(period));
                    let source = [(0, 0), (1, 0), (0, 1), (1, 1)]
                        .iter()
                        .filter_map(|(u, v)| {
                            grid.get(&(cx + (ma + u) * period, cy + (mb + v) * period))
                                .copied()
                        })
                        .find(|&i| (x0[i] - x0[j]).norm_squared() <= reach2);
                    let Some(i) = source else { continue };
                    let col = 2 * self.slot[i] + d;
                    for (r, v) in df.iter().enumerate() {
                        push(&mut triplets, 2 * k + r, col, -v, self.unsymmetric);
                    }
                }
                for &i in members {
                    moved[i][d] = x0[i][d];
                }
            }
        }
        self.solver.place_particles(&x0);
        triplets
    }

    /// The contact's block of the tangent at the current configuration, in the frame of the body tangent (each
    /// 2 x 2 block (j, i) turned to `R_j^T B R_i` by the bodies' turned angles), as the lower half of its
    /// symmetric part: finite differences of the contact forces alone, displacing only the particles that carry
    /// a surface point in contact (the surface points' particles and their reference neighbours), each colour of
    /// them further than twice the full coupling radius apart at once.
    fn contact_block(&mut self) -> Vec<Triplet<usize, usize, f64>> {
        let solver = &*self.solver;
        let p = solver.particles();
        let n = p.len();
        let in_contact = solver.in_contact();
        let pairs = solver.reference_pairs();
        let mut carrier = vec![false; n];
        for i in (0..n).filter(|&i| in_contact[i]) {
            carrier[i] = true;
            for q in pairs.of(i) {
                carrier[q.j as usize] = true;
            }
        }
        let carriers: Vec<usize> = (0..n)
            .filter(|&i| carrier[i] && self.slot[i] != usize::MAX)
            .collect();
        if carriers.is_empty() {
            return Vec::new();
        }
        let x0: Vec<Vector<2>> = p.position.clone();
        // Greedy colouring: a particle joins the first colour whose members are all further than 2R from it, so
        // that a changed force is within R of one displaced particle only.
        let reach2 = self.reach * self.reach;
        let mut colours: Vec<Vec<usize>> = Vec::new();
        for &i in &carriers {
            let fits = |c: &Vec<usize>| {
                c.iter()
                    .all(|&m| (x0[m] - x0[i]).norm_squared() > 4.0 * reach2)
            };
            match colours.iter_mut().find(|c| fits(c)) {
                Some(c) => c.push(i),
                None => colours.push(vec![i]),
            }
        }
        let eps = 1e-6 * self.cell;
        let mut base = vec![Vector::<2>::zeros(); n];
        solver.contact_accelerations_at(&x0, &mut base);
        let mut out = vec![Vector::<2>::zeros(); n];
        let mut moved = x0.clone();
        let mut blocks: HashMap<(usize, usize), [[f64; 2]; 2]> = HashMap::new();
        for members in &colours {
            for d in 0..2 {
                for &i in members {
                    moved[i][d] += eps;
                }
                solver.contact_accelerations_at(&moved, &mut out);
                for j in 0..n {
                    if self.slot[j] == usize::MAX || out[j] == base[j] {
                        continue;
                    }
                    let df = (out[j] - base[j]) * (p.mass[j] / eps);
                    let Some(&i) = members
                        .iter()
                        .find(|&&i| (x0[i] - x0[j]).norm_squared() <= reach2)
                    else {
                        continue;
                    };
                    let block = blocks.entry((j, i)).or_default();
                    // The tangent is -df/dx.
                    block[0][d] = -df[0];
                    block[1][d] = -df[1];
                }
                for &i in members {
                    moved[i][d] = x0[i][d];
                }
            }
        }
        let rotation = |i: usize| {
            let (s, c) = self.turned[p.body[i] as usize].sin_cos();
            [[c, -s], [s, c]]
        };
        let mut triplets = Vec::with_capacity(4 * blocks.len());
        for (&(j, i), b) in &blocks {
            // R_j^T B R_i.
            let (rj, ri) = (rotation(j), rotation(i));
            let mut turned = [[0.0; 2]; 2];
            for (r, row) in turned.iter_mut().enumerate() {
                for (c, value) in row.iter_mut().enumerate() {
                    for a in 0..2 {
                        for e in 0..2 {
                            *value += rj[a][r] * b[a][e] * ri[e][c];
                        }
                    }
                }
            }
            for (r, row) in turned.iter().enumerate() {
                for (c, &v) in row.iter().enumerate() {
                    push(
                        &mut triplets,
                        2 * self.slot[j] + r,
                        2 * self.slot[i] + c,
                        v,
                        self.unsymmetric,
                    );
                }
            }
        }
        triplets
    }

    /// Builds and factors the tangent at the current configuration; with [`TangentMode::Split`] the body
    /// tangent is assembled only if there is none or `body_too`.
    fn assemble(&mut self, body_too: bool) -> Result<(), StaticError> {
        let n = 2 * self.free.len();
        let singular = |e: &dyn std::fmt::Debug| StaticError::Singular(format!("{e:?}"));
        let matrix = match self.mode {
            TangentMode::Full => {
                let t0 = Instant::now();
                let triplets = self.difference(Differenced::Total, self.reach);
                self.turned.fill(0.0);
                self.cost.assemblies += 1;
                self.cost.assembly_time += t0.elapsed().as_secs_f64();
                let t0 = Instant::now();
                let matrix = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &triplets)
                    .map_err(|e| singular(&e))?;
                self.cost.factor_time += t0.elapsed().as_secs_f64();
                matrix
            }
            TangentMode::Split => {
                if body_too || self.body_tangent.is_none() {
                    let t0 = Instant::now();
                    let triplets = self.difference(Differenced::Internal, self.body_reach);
                    let matrix = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &triplets)
                        .map_err(|e| singular(&e))?;
                    self.body_tangent = Some(BodyTangent { matrix });
                    self.symbolic = None;
                    self.turned.fill(0.0);
                    self.cost.assemblies += 1;
                    self.cost.assembly_time += t0.elapsed().as_secs_f64();
                }
                let t0 = Instant::now();
                let contact = self.contact_block();
                self.cost.contact_blocks += 1;
                self.cost.contact_time += t0.elapsed().as_secs_f64();
                let t0 = Instant::now();
                let mut block = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &contact)
                    .map_err(|e| singular(&e))?;
                // The contact block's pattern grows to hold the patterns of the blocks since the contact last
                // moved, so that while it does not grow the factorisation's symbolic part is kept.
                if let Some(pattern) = &self.contact_pattern {
                    block = ops::add(block.as_ref(), pattern.as_ref()).map_err(|e| singular(&e))?;
                }
                let mut pattern = block.clone();
                pattern.val_mut().fill(0.0);
                let same = |a: &SparseColMat<usize, f64>, b: &SparseColMat<usize, f64>| {
                    a.symbolic().col_ptr() == b.symbolic().col_ptr()
                        && a.symbolic().row_idx() == b.symbolic().row_idx()
                };
                if !self
                    .contact_pattern
                    .as_ref()
                    .is_some_and(|p| same(p, &pattern))
                {
                    self.symbolic = None;
                }
                self.contact_pattern = Some(pattern);
                let body = &self.body_tangent.as_ref().expect("assembled").matrix;
                let matrix = ops::add(body.as_ref(), block.as_ref()).map_err(|e| singular(&e))?;
                self.cost.factor_time += t0.elapsed().as_secs_f64();
                matrix
            }
        };
        let t0 = Instant::now();
        let symbolic = match (&self.symbolic, self.mode) {
            (Some(s), TangentMode::Split) => s.clone(),
            _ if self.unsymmetric => {
                Symbolic::Lu(SymbolicLu::try_new(matrix.symbolic()).map_err(|e| singular(&e))?)
            }
            _ => Symbolic::Llt(
                SymbolicLlt::try_new(matrix.symbolic(), faer::Side::Lower)
                    .map_err(|e| singular(&e))?,
            ),
        };
        self.symbolic = Some(symbolic.clone());
        let factor = match symbolic {
            Symbolic::Llt(s) => Factor::Llt(
                Llt::try_new_with_symbolic(s, matrix.as_ref(), faer::Side::Lower)
                    .map_err(|e| singular(&e))?,
            ),
            Symbolic::Lu(s) => Factor::Lu(Box::new(
                Lu::try_new_with_symbolic(s, matrix.as_ref()).map_err(|e| singular(&e))?,
            )),
        };
        self.tangent = Some(factor);
        self.cost.factorisations += 1;
        self.cost.factor_time += t0.elapsed().as_secs_f64();
        Ok(())
    }

    /// Solves for the equilibrium of the free particles: Newton with the tangent kept while the residual falls
    /// by at least 30% per iteration, until `sum |f| / load < tolerance`.
    pub fn solve(
        &mut self,
        load: f64,
        tolerance: f64,
        max_iterations: usize,
    ) -> Result<StaticSolution, StaticError> {
        let (assemblies0, blocks0) = (self.cost.assemblies, self.cost.contact_blocks);
        let mut residual = self.residual(load);
        let mut iterations = 0;
        // Iterations that stalled with a contact block built for them.
        let mut fresh_stalls = 0;
        let mut body_too = false;
        while residual >= tolerance {
            if iterations >= max_iterations {
                return Err(StaticError::NotConverged { residual });
            }
            let fresh = self.tangent.is_none();
            if fresh {
                self.assemble(body_too)?;
                body_too = false;
            }
            let t0 = Instant::now();
            // (R K R^T)^-1 f = R K^-1 R^T f.
            let mut f = self.forces();
            self.rotate_by_body(&mut f, -1.0);
            let mut rhs = Mat::<f64>::from_fn(f.len(), 1, |r, _| f[r]);
            match self.tangent.as_ref().expect("assembled") {
                Factor::Llt(f) => f.solve_in_place(rhs.as_mut()),
                Factor::Lu(f) => f.solve_in_place(rhs.as_mut()),
            }
            let mut dx: Vec<f64> = (0..f.len()).map(|r| rhs[(r, 0)]).collect();
            self.rotate_by_body(&mut dx, 1.0);
            let mut x = self.solver.particles().position.clone();
            for (k, &i) in self.free.iter().enumerate() {
                x[i][0] += dx[2 * k];
                x[i][1] += dx[2 * k + 1];
            }
            self.solver.place_particles(&x);
            iterations += 1;
            let next = self.residual(load);
            self.cost.iterations += 1;
            self.cost.iteration_time += t0.elapsed().as_secs_f64();
            if !next.is_finite() {
                return Err(StaticError::NotConverged { residual: next });
            }
            if next > 0.7 * residual {
                // The contact changed or the tangent is stale: build it again at the new configuration.
                self.tangent = None;
                if fresh && self.mode == TangentMode::Split {
                    fresh_stalls += 1;
                    // The contact block was new and still the residual stalls: the body tangent is stale.
                    if fresh_stalls == 3 {
                        body_too = true;
                    }
                }
            }
            residual = next;
        }
        Ok(StaticSolution {
            iterations,
            assemblies: self.cost.assemblies - assemblies0,
            contact_blocks: self.cost.contact_blocks - blocks0,
            residual,
        })
    }
}

/// A factored tangent.
enum Factor {
    /// Cholesky of the symmetric part.
    Llt(Llt<usize, f64>),
    /// LU of the whole tangent.
    Lu(Box<Lu<usize, f64>>),
}

/// The symbolic part of a [`Factor`].
#[derive(Clone)]
enum Symbolic {
    Llt(SymbolicLlt<usize>),
    Lu(SymbolicLu<usize>),
}

/// Adds entry (row, col) of a matrix K: as it is where `whole`, else to the lower half of its symmetric part
/// (K + K^T) / 2. The forces of a uniform model derive from a potential (strain, hourglass and penalty energy),
/// so K is symmetric but for differencing and the kernel's and the contact's small asymmetries, and the
/// symmetric tangent factors by Cholesky.
fn push(
    triplets: &mut Vec<Triplet<usize, usize, f64>>,
    row: usize,
    col: usize,
    v: f64,
    whole: bool,
) {
    if whole {
        if v != 0.0 {
            triplets.push(Triplet::new(row, col, v));
        }
    } else if v != 0.0 {
        let (hi, lo) = (row.max(col), row.min(col));
        let weight = if hi == lo { 1.0 } else { 0.5 };
        triplets.push(Triplet::new(hi, lo, weight * v));
    }
}
