//! The tangent stiffness of a static problem by finite differences: the coloured differences of the full or the
//! internal forces, the contact's block by differences of the contact forces alone, and their sum as a sparse
//! matrix (the lower half of its symmetric part, or the whole of it for an unsymmetric tangent).

use super::{Differenced, StaticError, StaticProblem, TangentMode};
use crate::kernel::Kernel;
use crate::math::{Real, Vector};
use faer::sparse::{ops, SparseColMat, Triplet};
use std::collections::HashMap;
use std::time::Instant;

/// The cell of the colouring that holds `x`, for cells of size `size`.
fn cell_of<const D: usize>(x: &Vector<D>, size: Real) -> [i64; D] {
    std::array::from_fn(|d| (x[d] / size).floor() as i64)
}

/// The colour of a cell: its coordinates modulo `period`, as the digits of one number in base `period`.
fn colour_of<const D: usize>(cell: &[i64; D], period: i64) -> usize {
    cell.iter()
        .fold(0, |colour, &c| colour * period + c.rem_euclid(period)) as usize
}

/// The cell coordinates modulo `period` of the cells of `colour` (the digits of [`colour_of`]).
fn offsets_of<const D: usize>(colour: usize, period: i64) -> [i64; D] {
    let mut rest = colour as i64;
    let mut offsets = [0; D];
    for o in offsets.iter_mut().rev() {
        *o = rest % period;
        rest /= period;
    }
    offsets
}

/// The rotation about z by `angle`, as a `D x D` array.
fn rotation<const D: usize>(angle: Real) -> [[Real; D]; D] {
    let (s, c) = angle.sin_cos();
    let mut r = [[0.0; D]; D];
    for (d, row) in r.iter_mut().enumerate() {
        row[d] = 1.0;
    }
    r[0][0] = c;
    r[0][1] = -s;
    r[1][0] = s;
    r[1][1] = c;
    r
}

/// Adds entry (row, col) of a matrix K: as it is where `whole`, else to the lower half of its symmetric part
/// (K + K^T) / 2. The forces of a uniform model derive from a potential (strain, hourglass and penalty energy),
/// so K is symmetric but for differencing and the kernel's and the contact's small asymmetries, and the
/// symmetric tangent factors by Cholesky.
fn push(
    triplets: &mut Vec<Triplet<usize, usize, Real>>,
    row: usize,
    col: usize,
    v: Real,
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

/// A sparse matrix from triplets, duplicates summed.
fn matrix_of(
    n: usize,
    triplets: &[Triplet<usize, usize, Real>],
) -> Result<SparseColMat<usize, Real>, StaticError> {
    SparseColMat::<usize, Real>::try_new_from_triplets(n, n, triplets).map_err(|e| singular(&e))
}

/// A faer error as a singular tangent.
pub(super) fn singular(e: &dyn std::fmt::Debug) -> StaticError {
    StaticError::Singular(format!("{e:?}"))
}

impl<K: Kernel, const D: usize> StaticProblem<'_, K, D> {
    /// The tangent at the current configuration, unfactored: with [`TangentMode::Full`] the whole of it by
    /// differences of the full forces; with [`TangentMode::Split`] the body tangent (assembled only if there is
    /// none or `body_too`) plus the contact block, whose pattern grows to hold the patterns of the blocks since
    /// the contact last moved (the symbolic factorisation is dropped where it grows).
    pub(super) fn tangent_matrix(
        &mut self,
        body_too: bool,
    ) -> Result<SparseColMat<usize, Real>, StaticError> {
        let n = D * self.free.len();
        if self.mode == TangentMode::Full {
            let t0 = Instant::now();
            let triplets = self.difference(Differenced::Total, self.reach);
            self.turned.fill(0.0);
            self.cost.assemblies += 1;
            self.cost.assembly_time += t0.elapsed().as_secs_f64();
            let t0 = Instant::now();
            let matrix = matrix_of(n, &triplets)?;
            self.cost.factor_time += t0.elapsed().as_secs_f64();
            return Ok(matrix);
        }
        if body_too || self.body_tangent.is_none() {
            let t0 = Instant::now();
            let triplets = self.difference(Differenced::Internal, self.body_reach);
            self.body_tangent = Some(matrix_of(n, &triplets)?);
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
        let mut block = matrix_of(n, &contact)?;
        // While the pattern does not grow, the factorisation's symbolic part is kept.
        if let Some(pattern) = &self.contact_pattern {
            block = ops::add(block.as_ref(), pattern.as_ref()).map_err(|e| singular(&e))?;
        }
        let mut pattern = block.clone();
        pattern.val_mut().fill(0.0);
        let same = |a: &SparseColMat<usize, Real>, b: &SparseColMat<usize, Real>| {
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
        let body = self.body_tangent.as_ref().expect("assembled");
        let matrix = ops::add(body.as_ref(), block.as_ref()).map_err(|e| singular(&e))?;
        self.cost.factor_time += t0.elapsed().as_secs_f64();
        Ok(matrix)
    }

    /// The tangent of the `which` forces at the current configuration (the lower half of its symmetric part, or
    /// the whole where unsymmetric), by coloured finite differences with coupling radius `reach`.
    fn difference(&mut self, which: Differenced, reach: Real) -> Vec<Triplet<usize, usize, Real>> {
        let x0: Vec<Vector<D>> = self.solver.particles().position.clone();
        let f0 = self.forces_of(which);
        let size = self.cell;
        let period = (2.0 * reach / size).ceil() as i64 + 2;
        // Each colour class is split into passes by a particle's rank within its cell, so that no two displaced
        // particles share a cell.
        let mut cells: HashMap<[i64; D], Vec<usize>> = HashMap::new();
        for &i in &self.free {
            cells.entry(cell_of(&x0[i], size)).or_default().push(i);
        }
        let mut passes: HashMap<(usize, usize), Vec<usize>> = HashMap::new();
        for list in cells.values() {
            let colour = colour_of(&cell_of(&x0[list[0]], size), period);
            for (rank, &i) in list.iter().enumerate() {
                passes.entry((colour, rank)).or_default().push(i);
            }
        }
        let mut keys: Vec<(usize, usize)> = passes.keys().copied().collect();
        keys.sort_unstable();
        // A displacement small against the spacing and large against rounding.
        let eps = 1e-6 * size;
        let reach2 = reach * reach;
        let mut triplets: Vec<Triplet<usize, usize, Real>> = Vec::new();
        let mut moved = x0.clone();
        for key in &keys {
            let members = &passes[key];
            // The displaced cells of this colour lie at offsets + m period: a particle's candidates are the 2^D
            // around it.
            let offsets = offsets_of::<D>(key.0, period);
            let mut grid: HashMap<[i64; D], usize> = HashMap::with_capacity(members.len());
            for &i in members {
                grid.insert(cell_of(&x0[i], size), i);
            }
            for d in 0..D {
                for &i in members {
                    moved[i][d] += eps;
                }
                self.solver.place_particles(&moved);
                let f = self.forces_of(which);
                for (k, &j) in self.free.iter().enumerate() {
                    let df: [Real; D] =
                        std::array::from_fn(|r| (f[D * k + r] - f0[D * k + r]) / eps);
                    if df.iter().all(|&v| v == 0.0) {
                        continue;
                    }
                    let cell = cell_of(&x0[j], size);
                    let image: [i64; D] =
                        std::array::from_fn(|a| (cell[a] - offsets[a]).div_euclid(period));
                    let source = (0..1usize << D)
                        .filter_map(|corner| {
                            let candidate: [i64; D] = std::array::from_fn(|a| {
                                let up = ((corner >> a) & 1) as i64;
                                offsets[a] + (image[a] + up) * period
                            });
                            grid.get(&candidate).copied()
                        })
                        .find(|&i| (x0[i] - x0[j]).norm_squared() <= reach2);
                    let Some(i) = source else { continue };
                    let col = D * self.slot[i] + d;
                    for (r, v) in df.iter().enumerate() {
                        push(&mut triplets, D * k + r, col, -v, self.unsymmetric);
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
    /// `D x D` block (j, i) turned to `R_j^T B R_i` by the bodies' turned angles), as the lower half of its
    /// symmetric part (or the whole where unsymmetric): finite differences of the contact forces alone,
    /// displacing only the contact's carriers, each colour of them further than twice the full coupling radius
    /// apart at once.
    fn contact_block(&mut self) -> Vec<Triplet<usize, usize, Real>> {
        let solver = &*self.solver;
        let p = solver.particles();
        let n = p.len();
        let carriers: Vec<usize> = solver
            .contact_carriers()
            .into_iter()
            .filter(|&i| self.slot[i] != usize::MAX)
            .collect();
        if carriers.is_empty() {
            return Vec::new();
        }
        let x0: Vec<Vector<D>> = p.position.clone();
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
        let mut base = vec![Vector::<D>::zeros(); n];
        solver.contact_accelerations_at(&x0, &mut base);
        let mut out = vec![Vector::<D>::zeros(); n];
        let mut moved = x0.clone();
        let mut blocks: HashMap<(usize, usize), [[Real; D]; D]> = HashMap::new();
        for members in &colours {
            for d in 0..D {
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
                    let block = blocks.entry((j, i)).or_insert([[0.0; D]; D]);
                    // The tangent is -df/dx.
                    for (r, row) in block.iter_mut().enumerate() {
                        row[d] = -df[r];
                    }
                }
                for &i in members {
                    moved[i][d] = x0[i][d];
                }
            }
        }
        let rotation_of = |i: usize| rotation::<D>(self.turned[p.body[i] as usize]);
        let mut triplets = Vec::with_capacity(D * D * blocks.len());
        for (&(j, i), b) in &blocks {
            // R_j^T B R_i.
            let (rj, ri) = (rotation_of(j), rotation_of(i));
            let mut turned = [[0.0; D]; D];
            for (r, row) in turned.iter_mut().enumerate() {
                for (c, value) in row.iter_mut().enumerate() {
                    for a in 0..D {
                        for e in 0..D {
                            *value += rj[a][r] * b[a][e] * ri[e][c];
                        }
                    }
                }
            }
            for (r, row) in turned.iter().enumerate() {
                for (c, &v) in row.iter().enumerate() {
                    push(
                        &mut triplets,
                        D * self.slot[j] + r,
                        D * self.slot[i] + c,
                        v,
                        self.unsymmetric,
                    );
                }
            }
        }
        triplets
    }
}
