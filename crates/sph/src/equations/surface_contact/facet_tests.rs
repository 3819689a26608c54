//! Unit tests of the 3D surface contact: flat triangulated faces of unlike spacing, separation, the energy,
//! friction in the tangent plane, pass-through, a face's edge, the checkpoint state.
use super::*;

type V = Vector<3>;

/// A flat face in the plane z, `n x n` vertices `step` apart from (x0, x0), each grid square split along a
/// diagonal; the body below (normal +z) or above (normal -z). Particles are the vertices (zero offsets).
fn flat(x0: Real, step: Real, n: usize, z: Real, below: bool) -> (Vec<V>, SurfaceMesh<3>) {
    let mut pts = Vec::with_capacity(n * n);
    for j in 0..n {
        for i in 0..n {
            pts.push(V::new(x0 + i as Real * step, x0 + j as Real * step, z));
        }
    }
    let normal = V::new(0.0, 0.0, if below { 1.0 } else { -1.0 });
    let mut triangles = Vec::new();
    for j in 0..n - 1 {
        for i in 0..n - 1 {
            let k = j * n + i;
            triangles.push([k, k + 1, k + n + 1]);
            triangles.push([k, k + n + 1, k + n]);
        }
    }
    let mesh = SurfaceMesh {
        particles: (0..n * n).collect(),
        offsets: vec![V::zeros(); n * n],
        normals: vec![normal; n * n],
        carried_offsets: Vec::new(),
        triangles,
    };
    (pts, mesh)
}

/// Face a (spacing `step_a`, 21 x 21, below z = 0) and face b (spacing `step_b`, above, `overlap` into a).
fn two_faces(step_a: Real, step_b: Real, overlap: Real) -> (SurfaceContact<3>, Vec<V>) {
    let (pa, ma) = flat(0.0, step_a, 21, 0.0, true);
    let nb = (20.0 * step_a / step_b) as usize + 2;
    let (pb, mut mb) = flat(-0.13 * step_a, step_b, nb, -overlap, false);
    let offset = pa.len();
    mb.particles.iter_mut().for_each(|p| *p += offset);
    let reference: Vec<V> = pa.iter().chain(pb.iter()).cloned().collect();
    let own = |p: usize, _: &V| vec![(p as u32, 1.0)];
    // The penalty's dx is face a's spacing on both faces.
    let spacing = vec![step_a; reference.len()];
    (
        SurfaceContact::from_meshes(&[vec![ma], vec![mb]], &reference, &spacing, own),
        reference,
    )
}

fn settings() -> SurfaceContactSettings {
    SurfaceContactSettings {
        damping: 0.0,
        ..SurfaceContactSettings::default()
    }
    .with_bodies([(2.0e11, 8000.0)])
}

/// Evaluates the contact at rest with no slip.
fn evaluate(sc: &mut SurfaceContact<3>, s: &SurfaceContactSettings, dt: Real) {
    let mass = vec![1.0; sc.len()];
    let mut acc = vec![V::zeros(); sc.len()];
    sc.add_accelerations(s, &mass, dt, &mut acc);
}

/// The total force on the vertices of `body`.
fn total(sc: &SurfaceContact<3>, body: u16) -> V {
    sc.force
        .iter()
        .zip(&sc.body)
        .filter(|(_, &b)| b == body)
        .map(|(f, _)| f)
        .sum()
}

#[test]
fn tributary_areas_are_a_third_of_each_adjacent_triangle() {
    let dx = 1e-3;
    let (sc, _) = two_faces(dx, 0.7 * dx, 0.0);
    // Interior vertices of face a: six triangles of dx^2 / 2 each; corners of the split: one or two.
    let n = 21;
    assert!((sc.area[10 * n + 10] - dx * dx).abs() < 1e-12 * dx * dx);
    assert!((sc.area[0] - dx * dx / 3.0).abs() < 1e-12 * dx * dx);
    assert!((sc.area[n - 1] - dx * dx / 6.0).abs() < 1e-12 * dx * dx);
    let face: Real = sc.area[..n * n].iter().sum();
    assert!((face - 400.0 * dx * dx).abs() < 1e-9 * face);
}

#[test]
fn uniform_penetration_of_unlike_faces_gives_uniform_pressure_on_both() {
    let dx = 1e-3;
    let g = 1e-7;
    let (mut sc, _) = two_faces(dx, 0.7 * dx, g);
    let s = settings();
    evaluate(&mut sc, &s, 0.0);
    let expected = s.penalty(dx) * g;
    let p = sc.pressures();
    // Interior vertices of either face, two spacings inside the overlap of the two faces.
    let inside = |y: &V| (0..2).all(|d| y[d] > 2.5e-3 && y[d] < 17.5e-3);
    let mut checked = [0, 0];
    for v in (0..sc.len()).filter(|&v| inside(&sc.position[v])) {
        assert!(
            (p[v] / expected - 1.0).abs() < 1e-9,
            "vertex {v} at {:?}: pressure {} against {expected}",
            sc.position[v],
            p[v]
        );
        checked[sc.body[v] as usize] += 1;
    }
    assert!(checked[0] > 200 && checked[1] > 400, "{checked:?}");
    // Equal and opposite totals.
    let (fa, fb) = (total(&sc, 0), total(&sc, 1));
    assert!((fa + fb).norm() < 1e-12 * fa.norm(), "{fa} {fb}");
    assert!(fa[2] < 0.0 && fa[0].abs() < 1e-12 * fa.norm() && fa[1].abs() < 1e-12 * fa.norm());
}

#[test]
fn separated_faces_carry_no_force() {
    let dx = 1e-3;
    let (mut sc, _) = two_faces(dx, 0.7 * dx, -1e-9);
    evaluate(&mut sc, &settings(), 0.0);
    assert!(sc.force.iter().all(|f| *f == V::zeros()));
    assert_eq!(sc.energy(&settings()), 0.0);
    assert!(sc.passed_through().is_none());
}

#[test]
fn total_force_on_a_face_is_minus_the_energy_gradient() {
    let dx = 1e-3;
    let s = settings();
    let energy = |g: Real| {
        let (mut sc, _) = two_faces(dx, 0.7 * dx, g);
        evaluate(&mut sc, &s, 0.0);
        (sc.energy(&s), total(&sc, 0)[2])
    };
    let (g, h) = (2e-7, 1e-10);
    let (_, force) = energy(g);
    let de = (energy(g + h).0 - energy(g - h).0) / (2.0 * h);
    // Pressing the faces together by g costs dU/dg: the force on the lower face is -dU/dg (downwards).
    assert!(
        (de + force).abs() < 1e-6 * de.abs(),
        "dU/dg {de}, force {force}"
    );
}

#[test]
fn friction_caps_at_coulomb_against_the_slip_and_sticks_below() {
    let dx = 1e-3;
    let g = 1e-7;
    let mu = 0.3;
    let s = SurfaceContactSettings {
        friction: mu,
        ..settings()
    };
    let slip = V::new(1.0, 0.5, 0.0);
    let prepared = || {
        let (mut sc, reference) = two_faces(dx, 0.7 * dx, g);
        let velocity: Vec<V> = (0..reference.len())
            .map(|k| if k < 21 * 21 { slip } else { V::zeros() })
            .collect();
        let f = vec![Matrix::<3>::identity(); reference.len()];
        sc.update_geometry(&reference, &reference, &velocity, &f);
        sc
    };
    // A large slip: the friction is mu times the normal force, against the slip.
    let mut sc = prepared();
    evaluate(&mut sc, &s, 1.0);
    let t = total(&sc, 0);
    let tangential = V::new(t[0], t[1], 0.0);
    assert!(t[2] < 0.0);
    assert!((tangential.norm() / t[2].abs() - mu).abs() < 1e-9, "{t:?}");
    assert!(
        (tangential.normalize() + slip.normalize()).norm() < 1e-9,
        "{t:?}"
    );
    // A tiny slip sticks: the tangential force is the elastic one, below the limit.
    let mut sc = prepared();
    evaluate(&mut sc, &s, 1e-12);
    let t = total(&sc, 0);
    let tangential = V::new(t[0], t[1], 0.0);
    let elastic = s.penalty(dx) * 1e-12 * slip.norm() * 400.0 * dx * dx;
    assert!(
        tangential.norm() < 0.03 * t[2].abs() && (tangential.norm() / elastic - 1.0).abs() < 0.1,
        "{t:?}, elastic {elastic}"
    );
}

#[test]
fn a_face_pushed_through_the_other_is_reported_not_pushed_back() {
    let dx = 1e-3;
    let (mut sc, _) = two_faces(dx, dx, 0.6 * dx);
    evaluate(&mut sc, &settings(), 0.0);
    let (depth, _) = sc.passed_through().expect("reported");
    assert!((depth - 0.6 * dx).abs() < 1e-12);
    assert!(sc.force.iter().all(|f| *f == V::zeros()));
    // Within reach it is a contact, not a failure.
    let (mut sc, _) = two_faces(dx, dx, 0.4 * dx);
    evaluate(&mut sc, &settings(), 0.0);
    assert!(sc.passed_through().is_none());
    assert!(sc.force.iter().any(|f| *f != V::zeros()));
}

#[test]
fn vertices_beyond_a_face_edge_are_not_in_contact() {
    let dx = 1e-3;
    let (mut sc, _) = two_faces(dx, 0.7 * dx, 1e-7);
    evaluate(&mut sc, &settings(), 0.0);
    // Face b overhangs face a on every side; its vertices beyond face a's edges (x or y outside [0, 20 dx]) by more
    // than a twentieth of a triangle's size (dx) have no force as slaves: their penetration is zero. Those within it
    // are in contact.
    let (mut beyond, mut within) = (0, 0);
    for v in (0..sc.len()).filter(|&v| sc.body[v] == 1) {
        let y = sc.position[v];
        let out = (0..2)
            .map(|d| (-y[d]).max(y[d] - 20.0 * dx))
            .fold(f64::NEG_INFINITY, f64::max);
        if out > 0.05 * dx + 1e-9 {
            beyond += 1;
            assert_eq!(sc.penetration[v], 0.0, "vertex at {y:?}");
        } else if out > 1e-9 {
            within += 1;
            assert!(sc.penetration[v] > 0.0, "vertex at {y:?}");
        }
    }
    assert!(beyond > 0, "{beyond} beyond, {within} within");
}

#[test]
fn the_saved_state_restores_the_same_forces() {
    let dx = 1e-3;
    let s = SurfaceContactSettings {
        friction: 0.3,
        ..settings()
    };
    let (mut sc, reference) = two_faces(dx, 0.7 * dx, 1e-7);
    let velocity: Vec<V> = (0..reference.len())
        .map(|k| V::new(if k < 441 { 1e-3 } else { 0.0 }, 0.0, 0.0))
        .collect();
    let f = vec![Matrix::<3>::identity(); reference.len()];
    sc.update_geometry(&reference, &reference, &velocity, &f);
    evaluate(&mut sc, &s, 1e-6);
    let state = sc.saved_state();
    let (mut fresh, _) = two_faces(dx, 0.7 * dx, 1e-7);
    assert!(fresh.restore_state(state.clone(), &reference, &reference, &velocity, &f));
    assert_eq!(fresh.saved_state(), state);
    evaluate(&mut sc, &s, 1e-6);
    evaluate(&mut fresh, &s, 1e-6);
    assert_eq!(fresh.force, sc.force);
    assert!(!fresh.restore_state(
        SurfaceContactState::default(),
        &reference,
        &reference,
        &velocity,
        &f
    ));
}
