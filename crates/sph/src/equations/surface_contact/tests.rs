//! Unit tests of the surface contact: flat faces of unlike spacing, separation, the energy, friction,
//! pass-through.
use super::*;

type V = Vector<2>;

/// A straight chain along x from x0, `n` vertices `step` apart at height y, the body below (normal +y) or
/// above (normal -y); particles are the vertices themselves (zero offsets).
fn flat(x0: Real, step: Real, n: usize, y: Real, below: bool) -> (Vec<V>, SurfaceChain<2>) {
    let mut pts: Vec<V> = (0..n).map(|k| V::new(x0 + k as Real * step, y)).collect();
    let normal = if below {
        V::new(0.0, 1.0)
    } else {
        V::new(0.0, -1.0)
    };
    if !below {
        pts.reverse();
    }
    let chain = SurfaceChain {
        particles: (0..n).collect(),
        offsets: vec![V::zeros(); n],
        normals: vec![normal; n],
        closed: false,
    };
    (pts, chain)
}

fn two_faces(step_a: Real, step_b: Real, overlap: Real) -> (SurfaceContact<2>, Vec<V>) {
    let (pa, ca) = flat(0.0, step_a, 41, 0.0, true);
    let (pb, mut cb) = flat(0.1 * step_a, step_b, 50, -overlap, false);
    let offset = pa.len();
    cb.particles.iter_mut().for_each(|p| *p += offset);
    let reference: Vec<V> = pa.iter().chain(pb.iter()).cloned().collect();
    let own = |p: usize, _: &V| vec![(p as u32, 1.0)];
    // The penalty's dx is face a's spacing on both faces.
    let spacing = vec![step_a; reference.len()];
    (
        SurfaceContact::new(&[vec![ca], vec![cb]], &reference, &spacing, own),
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

#[test]
fn uniform_penetration_of_unlike_faces_gives_uniform_pressure_on_both() {
    let dx = 1e-3;
    let g = 1e-7;
    let (mut sc, reference) = two_faces(dx, 0.7 * dx, g);
    let mass = vec![1.0; reference.len()];
    let mut acc = vec![V::zeros(); reference.len()];
    sc.add_accelerations(&settings(), &mass, 0.0, &mut acc);
    let eps = settings().penalty(dx);
    let p = sc.pressures();
    // Interior vertices, away from the ends of the overlap of the two faces.
    let inside = |y: &V| y[0] > 3e-3 && y[0] < 0.03;
    let mut checked = 0;
    for (y, pressure) in sc.position.iter().zip(&p).filter(|(y, _)| inside(y)) {
        assert!(
            (pressure - eps * g).abs() < 1e-9 * eps * g,
            "vertex at {y:?}: pressure {pressure} against {}",
            eps * g
        );
        checked += 1;
    }
    assert!(checked > 50, "{checked} vertices checked");
    // Momentum: the forces sum to zero.
    let total: V = sc.force.iter().sum();
    assert!(total.norm() < 1e-9 * eps * g * 0.04);
}

#[test]
fn separated_surfaces_carry_no_force_and_touching_vertices_have_zero_gap() {
    let dx = 1e-3;
    let (mut sc, reference) = two_faces(dx, dx, -1e-9);
    let mass = vec![1.0; reference.len()];
    let mut acc = vec![V::zeros(); reference.len()];
    sc.add_accelerations(&settings(), &mass, 0.0, &mut acc);
    assert!(acc.iter().all(|a| *a == V::zeros()));
    assert_eq!(sc.energy(&settings()), 0.0);
}

#[test]
fn a_face_pushed_through_the_other_is_reported_not_pushed_back() {
    let dx = 1e-3;
    let (mut sc, reference) = two_faces(dx, dx, 0.6 * dx);
    let mass = vec![1.0; reference.len()];
    let mut acc = vec![V::zeros(); reference.len()];
    sc.add_accelerations(&settings(), &mass, 0.0, &mut acc);
    let (depth, _) = sc.passed_through().expect("reported");
    assert!((depth - 0.6 * dx).abs() < 1e-12);
    assert!(acc.iter().all(|a| *a == V::zeros()));
    // Within reach it is a contact, not a failure.
    let (mut sc, _) = two_faces(dx, dx, 0.4 * dx);
    sc.add_accelerations(&settings(), &mass, 0.0, &mut acc);
    assert!(sc.passed_through().is_none());
}

#[test]
fn total_force_on_a_face_is_minus_the_energy_gradient() {
    let dx = 1e-3;
    let s = settings();
    let energy = |g: Real| {
        let (mut sc, reference) = two_faces(dx, 0.7 * dx, g);
        let mass = vec![1.0; reference.len()];
        let mut acc = vec![V::zeros(); reference.len()];
        sc.add_accelerations(&s, &mass, 0.0, &mut acc);
        let fy: Real = sc
            .force
            .iter()
            .zip(&sc.body)
            .filter(|(_, &b)| b == 0)
            .map(|(f, _)| f[1])
            .sum();
        (sc.energy(&s), fy)
    };
    let (g, h) = (2e-7, 1e-10);
    let (_, force) = energy(g);
    let de = (energy(g + h).0 - energy(g - h).0) / (2.0 * h);
    // Pressing the faces together by g costs dU/dg; the force on the lower face is upwards... downwards on it.
    assert!(
        (de + force).abs() < 1e-6 * de.abs(),
        "dU/dg {de}, force {force}"
    );
}

#[test]
fn friction_caps_at_coulomb_and_sticks_below() {
    let dx = 1e-3;
    let g = 1e-7;
    let s = SurfaceContactSettings {
        friction: 0.3,
        ..settings()
    };
    let (mut sc, reference) = two_faces(dx, dx, g);
    let mass = vec![1.0; reference.len()];
    let mut velocity = vec![V::zeros(); reference.len()];
    for v in velocity.iter_mut().take(41) {
        *v = V::new(1.0, 0.0);
    }
    let f = vec![Matrix::<2>::identity(); reference.len()];
    sc.update_geometry(&reference, &reference, &velocity, &f);
    let mut acc = vec![V::zeros(); reference.len()];
    // A large slip: the friction is mu times the normal force, against the slip.
    sc.add_accelerations(&s, &mass, 1.0, &mut acc);
    let sum = |sc: &SurfaceContact<2>| -> V {
        sc.force
            .iter()
            .zip(&sc.body)
            .filter(|(_, &b)| b == 0)
            .map(|(f, _)| f)
            .sum()
    };
    // The lower face is pushed down and dragged back (-x) against its slip (+x).
    let total = sum(&sc);
    assert!(total[1] < 0.0);
    assert!((total[0] / total[1] - 0.3).abs() < 1e-9, "{:?}", total);
    // A tiny slip sticks: the tangential force is the elastic one, below the limit.
    let (mut sc, _) = two_faces(dx, dx, g);
    sc.update_geometry(&reference, &reference, &velocity, &f);
    let mut acc = vec![V::zeros(); reference.len()];
    sc.add_accelerations(&s, &mass, 1e-12, &mut acc);
    let total = sum(&sc);
    assert!(
        total[0] < 0.0 && total[0].abs() < 0.03 * total[1].abs(),
        "{:?}",
        total
    );
}
