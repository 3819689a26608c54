//! Reference neighbourhoods that wrap along z: the rows of [`super::reference::ReferencePairs::build_periodic`].
//!
//! The particles near either end of the z span are copied by whole periods to beyond the other end, and one
//! [`NeighbourList`] over the particles and their copies finds every pair within the support; a copy found in
//! a particle's row is the pair to that image.

use crate::math::{Real, Vector};
use crate::neighbours::NeighbourList;
use rayon::prelude::*;

/// The lowest and highest z of the particles.
pub(super) fn z_extent<const D: usize>(reference: &[Vector<D>]) -> (Real, Real) {
    reference
        .iter()
        .fold((Real::INFINITY, -Real::INFINITY), |(a, b), x| {
            (a.min(x[D - 1]), b.max(x[D - 1]))
        })
}

/// Every `(j, image)` with `|X_i - X_j - image period e_z| < radius` for each particle i (the particle's own
/// images included, itself not), in rising `(j, image)`.
pub fn periodic_rows<const D: usize>(
    reference: &[Vector<D>],
    radius: Real,
    period: Real,
) -> Vec<Vec<(u32, i8)>> {
    let n = reference.len();
    let (lo, hi) = z_extent(reference);
    // Images reach at most `radius` beyond the span; the span is shorter than the period, so this many
    // periods cover it (i8 holds them: a period shorter than radius / 100 is refused where it is set).
    let reach = (radius / period).ceil() as i8 + 1;
    let mut positions = reference.to_vec();
    let mut source: Vec<(u32, i8)> = Vec::new();
    for k in (-reach..=reach).filter(|&k| k != 0) {
        let shift = Real::from(k) * period;
        for (j, x) in reference.iter().enumerate() {
            let z = x[D - 1] + shift;
            if z > lo - radius && z < hi + radius {
                let mut image = *x;
                image[D - 1] = z;
                positions.push(image);
                source.push((j as u32, k));
            }
        }
    }
    let list = NeighbourList::build(&positions, radius);
    (0..n)
        .into_par_iter()
        .map(|i| {
            let mut row: Vec<(u32, i8)> = list
                .of(i)
                .iter()
                .map(|&a| match (a as usize).checked_sub(n) {
                    None => (a, 0),
                    Some(c) => source[c],
                })
                .collect();
            row.sort_unstable();
            row
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A column of points along z, spacing 1, period 4: with radius 1.5 each point sees its two neighbours
    /// along the ring, through the ends too.
    #[test]
    fn the_ends_of_the_span_are_neighbours() {
        let points: Vec<Vector<3>> = (0..4)
            .map(|k| Vector::<3>::new(0.0, 0.0, k as Real + 0.5))
            .collect();
        let rows = periodic_rows(&points, 1.5, 4.0);
        assert_eq!(rows[0], vec![(1, 0), (3, -1)]);
        assert_eq!(rows[3], vec![(0, 1), (2, 0)]);
        assert_eq!(rows[1], vec![(0, 0), (2, 0)]);
    }

    /// A period shorter than the radius: a point's own images are its neighbours.
    #[test]
    fn a_short_period_finds_the_own_images() {
        let points = vec![Vector::<3>::new(0.0, 0.0, 0.25)];
        let rows = periodic_rows(&points, 1.2, 0.5);
        assert_eq!(rows[0], vec![(0, -2), (0, -1), (0, 1), (0, 2)]);
    }
}
