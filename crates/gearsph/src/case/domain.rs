//! `[domain]` and `[discretization]`: the dimension, the 2D idealisation, the particle spacing and the kernel.

/// Number of space dimensions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dimension {
    /// Plane problem in x, y (`dimension = 2`, the paper's).
    Two,
    /// Solid problem in x, y, z (`dimension = 3`).
    Three,
}

impl Dimension {
    /// The number of dimensions, 2 or 3.
    pub fn count(self) -> usize {
        match self {
            Dimension::Two => 2,
            Dimension::Three => 3,
        }
    }
}

/// The 2D idealisation of the out-of-plane direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Plane {
    /// eps_zz = 0, sigma_zz = nu (sigma_xx + sigma_yy) (`"strain"`, default).
    Strain,
    /// sigma_zz = 0 (`"stress"`).
    Stress,
}

/// `[domain]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Domain {
    /// `dimension`: 2 or 3. Default 2.
    pub dimension: Dimension,
    /// `plane`: 2D only, `"strain"` | `"stress"`. Default `"strain"`; unused (and kept at the default) in 3D.
    pub plane: Plane,
}

/// The SPH kernel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KernelChoice {
    /// Cubic B-spline, Imin & Geni (2014) eq. (2), support 2h (`"cubic_spline"`, default).
    CubicSpline,
    /// Wendland C2, support 2h (`"wendland_c2"`).
    WendlandC2,
}

/// `[discretization]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Discretization {
    /// `spacing`: particle spacing dx, m. Default 0.2e-3.
    pub spacing: f64,
    /// `smoothing_ratio`: h / dx, in [1, 3]. Default 1.2.
    pub smoothing_ratio: f64,
    /// `kernel`. Default `"cubic_spline"`.
    pub kernel: KernelChoice,
    /// `contact_radius`: kernel support between particles of different bodies, in dx, in (0, 2 smoothing_ratio]
    /// (Imin & Geni (2014) eq. (13)). Default 1.0.
    pub contact_radius: f64,
    /// `surface_spacing`: spacing of the particles at the gear surfaces, m, in (0, spacing]; below `spacing` the
    /// surface-fitted layers are graded from it up to `spacing` (docs/graded-particles.md). Absent: `spacing`
    /// (uniform).
    pub surface_spacing: Option<f64>,
    /// `grading`: the largest ratio between the spacings of neighbouring graded layers, in (1, 2]. Default 1.2.
    pub grading: f64,
}

impl Discretization {
    /// The spacing at the gear surfaces, m: `surface_spacing`, or `spacing` when it is not given.
    pub fn surface_spacing(&self) -> f64 {
        self.surface_spacing.unwrap_or(self.spacing)
    }

    /// The gear surfaces are graded: a surface spacing below the spacing.
    pub fn is_graded(&self) -> bool {
        self.surface_spacing() < self.spacing
    }

    /// The smoothing length h = smoothing_ratio * dx, m.
    pub fn smoothing_length(&self) -> f64 {
        self.smoothing_ratio * self.spacing
    }

    /// The support radius between particles of different bodies, contact_radius * dx, m.
    pub fn contact_support(&self) -> f64 {
        self.contact_radius * self.spacing
    }
}
