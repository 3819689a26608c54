//! Static equilibrium of a total-Lagrangian model by Newton's method: the residual is the particles' net force
//! (elastic, hourglass and contact) from the solver's own force evaluation
//! ([`TotalLagrangianSolver::place_particles`]), so the equilibrium is that of the same SPH discretisation and
//! contact as a dynamic run. The hubs' members ([`crate::motion::Hub`]) stay where their hubs' angles put them
//! and the held particles (the `fixed` flags) where they are; every other particle is free. A model is loaded by
//! prescribed displacements: rigid turns of bodies about the z axis ([`StaticProblem::turn_body`]) with their
//! hubs held, so that the load is the hubs' reaction torque.
//!
//! The tangent stiffness is the sum of the bodies' (elastic and hourglass) and the contact's,
//! `K = K_body + K_contact` ([`TangentMode::Split`]; [`tangent`]):
//! - `K_body` is assembled once by finite differences of the internal forces with a colouring: every particle
//!   of one colour, all further than twice the coupling radius apart, is displaced at once, and each changed
//!   force is attributed to the one displaced particle within reach. The coupling radius is that of the full
//!   forces, two kernel supports ([`TotalLagrangianSolver::support_radius`]) and the contact's reach: with two
//!   supports alone, the radius the elastic and hourglass forces reach in theory, the attribution went wrong
//!   near the contact (some change of the internal forces reaches further, not found which), and the error grew
//!   with the bodies: the first tangent of an 11-tooth sector at 0.7 mm gave a residual falling by 0.57 per
//!   iteration, whole gears by 0.9 (they did not converge), where the full-force tangent gives 0.15; with the
//!   full radius the split tangent's iterations are the full tangent's to the digits printed. A colour costs one force evaluation per direction. At small strains it hardly changes with the
//!   load, and a body turned rigidly about z since it was assembled has the assembled tangent turned with it,
//!   `R K R^T`, so it serves every later configuration.
//! - `K_contact` couples only the particles that carry the contact
//!   ([`TotalLagrangianSolver::contact_carriers`]): it is built by finite differences of the contact forces
//!   alone ([`TotalLagrangianSolver::contact_accelerations_at`]), displacing only those particles, at a small
//!   part of the cost of a full force evaluation.
//!
//! The symmetric part of the sum is factored by sparse Cholesky (faer; the whole sum by sparse LU where the
//! tangent is not symmetric, [`TotalLagrangianSolver::tangent_is_symmetric`]; [`linear`]) and reused (modified
//! Newton) while the residual falls by 30% per iteration; when it does not, the contact block is rebuilt at the
//! new configuration and the sum factored again, and after repeated stalls with a fresh contact block the body
//! tangent is assembled again too. As the residual is always the full force, the equilibrium does not depend on
//! the tangent, only the path to it. [`TangentMode::Full`] assembles the whole tangent (contact included) by the
//! coloured differences of the full forces every time instead: the reference the split tangent is checked
//! against.

pub mod linear;
pub mod tangent;

use crate::kernel::Kernel;
use crate::math::{Real, Vector};
use crate::motion::turned_about_z;
use crate::total_lagrangian::TotalLagrangianSolver;
use faer::sparse::SparseColMat;
use linear::{Factor, Symbolic};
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
    pub residual: Real,
}

/// Why a static solve failed.
#[derive(Debug, Clone, PartialEq)]
pub enum StaticError {
    /// The tangent could not be factored (a free particle or a free body without support).
    Singular(String),
    /// No convergence within the iterations allowed.
    NotConverged {
        /// Residual reached.
        residual: Real,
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

impl std::error::Error for StaticError {}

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
    /// Factorisations (with building the matrix).
    pub factorisations: usize,
    /// Their time, s.
    pub factor_time: f64,
    /// Newton iterations.
    pub iterations: usize,
    /// Their time (solve, placement and force evaluation), s.
    pub iteration_time: f64,
}

/// The static problem: the solver, its free particles and the coupling radii.
pub struct StaticProblem<'a, K: Kernel, const D: usize> {
    solver: &'a mut TotalLagrangianSolver<K, D>,
    /// Solver indices of the free particles.
    free: Vec<usize>,
    /// Index of each particle among the free ones (`usize::MAX` for a hub member or a held particle).
    slot: Vec<usize>,
    /// Cell size of the colouring, m: the smallest particle spacing.
    cell: Real,
    /// Coupling radius of the full forces, m: two kernel supports and the contact's reach.
    reach: Real,
    /// Coupling radius of the body tangent's colouring, m: the full forces' (see the module's documentation).
    body_reach: Real,
    mode: TangentMode,
    /// The bodies' tangent ([`TangentMode::Split`]): the lower half of its symmetric part (the whole of it where
    /// `unsymmetric`), in the frame of each body when it was assembled.
    body_tangent: Option<SparseColMat<usize, Real>>,
    tangent: Option<Factor>,
    /// The symbolic factorisation of the last tangent ([`TangentMode::Split`]: kept while the body tangent and
    /// the contact block's pattern stay).
    symbolic: Option<Symbolic>,
    /// The tangent is factored whole by LU, not its symmetric part by Cholesky
    /// ([`TotalLagrangianSolver::tangent_is_symmetric`]).
    unsymmetric: bool,
    /// The union of the contact blocks' patterns since the contact last moved, zero-valued.
    contact_pattern: Option<SparseColMat<usize, Real>>,
    /// The angle each body has been turned rigidly about z since the (body) tangent was assembled, rad: the
    /// elastic tangent of a turned body is the assembled one turned with it, `R K R^T`.
    turned: Vec<Real>,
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

impl<'a, K: Kernel, const D: usize> StaticProblem<'a, K, D> {
    /// The problem of `solver` with its hubs' members and held particles prescribed; `contact_reach` is how far
    /// (m) the contact couples particles of different bodies.
    pub fn new(
        solver: &'a mut TotalLagrangianSolver<K, D>,
        contact_reach: Real,
        mode: TangentMode,
    ) -> Self {
        let n = solver.particles().len();
        let mut prescribed = solver.particles().fixed.clone();
        for hub in solver.hubs() {
            for &i in hub.members() {
                prescribed[i as usize] = true;
            }
        }
        let free: Vec<usize> = (0..n).filter(|&i| !prescribed[i]).collect();
        let mut slot = vec![usize::MAX; n];
        for (k, &i) in free.iter().enumerate() {
            slot[i] = k;
        }
        let support = solver.support_radius();
        let cell = solver
            .particle_spacings()
            .iter()
            .cloned()
            .fold(Real::INFINITY, Real::min);
        let bodies = solver.bodies().len();
        StaticProblem {
            unsymmetric: !solver.tangent_is_symmetric(),
            solver,
            free,
            slot,
            cell,
            reach: 2.0 * support + contact_reach,
            body_reach: 2.0 * support + contact_reach,
            mode,
            body_tangent: None,
            tangent: None,
            symbolic: None,
            contact_pattern: None,
            turned: vec![0.0; bodies],
            cost: StaticCost::default(),
        }
    }

    /// The solver.
    pub fn solver(&self) -> &TotalLagrangianSolver<K, D> {
        self.solver
    }

    /// What the solves have cost so far.
    pub fn cost(&self) -> StaticCost {
        self.cost
    }

    /// Turns `body` rigidly by `angle` (rad) about the z axis through `centre` (its hub with it,
    /// [`TotalLagrangianSolver::turn_body`]); the tangent turns with it.
    pub fn turn_body(&mut self, body: usize, centre: &Vector<D>, angle: Real) {
        self.solver.turn_body(body, centre, angle);
        self.turned[body] += angle;
    }

    /// Places the particles at `positions` (solver order; the hubs' members where their angles say,
    /// [`TotalLagrangianSolver::place_particles`]): a configuration to start the next solve from. The tangent is
    /// kept.
    pub fn place_particles(&mut self, positions: &[Vector<D>]) {
        self.solver.place_particles(positions);
    }

    /// Drops the factored tangent where only its contact block is to be rebuilt (the contact has moved, as
    /// after a rigid turn of the bodies in contact); the full-force tangent of [`TangentMode::Full`] is kept.
    pub fn contact_moved(&mut self) {
        if self.mode == TangentMode::Split {
            self.tangent = None;
            self.contact_pattern = None;
        }
    }

    /// Turns each free particle's components about z by its body's turned angle times `sign`.
    fn rotate_by_body(&self, v: &mut [Real], sign: Real) {
        let body = &self.solver.particles().body;
        for (k, &i) in self.free.iter().enumerate() {
            let a = sign * self.turned[body[i] as usize];
            if a != 0.0 {
                let (s, c) = a.sin_cos();
                let chunk = &mut v[D * k..D * (k + 1)];
                let turned = turned_about_z(&Vector::<D>::from_column_slice(chunk), s, c);
                chunk.copy_from_slice(turned.as_slice());
            }
        }
    }

    /// Net force of each free particle, interleaved by component, N (N/m in 2D).
    fn forces(&self) -> Vec<Real> {
        self.forces_of(Differenced::Total)
    }

    /// The total or the internal force of each free particle, interleaved by component, N (N/m in 2D).
    fn forces_of(&self, which: Differenced) -> Vec<Real> {
        let p = self.solver.particles();
        let a = self.solver.accelerations();
        let mut f = Vec::with_capacity(D * self.free.len());
        for &i in &self.free {
            let ai = match which {
                Differenced::Total => a[i].total,
                Differenced::Internal => a[i].total - a[i].contact,
            };
            let fi = ai * p.mass[i];
            f.extend(fi.iter());
        }
        f
    }

    /// `sum_i |f_i| / load` over the free particles.
    pub fn residual(&self, load: Real) -> Real {
        let f = self.forces();
        f.chunks(D)
            .map(|c| c[2..].iter().fold(c[0].hypot(c[1]), |n, &v| n.hypot(v)))
            .sum::<Real>()
            / load
    }

    /// Solves for the equilibrium of the free particles: Newton with the tangent kept while the residual falls
    /// by at least 30% per iteration, until `sum |f| / load < tolerance`.
    pub fn solve(
        &mut self,
        load: Real,
        tolerance: Real,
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
                let matrix = self.tangent_matrix(body_too)?;
                self.factor(&matrix)?;
                body_too = false;
            }
            let t0 = Instant::now();
            // (R K R^T)^-1 f = R K^-1 R^T f.
            let mut dx = self.forces();
            self.rotate_by_body(&mut dx, -1.0);
            self.solve_in_place(&mut dx);
            self.rotate_by_body(&mut dx, 1.0);
            let mut x = self.solver.particles().position.clone();
            for (k, &i) in self.free.iter().enumerate() {
                for d in 0..D {
                    x[i][d] += dx[D * k + d];
                }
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
