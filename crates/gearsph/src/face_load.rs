//! The load along the face width of a 3D gear pair, from the surface contact's vertex forces on the driven gear:
//! the line load of each slice (the tributary strip of a row of surface vertices, about a layer wide), the force-weighted radius of the contact in it, the face load
//! factor (ISO 6336-1's K_H-beta: the largest over the mean line load) and the force-weighted axial position of
//! the contact.

use crate::model::{FaceSlices, GearModel};
use crate::output::Table;
use sph::{Simulation, Vector};

/// The driven gear's body index.
const DRIVEN: u16 = 1;

/// The index of the row of rising `rows` (non-empty) nearest to `z`.
fn nearest_row(rows: &[f64], z: f64) -> usize {
    let above = rows.partition_point(|&r| r < z).min(rows.len() - 1);
    match above > 0 && z - rows[above - 1] < rows[above] - z {
        true => above - 1,
        false => above,
    }
}

/// The contact on the driven gear along the face.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FaceLoad {
    /// Mid-slice axial position of each slice, m.
    pub z: Vec<f64>,
    /// Contact force on the slice over its width, N/m.
    pub line_load: Vec<f64>,
    /// Width of each slice, m.
    pub width: Vec<f64>,
    /// Force-weighted distance of the slice's contact from the driven gear's axis, m (NaN without contact).
    pub radius: Vec<f64>,
}

impl FaceLoad {
    /// The face load of the last evaluation, `None` without a surface contact.
    pub fn of<const D: usize>(
        solver: &impl Simulation<D>,
        gear: &GearModel,
        face: FaceSlices,
    ) -> Option<FaceLoad> {
        let surfaces = solver.contact_surfaces()?;
        // One slice per row of surface vertices (gear::row_z), as wide as the row's tributary strip: half-way to
        // the next rows (a layer spacing inside, a quarter of one at the end planes).
        let n = gear::surface_rows(face.layers);
        let z: Vec<f64> = (0..n)
            .map(|k| gear::row_z(k, face.layers, face.width))
            .collect();
        let width: Vec<f64> = (0..n)
            .map(|k| 0.5 * (z[(k + 1).min(n - 1)] - z[k.saturating_sub(1)]))
            .collect();
        let centre = gear.placement.driven.centre;
        let mut force = vec![Vector::<D>::zeros(); n];
        let mut weight = vec![0.0; n];
        let mut moment = vec![0.0; n];
        for (v, f) in surfaces.forces().iter().enumerate() {
            if surfaces.bodies()[v] != DRIVEN || *f == Vector::<D>::zeros() {
                continue;
            }
            let y = surfaces.positions()[v];
            // Vertices keep the z of their row but for the driven gear's tilt (a few microns).
            let k = nearest_row(&z, y[D - 1]);
            let m = f.norm();
            force[k] += *f;
            weight[k] += m;
            moment[k] += m * (y[0] - centre[0]).hypot(y[1] - centre[1]);
        }
        Some(FaceLoad {
            line_load: (0..n).map(|k| force[k].norm() / width[k]).collect(),
            z,
            width,
            radius: (0..n)
                .map(|k| match weight[k] > 0.0 {
                    true => moment[k] / weight[k],
                    false => f64::NAN,
                })
                .collect(),
        })
    }

    /// The line load of the slice nearest to axial position `z`, N/m (NaN without slices).
    pub fn line_load_at(&self, z: f64) -> f64 {
        match self.z.is_empty() {
            true => f64::NAN,
            false => self.line_load[nearest_row(&self.z, z)],
        }
    }

    /// The largest over the mean line load (1 for a uniform load; NaN without load).
    pub fn factor(&self) -> f64 {
        let mean = self.total() / self.width.iter().sum::<f64>();
        let max = self.line_load.iter().cloned().fold(0.0, f64::max);
        match mean > 0.0 {
            true => max / mean,
            false => f64::NAN,
        }
    }

    /// The contact force on the driven gear, the sum of the slices', N.
    pub fn total(&self) -> f64 {
        self.line_load
            .iter()
            .zip(&self.width)
            .map(|(w, b)| w * b)
            .sum()
    }

    /// The force-weighted axial position of the contact, m (NaN without load).
    pub fn centroid_z(&self) -> f64 {
        let total = self.total();
        match total > 0.0 {
            true => {
                (0..self.z.len())
                    .map(|k| self.z[k] * self.line_load[k] * self.width[k])
                    .sum::<f64>()
                    / total
            }
            false => f64::NAN,
        }
    }

    /// `face_load_<t>us.csv`: `z_m, line_load_n_per_m, contact_radius_driven_m`.
    pub fn table(&self) -> Table {
        let mut t = Table::new(
            ["z_m", "line_load_n_per_m", "contact_radius_driven_m"]
                .iter()
                .map(|s| s.to_string())
                .collect(),
        );
        for k in 0..self.z.len() {
            t.rows
                .push(vec![self.z[k], self.line_load[k], self.radius[k]]);
        }
        t
    }
}

/// The force-weighted axial position of the contact on the driven gear, m: over its vertex forces (not binned),
/// NaN without contact or without a surface contact.
pub fn contact_centroid_z<const D: usize>(solver: &impl Simulation<D>) -> f64 {
    let Some(surfaces) = solver.contact_surfaces() else {
        return f64::NAN;
    };
    let (mut w, mut wz) = (0.0, 0.0);
    for (v, f) in surfaces.forces().iter().enumerate() {
        if surfaces.bodies()[v] == DRIVEN {
            let m = f.norm();
            w += m;
            wz += m * surfaces.positions()[v][D - 1];
        }
    }
    match w > 0.0 {
        true => wz / w,
        false => f64::NAN,
    }
}

#[cfg(test)]
mod tests {
    use super::{nearest_row, FaceLoad};

    #[test]
    fn the_nearest_row_is_found_on_either_side_and_beyond_the_ends() {
        let rows = [-2.0, -1.5, -0.5, 0.5, 1.5, 2.0];
        for (z, k) in [
            (-3.0, 0),
            (-1.8, 0),
            (-1.7, 1),
            (-0.1, 2),
            (0.1, 3),
            (1.9, 5),
            (9.0, 5),
        ] {
            assert_eq!(nearest_row(&rows, z), k, "z = {z}");
        }
    }

    #[test]
    fn factor_and_centroid_of_a_linear_load() {
        // Line load rising linearly across four slices of a 4 mm face, 1 mm wide: 1, 2, 3, 4 -> mean 2.5, largest 4.
        let f = FaceLoad {
            z: vec![-1.5e-3, -0.5e-3, 0.5e-3, 1.5e-3],
            line_load: vec![1.0, 2.0, 3.0, 4.0],
            width: vec![1e-3; 4],
            radius: vec![f64::NAN; 4],
        };
        assert!((f.factor() - 1.6).abs() < 1e-12);
        // (-1.5 + -1 + 1.5 + 6) / 10 mm = 0.5 mm.
        assert!((f.centroid_z() - 0.5e-3).abs() < 1e-15);
        // Uniform over slices of unequal width (half-width end slices): factor 1, centroid in the middle.
        let uniform = FaceLoad {
            z: vec![-1.5e-3, -0.75e-3, 0.75e-3, 1.5e-3],
            line_load: vec![2.0; 4],
            width: vec![0.75e-3, 1.5e-3, 1.5e-3, 0.75e-3],
            ..f.clone()
        };
        assert!((uniform.factor() - 1.0).abs() < 1e-12 && uniform.centroid_z().abs() < 1e-15);
    }
}
