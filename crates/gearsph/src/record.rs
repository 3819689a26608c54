//! What a run records as it goes ([`Recorder`]: history and probe rows, snapshots, the field frames of the
//! figures ([`FieldFrame`]; 3D: the mid-face section), tooth profiles, the peak stress), the rest of a run's
//! state that checkpoints save ([`RunState`]), and what a run produced ([`RunResult`]). The run loop feeds it;
//! outputs and reports read it.

use crate::face_load::{contact_centroid_z, FaceLoad};
pub use crate::field_frame::FieldFrame;
use crate::gear_stress::{root_stress, GEAR_NAMES};
use crate::model::{GearModel, Model};
use crate::output::{write_atomic, Table};
use crate::probes::{read_all, Probe, Reading};
use crate::provenance::Provenance;
use crate::vtk::{write_pvd, write_vtu, Field, FieldData};
use crate::AppResult;
use serde::{Deserialize, Serialize};
use sph::diagnostics::{body_stats, von_mises_field};
use sph::interpolate::interpolate;
use sph::{Simulation, Vector};
use std::path::Path;

/// Stress along the driven tooth's flank at one time.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Profile {
    /// The requested profile time (output.profile_times), s.
    pub time: f64,
    /// The simulated time of the step it was taken at (the first at or after `time`), s.
    pub sampled_time: f64,
    /// Columns `radius_m, arc_length_m, von_mises_pa, sigma_xx_pa, sigma_normal_pa, sigma_tangential_pa`.
    pub table: Table,
    /// The load along the face at that time (3D gear pairs with the surface contact).
    pub face_load: Option<FaceLoad>,
}

/// What a run produced, for callers that post-process several runs (`reproduce`).
#[derive(Debug, Clone)]
pub struct RunResult {
    /// history.csv as a table.
    pub history: Table,
    /// Tooth profiles at the profile times.
    pub profiles: Vec<Profile>,
    /// Field snapshots (3D: the mid-face section).
    pub frames: Vec<FieldFrame>,
    /// summary.json.
    pub summary: serde_json::Value,
    /// Working pitch radius of the driven gear, m (gear cases).
    pub driven_pitch_radius: Option<f64>,
    /// Particle spacing, m.
    pub spacing: f64,
}

/// The largest von Mises stress of a run so far: its value, when and where.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Peak<const D: usize> {
    /// von Mises stress, Pa.
    pub value: f64,
    /// Simulated time, s.
    pub time: f64,
    /// Position, m.
    pub position: Vector<D>,
}

impl<const D: usize> Peak<D> {
    /// No peak yet: zero at time 0 and the origin.
    pub fn none() -> Self {
        Peak {
            value: 0.0,
            time: 0.0,
            position: Vector::<D>::zeros(),
        }
    }
}

/// What a run has recorded so far (saved in checkpoints).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(crate) struct Recorder<const D: usize> {
    pub(crate) history: Table,
    pub(crate) probes: Table,
    pub(crate) pvd: Vec<(f64, String)>,
    pub(crate) frames: Vec<FieldFrame>,
    pub(crate) profiles: Vec<Profile>,
    pub(crate) peak: Peak<D>,
}

/// Everything of a run besides the solver that determines its later outputs (saved in checkpoints, the
/// provenance beside it).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(crate) struct RunState<const D: usize> {
    pub(crate) rec: Recorder<D>,
    pub(crate) next_history: f64,
    pub(crate) next_snapshot: f64,
    /// Index of the next profile time in the sorted `output.profile_times`.
    pub(crate) next_profile: usize,
    pub(crate) next_checkpoint: f64,
    pub(crate) checkpoint_interval: Option<f64>,
    pub(crate) figures: bool,
    #[serde(skip)]
    pub(crate) provenance: Provenance,
}

/// The history columns of a model: bodies `names`, `gear` the gear pair if there is one.
pub(crate) fn history_columns(
    names: &[String],
    dim: usize,
    gear: Option<&GearModel>,
) -> Vec<String> {
    let mut c: Vec<String> = [
        "time_s",
        "max_von_mises_pa",
        "max_sigma_xx_pa",
        "min_sigma_xx_pa",
        "kinetic_energy_j",
        "strain_energy_j",
        "contact_force_n",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for n in names {
        for q in [
            "max_von_mises_pa",
            "max_sigma_xx_pa",
            "min_sigma_xx_pa",
            "kinetic_energy_j",
            "vx_m_s",
            "vy_m_s",
        ] {
            c.push(format!("{n}.{q}"));
        }
        if dim == 3 {
            c.push(format!("{n}.vz_m_s"));
        }
    }
    c.extend([
        "min_body_distance_m".to_string(),
        "contact_width_m".to_string(),
        "hourglass_energy_j".to_string(),
        "max_contact_pressure_pa".to_string(),
    ]);
    if let Some(gm) = gear {
        c.extend(GEAR_NAMES.iter().map(|g| format!("{g}.root_stress_pa")));
        for (name, hub) in GEAR_NAMES.iter().zip(&gm.hubs) {
            if hub.is_some() {
                c.extend(HUB_COLUMNS.iter().map(|q| format!("{name}.{q}")));
            }
        }
        if has_transmission_error(gm) {
            c.push("transmission_error_m".to_string());
        }
        if gm.face.is_some() {
            c.push("contact_centroid_z_m".to_string());
        }
    }
    c
}

/// The columns of a gear on its axis, in the gear's sense of rotation: its angle, angular velocity, the torque
/// of the gear body on its hub and the work of the applied torque.
const HUB_COLUMNS: [&str; 4] = [
    "angle_rad",
    "omega_rad_s",
    "hub_torque_n_m",
    "torque_work_j",
];

/// The transmission error is defined when the driver turns on its axis and the driven gear does too or is held
/// at its rim (angle 0).
fn has_transmission_error(gm: &GearModel) -> bool {
    gm.hubs[0].is_some() && (gm.hubs[1].is_some() || gm.held_particles > 0)
}

/// The hub columns of each gear on its axis, and the transmission error
/// `r_b2 phi_2 - r_b1 phi_1` (angles in each gear's sense of rotation: negative when the driven gear lags).
fn hub_row<const D: usize>(solver: &impl Simulation<D>, gm: &GearModel, row: &mut Vec<f64>) {
    let hubs = solver.hubs();
    let mut arcs = [0.0; 2];
    for (k, gear_hub) in gm.hubs.iter().enumerate() {
        let Some(gh) = gear_hub else { continue };
        let Some(hub) = hubs.iter().find(|h| h.body() == k) else {
            continue;
        };
        let st = hub.state();
        row.extend([
            gh.sense * st.angle,
            gh.sense * st.omega,
            gh.sense * st.reaction_torque,
            st.work,
        ]);
        arcs[k] = gh.base_radius * gh.sense * st.angle;
    }
    if has_transmission_error(gm) {
        row.push(arcs[1] - arcs[0]);
    }
}

pub(crate) fn probe_columns(dim: usize) -> Vec<String> {
    let mut c: Vec<&str> = vec![
        "time_s",
        "probe",
        "sigma_xx_pa",
        "sigma_yy_pa",
        "sigma_zz_pa",
        "sigma_xy_pa",
    ];
    if dim == 3 {
        c.extend(["sigma_xz_pa", "sigma_yz_pa"]);
    }
    c.extend(["von_mises_pa", "vx_m_s", "vy_m_s"]);
    if dim == 3 {
        c.push("vz_m_s");
    }
    // Appended, so that the columns before keep their places.
    c.extend(["x_m", "y_m"]);
    if dim == 3 {
        c.push("z_m");
    }
    c.into_iter().map(String::from).collect()
}

impl<const D: usize> Recorder<D> {
    /// Appends a history row (and a row for each of the `probes`); `distance` and `width` are its columns
    /// `min_body_distance_m` and `contact_width_m`, followed by `hourglass_energy_j`,
    /// `max_contact_pressure_pa`, the root stress of each gear over its `fillets` (solver indices) and the columns
    /// of the gears on their axes.
    pub(crate) fn record_history(
        &mut self,
        solver: &impl Simulation<D>,
        probes: &mut [Probe<D>],
        gear: Option<&GearModel>,
        distance: f64,
        width: f64,
        fillets: &[Vec<usize>],
    ) {
        let mut stats = body_stats(solver);
        // A hub's lumped inertia (the unmodelled part of the gear, the shaft) moves with it.
        for hub in solver.hubs() {
            stats[hub.body()].kinetic_energy += hub.lumped_kinetic_energy();
        }
        let forces = solver.contact_forces();
        let mut row = vec![solver.time()];
        let max_vm = stats.iter().map(|b| b.max_von_mises).fold(0.0, f64::max);
        row.push(max_vm);
        row.push(
            stats
                .iter()
                .map(|b| b.max_sigma_xx)
                .fold(f64::NEG_INFINITY, f64::max),
        );
        row.push(
            stats
                .iter()
                .map(|b| b.min_sigma_xx)
                .fold(f64::INFINITY, f64::min),
        );
        row.push(stats.iter().map(|b| b.kinetic_energy).sum());
        row.push(stats.iter().map(|b| b.strain_energy).sum());
        // Equal and opposite forces act on the bodies in contact: half the sum of magnitudes.
        row.push(0.5 * forces.iter().map(|f| f.norm()).sum::<f64>());
        for b in &stats {
            row.extend([
                b.max_von_mises,
                b.max_sigma_xx,
                b.min_sigma_xx,
                b.kinetic_energy,
            ]);
            let v = b.com_velocity();
            row.extend(v.iter().copied());
        }
        row.extend([
            distance,
            width,
            solver.stabilisation_energy(),
            solver.max_contact_pressure(),
        ]);
        row.extend(fillets.iter().map(|f| root_stress(solver, f)));
        if let Some(gm) = gear {
            hub_row(solver, gm, &mut row);
            if gm.face.is_some() {
                row.push(contact_centroid_z(solver));
            }
        }
        for b in &stats {
            if b.max_von_mises > self.peak.value {
                self.peak = Peak {
                    value: b.max_von_mises,
                    time: solver.time(),
                    position: b.max_von_mises_position,
                };
            }
        }
        self.history.rows.push(row);
        for (k, reading) in read_all(probes, solver).into_iter().enumerate() {
            self.probes.rows.push(probe_row(solver.time(), k, &reading));
        }
    }

    pub(crate) fn write_snapshot(
        &mut self,
        solver: &impl Simulation<D>,
        dir: &Path,
    ) -> AppResult<()> {
        let p = solver.particles();
        let n = p.len();
        let points: Vec<[f64; 3]> = p.position.iter().map(pad3).collect();
        let velocity: Vec<f64> = p.velocity.iter().flat_map(pad3).collect();
        let mut stress = Vec::with_capacity(9 * n);
        for i in 0..n {
            let s = &p.stress[i];
            for r in 0..3 {
                for c in 0..3 {
                    stress.push(if r < D && c < D {
                        s[(r, c)]
                    } else if r == 2 && c == 2 {
                        p.stress_zz[i]
                    } else {
                        0.0
                    });
                }
            }
        }
        let vm = von_mises_field(solver);
        let body: Vec<i32> = p.body.iter().map(|&b| b as i32).collect();
        let fixed: Vec<u8> = p.fixed.iter().map(|&f| f as u8).collect();
        let name = format!("snapshots/snapshot_{:04}.vtu", self.pvd.len());
        write_vtu(
            &dir.join(&name),
            &points,
            &[
                Field {
                    name: "velocity",
                    components: 3,
                    data: FieldData::F64(&velocity),
                },
                Field {
                    name: "stress",
                    components: 9,
                    data: FieldData::F64(&stress),
                },
                Field {
                    name: "von_mises",
                    components: 1,
                    data: FieldData::F64(&vm),
                },
                Field {
                    name: "density",
                    components: 1,
                    data: FieldData::F64(&p.density),
                },
                Field {
                    name: "body",
                    components: 1,
                    data: FieldData::I32(&body),
                },
                Field {
                    name: "fixed",
                    components: 1,
                    data: FieldData::U8(&fixed),
                },
            ],
        )?;
        self.pvd.push((solver.time(), name));
        write_pvd(&dir.join("snapshots.pvd"), &self.pvd)?;
        self.frames.push(FieldFrame::capture(solver, &vm));
        Ok(())
    }

    pub(crate) fn record_profile(
        &mut self,
        solver: &impl Simulation<D>,
        gear: &GearModel,
        requested: f64,
    ) {
        let points: Vec<Vector<D>> = gear
            .driven_flank
            .iter()
            .map(|f| Vector::<D>::from_fn(|k, _| if k < 2 { f.point[k] } else { 0.0 }))
            .collect();
        let mut table = Table::new(
            [
                "radius_m",
                "arc_length_m",
                "von_mises_pa",
                "sigma_xx_pa",
                "sigma_normal_pa",
                "sigma_tangential_pa",
            ]
            .iter()
            .map(|s| s.to_string())
            .collect(),
        );
        for (f, s) in gear
            .driven_flank
            .iter()
            .zip(interpolate(solver, &points, Some(1)))
        {
            let Some(s) = s else { continue };
            let n = Vector::<D>::from_fn(|k, _| if k < 2 { f.normal[k] } else { 0.0 });
            let t = Vector::<D>::from_fn(|k, _| if k < 2 { f.tangent[k] } else { 0.0 });
            table.rows.push(vec![
                f.radius,
                f.arc_length,
                s.von_mises,
                s.stress[(0, 0)],
                n.dot(&(s.stress * n)),
                t.dot(&(s.stress * t)),
            ]);
        }
        self.profiles.push(Profile {
            time: requested,
            sampled_time: solver.time(),
            table,
            face_load: gear.face.and_then(|face| FaceLoad::of(solver, gear, face)),
        });
    }
}

/// A row of probes.csv: time, probe index, the fields (NaN, written as empty cells, when there are none) and
/// the position.
fn probe_row<const D: usize>(time: f64, probe: usize, reading: &Reading<D>) -> Vec<f64> {
    let mut r = vec![time, probe as f64];
    let fields = 4 + 1 + D + if D == 3 { 2 } else { 0 };
    match &reading.sample {
        Some(s) => {
            let st = s.stress;
            r.extend([
                st[(0, 0)],
                st[(1, 1)],
                if D == 3 { st[(2, 2)] } else { s.stress_zz },
                st[(0, 1)],
            ]);
            if D == 3 {
                r.extend([st[(0, 2)], st[(1, 2)]]);
            }
            r.push(s.von_mises);
            r.extend(s.velocity.iter().copied());
        }
        None => r.extend(std::iter::repeat_n(f64::NAN, fields)),
    }
    r.extend(reading.position.iter().copied());
    r
}

pub(crate) fn pad3<const D: usize>(x: &Vector<D>) -> [f64; 3] {
    let mut p = [0.0; 3];
    for (k, c) in x.iter().take(3).enumerate() {
        p[k] = *c;
    }
    p
}

impl<const D: usize> Recorder<D> {
    /// Writes history.csv and probes.csv as recorded so far.
    pub(crate) fn write_tables(&self, model: &Model<D>, dir: &Path) -> AppResult<()> {
        write_atomic(&dir.join("history.csv"), self.history.to_csv().as_bytes())?;
        write_probes(&self.probes, model, dir)
    }
}

fn write_probes<const D: usize>(probes: &Table, model: &Model<D>, dir: &Path) -> AppResult<()> {
    let mut s = probes.columns.join(",");
    s.push('\n');
    for r in &probes.rows {
        let name = &model.probes[r[1] as usize].name;
        let mut line = vec![format!("{:e}", r[0]), name.clone()];
        // A space probe with no particle near it has no fields: empty cells, not NaN.
        line.extend(r[2..].iter().map(|v| {
            if v.is_nan() {
                String::new()
            } else {
                format!("{v:e}")
            }
        }));
        s.push_str(&line.join(","));
        s.push('\n');
    }
    write_atomic(&dir.join("probes.csv"), s.as_bytes())
}
