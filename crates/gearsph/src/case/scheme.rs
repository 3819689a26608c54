//! The scheme rules in one table: which contact models a case can name (`solver.contact`), with which
//! formulation, dimension and particle model each goes, how its settings are made from the case, and the
//! messages that refuse the rest. The case's validation, the model builder and `gearsph mesh` read them here.
//!
//! Adding a contact model: its file in `sph::contact` (settings implementing `BuildContact`, the model
//! implementing `ContactModel`) and its row in [`CONTACT_ROWS`].

use super::choices::CaseChoice;
use super::{Case, ContactChoice, Dimension, FormulationChoice, Problem};
use sph::contact::none::NoContactSettings;
use sph::equations::penalty::PenaltySettings;
use sph::equations::surface_contact::SurfaceContactSettings;
use sph::Contact;

/// How a gear pair is put in touch before the run, for a contact model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GearTouch {
    /// The particle surfaces one contact radius apart (eq. 13).
    KernelRadius,
    /// The closest particles of the two gears one penalty contact distance apart.
    PenaltyDistance,
    /// The exact outlines in touch at the contact point (surfaces on the outlines, or no contact at all).
    ExactOutlines,
}

/// One contact model a case can name.
#[derive(Debug)]
pub struct ContactRow {
    /// The name in case files (`solver.contact`).
    pub name: &'static str,
    /// What it is, for messages.
    pub summary: &'static str,
    /// The formulations it goes with.
    pub formulations: &'static [FormulationChoice],
    /// It is implemented in 3D.
    pub three_d: bool,
    /// It takes graded particles (a spacing per particle).
    pub graded: bool,
    /// It has Coulomb friction (`solver.friction`).
    pub friction: bool,
    /// Gears need surface-fitted layers for it (their outermost layer carries its surface).
    pub fitted_gears: bool,
    /// How a gear pair is put in touch.
    pub touch: GearTouch,
    /// Its settings, from the case.
    pub contact: fn(&Case) -> Contact,
}

const BOTH: &[FormulationChoice] = &[
    FormulationChoice::UpdatedLagrangian,
    FormulationChoice::TotalLagrangian,
];

/// Every contact model, in the order `gearsph` lists them.
pub const CONTACT_ROWS: &[ContactRow] = &[
    ContactRow {
        name: "kernel_radius",
        summary: "the per-body-pair kernel radius of Imin & Geni (2014) eq. (13), through the \
                  updated-Lagrangian pair sums",
        formulations: &[FormulationChoice::UpdatedLagrangian],
        three_d: true,
        graded: false,
        friction: false,
        fitted_gears: false,
        touch: GearTouch::KernelRadius,
        contact: |_| Contact::kernel_radius(),
    },
    ContactRow {
        name: "penalty",
        summary: "penalty springs between particles of different bodies",
        formulations: BOTH,
        three_d: true,
        graded: false,
        friction: false,
        fitted_gears: false,
        touch: GearTouch::PenaltyDistance,
        contact: |case| Contact::new(penalty_settings(case)),
    },
    ContactRow {
        name: "surface",
        summary: "surface-to-surface penalty contact at the bodies' exact surfaces, with Coulomb friction",
        formulations: &[FormulationChoice::TotalLagrangian],
        three_d: true,
        graded: true,
        friction: true,
        fitted_gears: true,
        touch: GearTouch::ExactOutlines,
        contact: |case| Contact::new(surface_contact_settings(case)),
    },
    ContactRow {
        name: "none",
        summary: "no contact: bodies pass through each other (free-vibration and wave tests)",
        formulations: BOTH,
        three_d: true,
        graded: true,
        friction: false,
        fitted_gears: false,
        touch: GearTouch::ExactOutlines,
        contact: |_| Contact::new(NoContactSettings),
    },
];

/// `(name, choice)` of every row, for the case reader.
pub(super) const CONTACT_CHOICES: &[(&str, ContactChoice)] = &choices::<{ CONTACT_ROWS.len() }>();

const fn choices<const N: usize>() -> [(&'static str, ContactChoice); N] {
    let mut out = [("", ContactChoice(&CONTACT_ROWS[0])); N];
    let mut i = 0;
    while i < N {
        out[i] = (CONTACT_ROWS[i].name, ContactChoice(&CONTACT_ROWS[i]));
        i += 1;
    }
    out
}

impl ContactChoice {
    /// The row of the contact named `name`; panics for a name not in [`CONTACT_ROWS`] (the names the program
    /// itself uses are tested).
    pub fn named(name: &str) -> ContactChoice {
        CONTACT_CHOICES
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, c)| *c)
            .unwrap_or_else(|| panic!("no contact model named `{name}`"))
    }

    /// Its row in the table.
    pub fn row(self) -> &'static ContactRow {
        self.0
    }

    /// The contact's settings for `case`.
    pub fn contact(self, case: &Case) -> Contact {
        (self.0.contact)(case)
    }
}

impl CaseChoice for ContactChoice {
    const CHOICES: &'static [(&'static str, Self)] = CONTACT_CHOICES;
}

fn formulation_name(f: FormulationChoice) -> &'static str {
    CaseChoice::name(f)
}

/// The penalty contact of a case (`solver.penalty`); its modulus is the bodies' largest, which the contact
/// takes at set-up.
pub fn penalty_settings(case: &Case) -> PenaltySettings {
    let pc = &case.solver.penalty;
    PenaltySettings {
        stiffness_scale: pc.stiffness_scale,
        damping: pc.damping,
        distance: pc.distance,
        ..PenaltySettings::default()
    }
}

/// The surface contact of a case (`solver.contact = "surface"`): stiffness scale and damping of
/// `solver.penalty`, `solver.friction`; its modulus and density are the bodies' largest, which the contact
/// takes at set-up.
pub fn surface_contact_settings(case: &Case) -> SurfaceContactSettings {
    let pc = &case.solver.penalty;
    SurfaceContactSettings {
        stiffness_scale: pc.stiffness_scale,
        damping: pc.damping,
        friction: case.solver.friction,
        ..SurfaceContactSettings::default()
    }
}

/// The problems of the case's combination of formulation, contact, dimension and particle model (and of hubs,
/// which only the total-Lagrangian formulation couples).
pub(super) fn combination_problems(case: &Case) -> Vec<Problem> {
    let s = &case.solver;
    let row = s.contact.row();
    let value = format!("\"{}\"", row.name);
    let mut out = Vec::new();
    let mut refuse = |key: &str, value: &str, why: String| {
        out.push(Problem::with_value(key, value.to_string(), why))
    };
    if !row.formulations.contains(&s.formulation) {
        let names: Vec<String> = row
            .formulations
            .iter()
            .map(|f| format!("\"{}\"", formulation_name(*f)))
            .collect();
        refuse(
            "solver.contact",
            &value,
            format!(
                "{} goes with solver.formulation = {}, not \"{}\"",
                row.summary,
                names.join(" or "),
                formulation_name(s.formulation)
            ),
        );
    }
    let three_d = case.domain.dimension == Dimension::Three;
    if three_d && !row.three_d {
        refuse(
            "solver.contact",
            &value,
            format!(
                "{} is implemented for 2D models; in 3D use \"penalty\"",
                row.summary
            ),
        );
    }
    if three_d && row.fitted_gears && !case.bodies.is_empty() {
        refuse(
            "solver.contact",
            &value,
            format!(
                "{} in 3D takes the triangulated surfaces of gear pairs; [[body]] shapes have none: use \"penalty\"",
                row.summary
            ),
        );
    }
    if let Some(g) = &case.gear_pair {
        for (key, c) in [
            ("gear_pair.driver.crowning", g.driver.crowning),
            ("gear_pair.driven.crowning", g.driven.crowning),
        ] {
            if c > 0.0 && !row.fitted_gears {
                refuse(
                    key,
                    &super::resolved::number(c),
                    "crowning relieves the contact surface: it needs solver.contact = \"surface\" (solver.scheme = \
                     \"recommended\")"
                        .into(),
                );
            }
        }
    }
    if s.friction > 0.0 && !row.friction {
        refuse(
            "solver.friction",
            &super::resolved::number(s.friction),
            "friction is a property of the surface contact; set solver.contact = \"surface\" or friction = 0"
                .into(),
        );
    }
    let d = &case.discretization;
    let layers_missing = case
        .gear_pair
        .as_ref()
        .is_some_and(|g| g.surface_layers == 0 && !d.is_graded());
    if let Some(g) = case.gear_pair.as_ref().filter(|g| g.has_axes()) {
        if s.formulation != FormulationChoice::TotalLagrangian {
            let (key, value) = match g.driven_axis() {
                Some(_) => ("gear_pair.driven.fixed", "\"axis\""),
                None => ("gear_pair.driver", "torque or inertia given"),
            };
            refuse(
                key,
                value,
                "gears on their axes (rigid hubs) need solver.formulation = \"total_lagrangian\" \
                 (solver.scheme = \"recommended\")"
                    .into(),
            );
        }
    }
    if row.fitted_gears && layers_missing {
        refuse(
            "gear_pair.surface_layers",
            "0",
            format!(
                "{} needs gears with surface-fitted layers (their outermost layer carries the contact surface): at \
                 least 1",
                row.summary
            ),
        );
    }
    out
}

/// Why graded particles cannot be used in `case`, if they cannot.
pub(super) fn graded_refusal(case: &Case) -> Option<String> {
    if case.gear_pair.is_none() {
        return Some(
            "graded particles are built along the gear surfaces: the case needs a [gear_pair]"
                .into(),
        );
    }
    if case.domain.dimension == Dimension::Three {
        return Some("graded particles are implemented for 2D gear models".into());
    }
    let s = &case.solver;
    if s.formulation != FormulationChoice::TotalLagrangian || !s.contact.row().graded {
        return Some(
            "graded particles need solver.formulation = \"total_lagrangian\" (a smoothing length per particle) \
             and a contact that takes a spacing per particle: solver.contact = \"surface\" (solver.scheme = \
             \"recommended\") or \"none\""
                .into(),
        );
    }
    None
}

/// Why `gearsph mesh` (static equilibrium of the surface contact) cannot analyse `case`, if it cannot.
pub fn mesh_refusal(case: &Case) -> Option<&'static str> {
    if case.gear_pair.is_none() {
        return Some("gearsph mesh needs a [gear_pair] in the case");
    }
    if case.domain.dimension != Dimension::Two {
        return Some(
            "domain.dimension = 3: gearsph mesh is implemented for 2D models (the surface contact is 2D)",
        );
    }
    if case.solver.formulation != FormulationChoice::TotalLagrangian {
        return Some(
            "solver.formulation = \"updated_lagrangian\": gearsph mesh needs the total-Lagrangian formulation \
             (solver.scheme = \"recommended\")",
        );
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_row_is_named_once_and_found_by_name() {
        for (i, row) in CONTACT_ROWS.iter().enumerate() {
            assert_eq!(ContactChoice::named(row.name).row().name, row.name);
            assert!(CONTACT_ROWS[i + 1..].iter().all(|r| r.name != row.name));
            assert!(!row.formulations.is_empty(), "{}", row.name);
        }
        assert_eq!(CONTACT_CHOICES.len(), CONTACT_ROWS.len());
    }
}
