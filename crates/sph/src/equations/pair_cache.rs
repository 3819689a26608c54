//! The interacting pairs of a step, evaluated once: for every entry of the neighbour list the kernel gradient
//! and value, or a mark that the pair does not interact. Stage 1 and stage 3 both read it, at the same positions.

use super::kernel_radius::KernelRadiusFilter;
use super::pair::{KernelRadii, Pair};
use super::FieldsView;
use crate::kernel::Kernel;
use crate::math::{Real, Vector};
use crate::neighbours::NeighbourList;
use rayon::prelude::*;

/// Kernel gradient and value of every neighbour-list entry (`w < 0`: the pair does not interact).
#[derive(Clone, Debug, Default)]
pub struct PairCache<const D: usize> {
    grad_w: Vec<Vector<D>>,
    w: Vec<Real>,
}

/// One cached pair.
#[derive(Clone, Copy, Debug)]
pub struct CachedPair<const D: usize> {
    /// Index of the neighbour j.
    pub j: usize,
    /// nabla_i W_ij.
    pub grad_w: Vector<D>,
    /// W_ij.
    pub w: Real,
}

impl<const D: usize> PairCache<D> {
    /// Evaluates every pair of the neighbour list at the current positions (see [`Pair::new`]), reusing the
    /// cache's storage; pairs across bodies interact only as the kernel-radius filter `across` admits them
    /// (`None`: none does).
    pub fn update<K: Kernel>(
        &mut self,
        f: &FieldsView<'_, D>,
        neighbours: &NeighbourList,
        radii: &KernelRadii,
        across: Option<&KernelRadiusFilter>,
    ) {
        let total = neighbours.pair_count();
        self.grad_w.resize(total, Vector::<D>::zeros());
        self.w.resize(total, -1.0);
        self.grad_w
            .par_iter_mut()
            .zip(self.w.par_iter_mut())
            .zip(neighbours.pairs())
            .for_each(|((g, w), (i, j))| {
                let same = f.body[j] == f.body[i];
                let admit = |x: &Vector<D>| across.is_some_and(|k| k.admits(f.gap(i, j, x)));
                match Pair::<D>::new::<K>(&f.position[i], &f.position[j], same, radii, admit) {
                    Some(p) => {
                        *g = p.grad_w;
                        *w = K::w::<D>(p.r, p.h);
                    }
                    None => *w = -1.0,
                }
            });
    }

    /// The interacting pairs of particle `i`, in neighbour-list order.
    #[inline]
    pub fn of<'a>(
        &'a self,
        neighbours: &'a NeighbourList,
        i: usize,
    ) -> impl Iterator<Item = CachedPair<D>> + 'a {
        let range = neighbours.range(i);
        neighbours
            .of(i)
            .iter()
            .zip(&self.grad_w[range.clone()])
            .zip(&self.w[range])
            .filter_map(|((&j, g), &w)| {
                (w >= 0.0).then_some(CachedPair {
                    j: j as usize,
                    grad_w: *g,
                    w,
                })
            })
    }
}
