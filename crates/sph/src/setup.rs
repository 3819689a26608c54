//! The set-up both formulations share: the settings and bodies ([`SolverSettings`], [`BodySetup`]), their checks, the particles (masses from each
//! particle's volume, cell order for memory locality), the kernel radii and the clock; and the surface layer of
//! the initial configuration (flags, depths, outward normals).

use crate::contact::Contact;
use crate::equations::artificial_stress::ArtificialStress;
use crate::equations::constitutive::HookeConstants;
use crate::equations::pair::KernelRadii;
use crate::equations::viscosity::ArtificialViscosity;
use crate::error::SphError;
use crate::kernel::Kernel;
use crate::material::ElasticMaterial;
use crate::material::StressState;
use crate::math::{Real, Vector};
use crate::neighbours::{CellGrid, NeighbourList};
use crate::particles::Particles;
use crate::timestep::TimeStepControl;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Default neighbour-list skin, in spacings: the list holds pairs up to the support plus this, and is rebuilt
/// when a particle has moved half of it.
pub const DEFAULT_NEIGHBOUR_SKIN: Real = 0.2;

/// Numerical settings of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SolverSettings {
    /// Particle spacing dx, m.
    pub spacing: Real,
    /// h / dx (paper: 1.2).
    pub smoothing_ratio: Real,
    /// Cut-off of the interaction between bodies in units of dx (paper: 1.0, eq. 13).
    pub contact_radius: Real,
    /// Courant number of the time step.
    pub cfl: Real,
    /// Plane strain, plane stress (2D) or full 3D.
    pub stress_state: StressState,
    /// Apply the CSPM kernel-gradient correction.
    pub correction: bool,
    /// Use the Jaumann (objective) stress rate; `false` is the paper as printed.
    pub jaumann: bool,
    /// Artificial viscosity, or `None`.
    pub viscosity: Option<ArtificialViscosity>,
    /// Artificial stress, or `None`.
    pub artificial_stress: Option<ArtificialStress>,
    /// Verlet skin of the neighbour list in units of dx: the list is rebuilt after a particle moved half of it.
    pub neighbour_skin: Real,
    /// Contact between bodies ([`crate::contact`]); default the paper's kernel-radius contact (eq. 13). A
    /// checkpoint records it by its description ([`Contact::description`]), not in the settings' encoding.
    #[serde(skip)]
    pub contact: Contact,
}

impl SolverSettings {
    /// The paper's settings (Imin & Geni 2014) at spacing `dx`: cubic spline, h = 1.2 dx, contact support 1.0 dx,
    /// CSPM, Jaumann rate, artificial viscosity (1, 1, 0.01), artificial stress (0.3, 4), CFL 0.3, plane strain.
    pub fn paper(spacing: Real) -> Self {
        SolverSettings {
            spacing,
            smoothing_ratio: 1.2,
            contact_radius: 1.0,
            cfl: 0.3,
            stress_state: StressState::PlaneStrain,
            correction: true,
            jaumann: true,
            viscosity: Some(ArtificialViscosity::DEFAULT),
            artificial_stress: Some(ArtificialStress::MONAGHAN),
            neighbour_skin: DEFAULT_NEIGHBOUR_SKIN,
            contact: Contact::kernel_radius(),
        }
    }

    /// Smoothing lengths within and between bodies.
    pub fn radii(&self) -> KernelRadii {
        KernelRadii::from_spacing(self.spacing, self.smoothing_ratio, self.contact_radius)
    }
}

/// One body to be simulated: its particles and material.
#[derive(Clone, Debug)]
pub struct BodySetup<const D: usize> {
    /// Name (for messages and outputs).
    pub name: String,
    /// Material.
    pub material: ElasticMaterial,
    /// Particle positions, m.
    pub positions: Vec<Vector<D>>,
    /// Volume of each particle (dx^D, or dx^2 per metre of thickness in 2D), m^D.
    pub particle_volume: Real,
    /// Volume of each particle where they differ (a graded model), m^D (empty: `particle_volume` for all).
    pub particle_volumes: Vec<Real>,
    /// Local spacing of each particle where it differs from [`SolverSettings::spacing`] (a graded model: the
    /// smoothing length is `smoothing_ratio` times it), m (empty: uniform). Only the total-Lagrangian solver
    /// takes graded particles.
    pub particle_spacings: Vec<Real>,
    /// Initial velocity of each particle (empty: at rest), m/s.
    pub velocities: Vec<Vector<D>>,
    /// Particles held fixed (empty: none).
    pub fixed: Vec<bool>,
    /// Particles whose motion along z is held, free in the other two directions (3D only; empty: none; the
    /// dynamics only, not [`crate::statics`]). Plane strain holds every particle: held end layers alone leave the
    /// layers within a kernel support of them free to move along z, as beside a free surface.
    pub held_along_z: Vec<bool>,
    /// Particles on the body's surface (empty: detected from the lattice, see [`detect_surface`]).
    pub surface: Vec<bool>,
    /// The body's contact surface for the surface contact ([`crate::equations::surface_contact`]; empty:
    /// none), particle indices into `positions`.
    pub contact_surface: Vec<crate::equations::surface_contact::SurfaceChain<D>>,
    /// The body's triangulated contact surface for the surface contact in 3D
    /// ([`crate::equations::surface_contact::SurfaceMesh`]; empty: none; 2D bodies use `contact_surface`),
    /// particle indices into `positions`.
    pub contact_mesh: Vec<crate::equations::surface_contact::SurfaceMesh<D>>,
    /// A rigid hub turning about a fixed axis ([`crate::motion`]; `None`: the body moves freely). Only the
    /// total-Lagrangian solver takes hubs.
    pub hub: Option<crate::motion::HubSetup<D>>,
}

/// A body as the solver keeps it.
#[derive(Clone, Debug)]
pub struct BodyInfo {
    /// Name.
    pub name: String,
    /// Material.
    pub material: ElasticMaterial,
    /// Hooke constants for the run's stress state.
    pub hooke: HookeConstants,
    /// P-wave speed, m/s.
    pub sound_speed: Real,
}

/// Particles are held along z in 3D models only.
fn check_held_along_z<const D: usize>(body: &BodySetup<D>) -> Result<(), SphError> {
    if D != 3 && body.held_along_z.iter().any(|&h| h) {
        return Err(SphError::InvalidSetup(format!(
            "body `{}`: particles held along z in a {D}D model",
            body.name
        )));
    }
    Ok(())
}

/// A hub's flags, inertia, torque and speed, checked.
fn check_hub<const D: usize>(
    name: &str,
    hub: &crate::motion::HubSetup<D>,
    n: usize,
) -> Result<(), SphError> {
    let bad = |what: String| {
        Err(SphError::InvalidSetup(format!(
            "body `{name}`: the hub's {what}"
        )))
    };
    if hub.members.len() != n {
        return bad(format!(
            "{} member flags for {n} particles",
            hub.members.len()
        ));
    }
    if !hub.members.iter().any(|&m| m) {
        return bad("ring holds no particle".into());
    }
    let finite = [
        ("torque", hub.torque),
        ("angular velocity", hub.angular_velocity),
    ];
    if let Some((what, v)) = finite.iter().find(|(_, v)| !v.is_finite()) {
        return bad(format!("{what} is {v}; it must be finite"));
    }
    if !(hub.added_inertia.is_finite() && hub.added_inertia >= 0.0) {
        return bad(format!(
            "added inertia is {}; it must be finite and not negative",
            hub.added_inertia
        ));
    }
    if hub.centre.iter().any(|c| !c.is_finite()) {
        return bad("centre is not finite".into());
    }
    Ok(())
}

/// What [`set_up`] makes of the settings and bodies.
pub(crate) struct Setup<const D: usize> {
    /// The settings.
    pub settings: SolverSettings,
    /// Kernel radii.
    pub radii: KernelRadii,
    /// The bodies.
    pub bodies: Vec<BodyInfo>,
    /// P-wave speed of each body, m/s.
    pub sound_speed: Vec<Real>,
    /// The particles of every body, in cell order.
    pub particles: Particles<D>,
    /// The time-step control at the smoothing length `radii.h`.
    pub clock: TimeStepControl,
    /// The surface flag given for each particle (cell order), if any.
    pub given_surface: Vec<Option<bool>>,
    /// The spacing of each particle (cell order), m: its body's where given, the settings' otherwise.
    pub spacing: Vec<Real>,
    /// Some particle's spacing differs from the settings' (a graded model): decided here, once.
    pub graded: bool,
    /// The particles held along z (solver order).
    pub held_along_z: Vec<u32>,
}

/// Checks the settings and bodies and builds the particles; particles are reordered by cell for memory locality
/// (see [`Particles::original_index`]).
pub(crate) fn set_up<K: Kernel, const D: usize>(
    settings: SolverSettings,
    bodies: &[BodySetup<D>],
) -> Result<Setup<D>, SphError> {
    check_settings::<D>(&settings)?;
    if bodies.len() > u16::MAX as usize {
        return Err(SphError::InvalidSetup(format!(
            "{} bodies; at most {} are supported",
            bodies.len(),
            u16::MAX
        )));
    }
    let mut particles = Particles::<D>::default();
    let mut infos = Vec::with_capacity(bodies.len());
    for (b, body) in bodies.iter().enumerate() {
        let n = body.positions.len();
        if n == 0 {
            return Err(SphError::InvalidSetup(format!(
                "body `{}` has no particles",
                body.name
            )));
        }
        let lens = [
            ("velocities", body.velocities.len()),
            ("fixed flags", body.fixed.len()),
            ("held-along-z flags", body.held_along_z.len()),
            ("surface flags", body.surface.len()),
            ("particle volumes", body.particle_volumes.len()),
            ("particle spacings", body.particle_spacings.len()),
        ];
        for (what, len) in lens {
            if len != 0 && len != n {
                return Err(SphError::InvalidSetup(format!(
                    "body `{}`: {len} {what} for {n} particles",
                    body.name
                )));
            }
        }
        if let Some(hub) = &body.hub {
            check_hub(&body.name, hub, n)?;
        }
        check_held_along_z(body)?;
        let mut sizes = body.particle_volumes.iter().chain(&body.particle_spacings);
        if let Some(bad) = sizes.find(|v| !(v.is_finite() && **v > 0.0)) {
            return Err(SphError::InvalidSetup(format!(
                    "body `{}`: a particle volume or spacing of {bad}; each must be positive and finite",
                    body.name
                )));
        }
        let m = body.material;
        let hooke = HookeConstants::of(&m, settings.stress_state);
        infos.push(BodyInfo {
            name: body.name.clone(),
            material: m,
            hooke,
            sound_speed: m.p_wave_speed(settings.stress_state),
        });
        for k in 0..n {
            let volume = body
                .particle_volumes
                .get(k)
                .copied()
                .unwrap_or(body.particle_volume);
            let mass = m.density * volume;
            let fixed = body.fixed.get(k).copied().unwrap_or(false);
            let mut v = if fixed {
                Vector::<D>::zeros()
            } else {
                body.velocities
                    .get(k)
                    .copied()
                    .unwrap_or_else(Vector::<D>::zeros)
            };
            if body.held_along_z.get(k).copied().unwrap_or(false) {
                v[D - 1] = 0.0;
            }
            particles.push(body.positions[k], v, mass, m.density, b as u16, fixed);
        }
    }
    let radii = settings.radii();
    let given_surface: Vec<Option<bool>> = bodies
        .iter()
        .flat_map(|b| (0..b.positions.len()).map(move |k| b.surface.get(k).copied()))
        .collect();
    let order = CellGrid::new(&particles.position, radii.max_support::<K>()).sorted_order();
    particles.permute(&order);
    let held_along_z = held_along_z(bodies, &order);
    let given_surface: Vec<Option<bool>> =
        order.iter().map(|&k| given_surface[k as usize]).collect();
    let dx = settings.spacing;
    let given_spacing: Vec<Real> = bodies
        .iter()
        .flat_map(|b| match b.particle_spacings.is_empty() {
            true => vec![dx; b.positions.len()],
            false => b.particle_spacings.clone(),
        })
        .collect();
    let spacing: Vec<Real> = order.iter().map(|&k| given_spacing[k as usize]).collect();
    let graded = spacing.iter().any(|&s| s != dx);
    let sound_speed = infos.iter().map(|b| b.sound_speed).collect();
    let mut clock = TimeStepControl::new(settings.cfl, radii.h);
    clock.set_floor_from(infos.iter().map(|b| b.sound_speed).fold(0.0, Real::max));
    Ok(Setup {
        settings,
        radii,
        bodies: infos,
        sound_speed,
        particles,
        clock,
        given_surface,
        spacing,
        graded,
        held_along_z,
    })
}

/// The particles held along z, in the solver's order `order` (cell order: `order[i]` is the given index of
/// particle `i`).
fn held_along_z<const D: usize>(bodies: &[BodySetup<D>], order: &[u32]) -> Vec<u32> {
    let given: Vec<bool> = bodies
        .iter()
        .flat_map(|b| (0..b.positions.len()).map(move |k| b.held_along_z.get(k) == Some(&true)))
        .collect();
    (0..order.len() as u32)
        .filter(|&i| given[order[i as usize] as usize])
        .collect()
}

/// The surface layer of the initial configuration from `neighbours` (a list of at least the largest support):
/// the given flags where there are, else [`detect_surface`]; each particle's depth below it ([`surface_depth`],
/// capped at the support); outward normals ([`surface_normals`]).
pub(crate) fn surface_state<K: Kernel, const D: usize>(
    particles: &mut Particles<D>,
    neighbours: &NeighbourList,
    radii: &KernelRadii,
    spacing: Real,
    given_surface: &[Option<bool>],
) {
    let detected = detect_surface(particles, neighbours, spacing);
    let surface: Vec<bool> = given_surface
        .iter()
        .zip(&detected)
        .map(|(g, d)| g.unwrap_or(*d))
        .collect();
    particles.depth = surface_depth(particles, neighbours, &surface, radii.max_support::<K>());
    particles.normal = surface_normals::<K, D>(particles, neighbours, radii.h);
}

/// Outward surface normals `n_i = -sum_j V_j grad_i W_ij / |...|` over the particle's own body (the kernel
/// gradient sum vanishes inside a full support and points inwards near a surface); zero where the sum is
/// below 1% of 1/h.
pub(crate) fn surface_normals<K: Kernel, const D: usize>(
    p: &Particles<D>,
    nb: &NeighbourList,
    h: Real,
) -> Vec<Vector<D>> {
    (0..p.len())
        .into_par_iter()
        .map(|i| {
            let mut g = Vector::<D>::zeros();
            for &j in nb.of(i) {
                let j = j as usize;
                if p.body[j] != p.body[i] {
                    continue;
                }
                let x_ij = p.position[i] - p.position[j];
                let r = x_ij.norm();
                if r > 0.0 && r < K::SUPPORT * h {
                    g += x_ij * (p.volume(j) * K::dw_dr::<D>(r, h) / r);
                }
            }
            let len = g.norm();
            if len * h > 1e-2 {
                -g / len
            } else {
                Vector::<D>::zeros()
            }
        })
        .collect()
}

/// Lattice neighbours within 1.5 dx of a particle inside a square (2D: 8) or cubic (3D: 18) lattice.
fn interior_lattice_neighbours(dim: usize) -> usize {
    if dim == 2 {
        8
    } else {
        18
    }
}

/// Marks the particles with fewer neighbours of their own body within 1.5 dx than a lattice particle inside
/// the body has: the surface layer of a body sampled on a square or cubic lattice.
pub(crate) fn detect_surface<const D: usize>(
    p: &Particles<D>,
    neighbours: &NeighbourList,
    spacing: Real,
) -> Vec<bool> {
    let r2 = (1.5 * spacing).powi(2);
    let full = interior_lattice_neighbours(D);
    (0..p.len())
        .into_par_iter()
        .map(|i| {
            let count = neighbours
                .of(i)
                .iter()
                .filter(|&&j| {
                    p.body[j as usize] == p.body[i]
                        && (p.position[j as usize] - p.position[i]).norm_squared() < r2
                })
                .count();
            count < full
        })
        .collect()
}

/// Distance of each particle to the nearest surface particle of its own body (0 on the surface), capped at `cap`.
fn surface_depth<const D: usize>(
    p: &Particles<D>,
    neighbours: &NeighbourList,
    surface: &[bool],
    cap: Real,
) -> Vec<Real> {
    (0..p.len())
        .into_par_iter()
        .map(|i| {
            if surface[i] {
                return 0.0;
            }
            neighbours
                .of(i)
                .iter()
                .map(|&j| j as usize)
                .filter(|&j| surface[j] && p.body[j] == p.body[i])
                .map(|j| (p.position[j] - p.position[i]).norm())
                .fold(cap, Real::min)
        })
        .collect()
}

fn check_settings<const D: usize>(s: &SolverSettings) -> Result<(), SphError> {
    let bad = |what: &str| Err(SphError::InvalidSetup(what.to_string()));
    if !(2..=3).contains(&D) {
        return bad("the solver runs in 2 or 3 dimensions");
    }
    if !(s.spacing > 0.0 && s.spacing.is_finite()) {
        return bad("spacing must be positive");
    }
    if !(s.smoothing_ratio > 0.0
        && s.contact_radius > 0.0
        && s.cfl > 0.0
        && s.cfl <= 1.0
        && s.neighbour_skin >= 0.0)
    {
        return bad("smoothing ratio, contact support and skin must be positive and 0 < cfl <= 1");
    }
    if (D == 3) != (s.stress_state == StressState::ThreeD) {
        return bad("3D runs use StressState::ThreeD and 2D runs plane strain or plane stress");
    }
    Ok(())
}
