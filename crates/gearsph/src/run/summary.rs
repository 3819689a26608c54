//! summary.json: what ran (program, case, scheme, provenance), how it ended, its size and cost, and its peaks
//! (stress, contact force and pressure, root stress, tooth profiles) with the gear pair's numbers.

use super::state::Run;
use super::stepping::Outcome;
use super::{contact_name, RunSolver};
use crate::gear_stress::{contact_curvature, GEAR_NAMES};
use crate::model::GearModel;
use crate::output::{face_load_file_name, profile_file_name, CHECKPOINT_FILE};
use crate::provenance::{unix_seconds, utc_string, Provenance};
use crate::record::pad3;
use serde_json::json;
use sph::Kernel;

impl<S: RunSolver<D>, const D: usize> Run<'_, S, D> {
    /// The summary of the run as it ended with `outcome`, and the driven gear's working pitch radius (gear
    /// cases).
    pub(super) fn summary(
        &self,
        provenance: &Provenance,
        outcome: &Outcome,
    ) -> (serde_json::Value, Option<f64>) {
        let case = &self.case;
        let dir = self.dir();
        let n = self.particles;
        let steps = self.solver.step_count();
        let wall = provenance.wall_time_s;
        let mut summary = json!({
            "program": "gearsph",
            "version": env!("CARGO_PKG_VERSION"),
            "command_line": provenance.command_line,
            "threads": provenance.threads,
            "started_unix_s": provenance.started_unix_s,
            "started_utc": utc_string(provenance.started_unix_s),
            "ended_unix_s": unix_seconds(),
            "ended_utc": utc_string(unix_seconds()),
            "resumed": provenance.resumed.iter().map(|s| json!({
                "command_line": s.command_line,
                "threads": s.threads,
                "started_unix_s": s.started_unix_s,
                "started_utc": utc_string(s.started_unix_s),
                "ended_unix_s": s.ended_unix_s,
                "from_time_s": s.from_time_s,
                "from_step": s.from_step,
            })).collect::<Vec<_>>(),
            "status": outcome.status(),
            "title": case.title,
            "dimension": D,
            "kernel": <S::Kernel as Kernel>::NAME,
            "scheme": case.solver.scheme.name(),
            "formulation": S::FORMULATION_NAME,
            "contact": contact_name(case),
            "spacing_m": case.discretization.spacing,
            "particles": n,
            "steps": steps,
            "simulated_time_s": self.solver.time(),
            "wall_time_s": wall,
            "particle_steps_per_second": n as f64 * steps as f64 / wall.max(1e-9),
            "peak_von_mises_pa": self.st.rec.peak.value,
            "peak_time_s": self.st.rec.peak.time,
            "peak_position_m": pad3(&self.st.rec.peak.position),
            "bodies": self.model.bodies.iter().map(|b| json!({"name": b.name, "particles": b.positions.len(),
                "held": b.fixed.iter().filter(|&&f| f).count()})).collect::<Vec<_>>(),
            "snapshots": self.st.rec.pvd.len(),
            "last_snapshot": self.st.rec.pvd.last().map(|e| e.1.clone()),
            "interrupted": matches!(outcome, Outcome::Interrupted),
            "checkpoint": dir.join(CHECKPOINT_FILE).is_file().then_some(CHECKPOINT_FILE),
            "failed": match outcome { Outcome::Failed(f) => Some(f.message.clone()), _ => None },
            "failure": match outcome { Outcome::Failed(f) => f.details.clone(), _ => serde_json::Value::Null },
        });
        summary["peak_contact_force_n"] = self.column_peak("contact_force_n").into();
        summary["peak_contact_pressure_pa"] = self.column_peak("max_contact_pressure_pa").into();
        let mut driven_pitch_radius = None;
        if let Some(g) = &self.model.gear {
            driven_pitch_radius = Some(g.pair.working_pitch_radii().1);
            self.gear_summary(&mut summary, g);
        }
        (summary, driven_pitch_radius)
    }

    /// The largest value of a history column (0 if it is missing or never positive).
    fn column_peak(&self, name: &str) -> f64 {
        self.st
            .rec
            .history
            .column(name)
            .unwrap_or_default()
            .into_iter()
            .fold(0.0, f64::max)
    }

    /// The gear pair's part of the summary: peak root stresses, the pair's numbers, the tooth profiles.
    fn gear_summary(&self, summary: &mut serde_json::Value, g: &GearModel) {
        let (r1, r2) = g.pair.working_pitch_radii();
        let roots: Vec<f64> = GEAR_NAMES
            .iter()
            .map(|n| self.column_peak(&format!("{n}.root_stress_pa")))
            .collect();
        summary["peak_root_stress_pa"] = roots.iter().cloned().fold(0.0, f64::max).into();
        summary["peak_root_stress_by_gear_pa"] = json!({"driver": roots[0], "driven": roots[1]});
        let (contact_radius, reduced) = contact_curvature(g);
        summary["gear_pair"] = json!({
            "contact_radius_driven_m": contact_radius,
            "reduced_radius_m": reduced,
            "center_distance_m": g.pair.centre_distance(),
            "working_pressure_angle_deg": g.pair.working_pressure_angle().to_degrees(),
            "contact_ratio": g.pair.contact_ratio(),
            "backlash_m": g.pair.backlash(),
            "driver_working_pitch_radius_m": r1,
            "driven_working_pitch_radius_m": r2,
            "driver_angular_velocity_rad_s": g.driver_omega,
            "held_particles": g.held_particles,
        });
        summary["profiles"] = self.st.rec
            .profiles
            .iter()
            .map(|p| {
                let vm = p.table.column("von_mises_pa").unwrap_or_default();
                let r = p.table.column("radius_m").unwrap_or_default();
                let (k, max) = vm.iter().enumerate().fold((0, 0.0), |acc, (k, &v)| if v > acc.1 { (k, v) } else { acc });
                let mut entry = json!({"time_s": p.time, "sampled_time_s": p.sampled_time, "max_von_mises_pa": max, "max_radius_m": r.get(k).copied().unwrap_or(f64::NAN),
                       "file": profile_file_name(p.time)});
                if let Some(f) = &p.face_load {
                    entry["face_load_factor"] = f.factor().into();
                    entry["face_load_centroid_z_m"] = f.centroid_z().into();
                    entry["face_load_file"] = face_load_file_name(p.time).into();
                }
                entry
            })
            .collect::<Vec<_>>()
            .into();
    }
}
