//! A gear body's particles in the solver's dimension, and the 3D ones: the extruded model and the contact mesh the
//! solver takes from its surface.

use super::vector;
use sph::equations::surface_contact::{SurfaceChain, SurfaceMesh};
use sph::Vector;

/// The particles of one gear body in the solver's dimension.
pub(super) struct GearBodyParticles<'a, const D: usize> {
    pub(super) positions: Vec<Vector<D>>,
    pub(super) volume: f64,
    pub(super) surface: &'a [bool],
    pub(super) contact_surface: Vec<SurfaceChain<D>>,
    pub(super) contact_mesh: Vec<SurfaceMesh<D>>,
    /// The plane model whose per-particle volumes and spacings the body takes (a graded model).
    pub(super) graded: Option<&'a gear::GearParticles>,
}

/// A 3D gear body's particles: the extruded model, with its triangulated contact surface if it has one.
pub(super) fn solid<const D: usize>(e: &gear::GearParticles3) -> GearBodyParticles<'_, D> {
    GearBodyParticles {
        positions: e.positions.iter().map(|x| vector::<D>(x)).collect(),
        volume: e.volume_per_particle,
        surface: &e.on_surface,
        contact_surface: Vec::new(),
        contact_mesh: e.surface.iter().map(|m| contact_mesh(e, m)).collect(),
        graded: None,
    }
}

/// The solver's contact mesh of an extruded model: its swept surface (the flanks, fillets, tip and root land),
/// open at the end faces, with the outline's own normals at the end rows. The end faces never touch the other
/// gear; with them in the contact, a flank vertex at an end face would find the end face's triangle under it as
/// its closest and touch nothing.
fn contact_mesh<const D: usize>(
    e: &gear::GearParticles3,
    m: &gear::SurfaceMesh3,
) -> SurfaceMesh<D> {
    let swept = &m.triangles[..m.swept_triangles];
    let mut index = vec![usize::MAX; m.points.len()];
    let mut kept = Vec::new();
    for &v in swept.iter().flatten() {
        if index[v] == usize::MAX {
            index[v] = kept.len();
            kept.push(v);
        }
    }
    // From each kept vertex's particle to its point in `points`.
    let offsets = |points: &[[f64; 3]]| -> Vec<Vector<D>> {
        kept.iter()
            .map(|&v| {
                let (q, x) = (points[v], e.positions[m.particles[v]]);
                vector::<D>(&[q[0] - x[0], q[1] - x[1], q[2] - x[2]])
            })
            .collect()
    };
    SurfaceMesh {
        particles: kept.iter().map(|&v| m.particles[v]).collect(),
        offsets: offsets(&m.points),
        carried_offsets: offsets(&m.carried),
        normals: kept
            .iter()
            .map(|&v| {
                let n = m.normals[v];
                let len = n[0].hypot(n[1]);
                vector::<D>(&[n[0] / len, n[1] / len, 0.0])
            })
            .collect(),
        triangles: swept.iter().map(|t| t.map(|v| index[v])).collect(),
    }
}
