//! The face width's own effects on a 3D gear pair: end faces held in plane strain (`gear_pair.faces`), lead
//! crowning of each gear's contact surface (`crowning`), and the driven gear's tilt by the mesh misalignment
//! (`gear_pair.misalignment`).

use crate::case::{Faces, GearPairSpec};
use sph::{BodySetup, Vector};

/// Applies the case's faces, crowning and misalignment to the 3D gear bodies (placement frame, face centred on
/// z = 0). Without them the bodies are left as they are.
pub(super) fn face_width_effects<const D: usize>(
    gp: &GearPairSpec,
    placement: &gear::Placement,
    driver: &mut BodySetup<D>,
    driven: &mut BodySetup<D>,
) {
    if gp.faces == Faces::PlaneStrain {
        for body in [&mut *driver, &mut *driven] {
            body.held_along_z = vec![true; body.positions.len()];
        }
    }
    crown(driver, gp.driver.crowning, gp.face_width);
    crown(driven, gp.driven.crowning, gp.face_width);
    if gp.misalignment > 0.0 {
        tilt(driven, placement, gp.misalignment, gp.face_width);
    }
}

/// Lead crowning: each vertex of the swept surface moves inward along its in-plane normal by
/// `c (2 z / b)^2`, 0 at mid face and `c` at both end faces; the end faces' own vertices stay.
fn crown<const D: usize>(body: &mut BodySetup<D>, c: f64, face_width: f64) {
    if c == 0.0 {
        return;
    }
    for mesh in &mut body.contact_mesh {
        for v in 0..mesh.particles.len() {
            let n = mesh.normals[v];
            let in_plane = n[0].hypot(n[1]);
            if in_plane < 1e-9 {
                continue;
            }
            let z = body.positions[mesh.particles[v]][2] + mesh.offsets[v][2];
            let relief = c * (2.0 * z / face_width).powi(2);
            mesh.offsets[v][0] -= relief * n[0] / in_plane;
            mesh.offsets[v][1] -= relief * n[1] / in_plane;
        }
    }
}

/// Tilts the driven gear rigidly by F_beta / b about the normal of the plane of action, through the contact point
/// on the end face of smallest z: the gap along the line of action grows from 0 there to `misalignment` at the
/// other end face. Positions, contact-surface offsets (carried ones too) and normals turn together (before a hub is mounted: a
/// driven gear on its axis then turns about the z axis through its centre, a gear tilted on its shaft).
fn tilt<const D: usize>(
    body: &mut BodySetup<D>,
    placement: &gear::Placement,
    misalignment: f64,
    face_width: f64,
) {
    let d = placement.line_of_action;
    // a = e_z x d: a rotation by theta about a moves a point at height s above the pivot by theta s d.
    let axis = [-d[1], d[0], 0.0];
    let angle = misalignment / face_width;
    let pivot = [
        placement.contact_point[0],
        placement.contact_point[1],
        -0.5 * face_width,
    ];
    let turn = |v: [f64; 3]| rotate(v, axis, angle);
    for x in &mut body.positions {
        let r = turn([x[0] - pivot[0], x[1] - pivot[1], x[2] - pivot[2]]);
        for k in 0..3 {
            x[k] = pivot[k] + r[k];
        }
    }
    let as_array = |v: &Vector<D>| [v[0], v[1], v[2]];
    for mesh in &mut body.contact_mesh {
        let vectors = mesh.offsets.iter_mut().chain(&mut mesh.carried_offsets);
        for v in vectors.chain(mesh.normals.iter_mut()) {
            let r = turn(as_array(v));
            for k in 0..3 {
                v[k] = r[k];
            }
        }
    }
}

/// `v` turned by `angle` about the unit `axis` (Rodrigues).
fn rotate(v: [f64; 3], axis: [f64; 3], angle: f64) -> [f64; 3] {
    let (s, c) = angle.sin_cos();
    let k = axis;
    let kxv = [
        k[1] * v[2] - k[2] * v[1],
        k[2] * v[0] - k[0] * v[2],
        k[0] * v[1] - k[1] * v[0],
    ];
    let kv = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
    [0, 1, 2].map(|i| v[i] * c + kxv[i] * s + k[i] * kv * (1.0 - c))
}

#[cfg(test)]
mod tests {
    use super::rotate;

    #[test]
    fn rodrigues_turns_about_the_axis() {
        let r = rotate(
            [1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0],
            std::f64::consts::FRAC_PI_2,
        );
        assert!((r[0]).abs() < 1e-15 && (r[1] - 1.0).abs() < 1e-15 && r[2] == 0.0);
        // About a = e_z x d, a point a height s up e_z moves by angle s along a x e_z = d.
        let d = [0.6, 0.8];
        let a = [-d[1], d[0], 0.0];
        let r = rotate([0.0, 0.0, 2.0], a, 1e-6);
        assert!((r[0] - 2e-6 * d[0]).abs() < 1e-15 && (r[1] - 2e-6 * d[1]).abs() < 1e-15);
    }
}
