//! `[[body]]`: the simple bodies (benchmarks, test pieces), their shapes and initial motion.

use super::Point;

/// The region of a simple body. Coordinates are [`Point`]s; 2D shapes use only x and y.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// 2D `"rectangle"`: corners `min`, `max`.
    Rectangle {
        /// Lower corner, m.
        min: Point,
        /// Upper corner, m; greater than `min` in every component.
        max: Point,
    },
    /// 2D `"disc"`.
    Disc {
        /// Centre, m.
        center: Point,
        /// Radius, m, > 0.
        radius: f64,
    },
    /// 2D `"annulus"`: the ring inner_radius <= |x - center| <= radius.
    Annulus {
        /// Centre, m.
        center: Point,
        /// Outer radius, m, > 0.
        radius: f64,
        /// Inner radius, m, in (0, radius).
        inner_radius: f64,
    },
    /// 3D `"box"`: corners `min`, `max`.
    Box {
        /// Lower corner, m.
        min: Point,
        /// Upper corner, m; greater than `min` in every component.
        max: Point,
    },
    /// 3D `"sphere"`.
    Sphere {
        /// Centre, m.
        center: Point,
        /// Radius, m, > 0.
        radius: f64,
    },
    /// 3D `"cylinder"`, hollow when `inner_radius` is given.
    Cylinder {
        /// Centre of the axis segment, m.
        center: Point,
        /// Outer radius, m, > 0.
        radius: f64,
        /// Inner radius, m, in (0, radius); `None` for a solid cylinder (default).
        inner_radius: Option<f64>,
        /// Direction of the axis, any non-zero length (see [`Shape::unit_axis`]). Default [0, 0, 1].
        axis: Point,
        /// Length along the axis, m, > 0.
        length: f64,
    },
}

/// `fixed = { min, max }`: particles of the body inside this box are held fixed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedBox {
    /// Lower corner, m.
    pub min: Point,
    /// Upper corner, m; greater than `min` in every component of the dimension.
    pub max: Point,
}

/// `[[body]]`: a simple body (benchmarks, test pieces).
#[derive(Debug, Clone, PartialEq)]
pub struct BodySpec {
    /// `name`: unique among bodies; "driver" and "driven" are reserved when the case has a gear pair.
    pub name: String,
    /// `shape` and its keys.
    pub shape: Shape,
    /// `material`: name of a material. Default "steel".
    pub material: String,
    /// `velocity`: initial translational velocity, m/s, one number per dimension. Default zeros.
    pub velocity: Point,
    /// `angular_velocity`: initial angular velocity about `rotation_center`, rad/s; 2D: a number (about z, stored
    /// in the z component); 3D: a 3-vector. Default 0.
    pub angular_velocity: Point,
    /// The centre of the initial rotation, m. Rectangle and box: key `center`, default the centroid; disc,
    /// annulus, sphere and cylinder: their `center`.
    pub rotation_center: Point,
    /// `fixed`: optional box of held particles. Default none.
    pub fixed: Option<FixedBox>,
    /// `cantilever_mode`: optional initial velocity in the shape of a cantilever's first bending mode, added to
    /// `velocity`. Default none.
    pub cantilever_mode: Option<CantileverMode>,
}

/// `cantilever_mode = { root_x, length, tip_velocity }`: the initial velocity of the oscillating-plate benchmark
/// (Gray, Monaghan & Swift 2001): `v_y = tip_velocity f(x - root_x) / f(length)` for `root_x <= x`, zero on the
/// clamp side `x < root_x`, with the first mode of a clamped-free Euler-Bernoulli beam
/// `f(s) = (cos kL + cosh kL)(cosh ks - cos ks) + (sin kL - sinh kL)(sinh ks - sin ks)`, `kL = 1.8751`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CantileverMode {
    /// `root_x`: x of the clamped end, m.
    pub root_x: f64,
    /// `length`: free length L, m (> 0).
    pub length: f64,
    /// `tip_velocity`: v_y at the free end x = root_x + L, m/s.
    pub tip_velocity: f64,
}

impl CantileverMode {
    /// kL of the first mode of a clamped-free beam, the first root of `cos(kL) cosh(kL) = -1`.
    pub const KL: f64 = 1.875_104_068_711_961;

    /// The mode shape `f(s)` at distance `s` from the clamp (unnormalised).
    pub fn shape(&self, s: f64) -> f64 {
        let kl = Self::KL;
        let ks = kl * s / self.length;
        (kl.cos() + kl.cosh()) * (ks.cosh() - ks.cos())
            + (kl.sin() - kl.sinh()) * (ks.sinh() - ks.sin())
    }

    /// Initial v_y at x: `tip_velocity f(x - root_x) / f(L)` on `root_x <= x <= root_x + L`, zero before the
    /// root, the tip value beyond the free end.
    pub fn velocity_y(&self, x: f64) -> f64 {
        let s = (x - self.root_x).min(self.length);
        if s < 0.0 {
            0.0
        } else {
            self.tip_velocity * self.shape(s) / self.shape(self.length)
        }
    }
}
