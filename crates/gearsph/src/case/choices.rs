//! The names of the case keys that take one of a closed set of values: one table per type, which the reader,
//! the resolved case and the outputs all use.

use super::{
    ContactChoice, Correction, DrivenFixed, Faces, FormulationChoice, KernelChoice, Plane,
    ProbeFollow, Scheme, StressRate,
};

/// A value a case key names: `CHOICES` lists every value with its name in case files.
pub trait CaseChoice: Copy + PartialEq + 'static {
    /// Every value and its name.
    const CHOICES: &'static [(&'static str, Self)];

    /// The name in case files.
    fn name(self) -> &'static str {
        Self::CHOICES
            .iter()
            .find(|(_, v)| *v == self)
            .map_or("?", |(n, _)| n)
    }

    /// The names, quoted and separated by " | ", for messages and the resolved case.
    fn allowed() -> String {
        Self::CHOICES
            .iter()
            .map(|(n, _)| format!("\"{n}\""))
            .collect::<Vec<_>>()
            .join(" | ")
    }
}

// The two that the outputs name, also as inherent methods (no trait import needed).
impl ContactChoice {
    /// The name in case files.
    pub fn name(self) -> &'static str {
        CaseChoice::name(self)
    }
}

impl Scheme {
    /// The name in case files.
    pub fn name(self) -> &'static str {
        CaseChoice::name(self)
    }
}

impl CaseChoice for Plane {
    const CHOICES: &'static [(&'static str, Self)] =
        &[("strain", Plane::Strain), ("stress", Plane::Stress)];
}

impl CaseChoice for KernelChoice {
    const CHOICES: &'static [(&'static str, Self)] = &[
        ("cubic_spline", KernelChoice::CubicSpline),
        ("wendland_c2", KernelChoice::WendlandC2),
    ];
}

impl CaseChoice for Scheme {
    const CHOICES: &'static [(&'static str, Self)] = &[
        ("recommended", Scheme::Recommended),
        ("paper", Scheme::Paper),
    ];
}

impl CaseChoice for FormulationChoice {
    const CHOICES: &'static [(&'static str, Self)] = &[
        ("updated_lagrangian", FormulationChoice::UpdatedLagrangian),
        ("total_lagrangian", FormulationChoice::TotalLagrangian),
    ];
}

impl CaseChoice for Correction {
    const CHOICES: &'static [(&'static str, Self)] =
        &[("cspm", Correction::Cspm), ("none", Correction::None)];
}

impl CaseChoice for StressRate {
    const CHOICES: &'static [(&'static str, Self)] =
        &[("jaumann", StressRate::Jaumann), ("none", StressRate::None)];
}

impl CaseChoice for DrivenFixed {
    const CHOICES: &'static [(&'static str, Self)] = &[
        ("rim", DrivenFixed::Rim),
        ("none", DrivenFixed::None),
        ("axis", DrivenFixed::Axis),
    ];
}

impl CaseChoice for Faces {
    const CHOICES: &'static [(&'static str, Self)] =
        &[("free", Faces::Free), ("plane_strain", Faces::PlaneStrain)];
}

impl CaseChoice for ProbeFollow {
    const CHOICES: &'static [(&'static str, Self)] = &[
        ("material", ProbeFollow::Material),
        ("space", ProbeFollow::Space),
    ];
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names_are_distinct_and_round_trip<T: CaseChoice + std::fmt::Debug>() {
        for (i, (name, value)) in T::CHOICES.iter().enumerate() {
            assert_eq!(value.name(), *name, "{value:?}");
            assert!(T::CHOICES[i + 1..]
                .iter()
                .all(|(n, v)| n != name && v != value));
        }
    }

    #[test]
    fn every_table_round_trips() {
        names_are_distinct_and_round_trip::<Plane>();
        names_are_distinct_and_round_trip::<KernelChoice>();
        names_are_distinct_and_round_trip::<Scheme>();
        names_are_distinct_and_round_trip::<FormulationChoice>();
        names_are_distinct_and_round_trip::<ContactChoice>();
        names_are_distinct_and_round_trip::<Correction>();
        names_are_distinct_and_round_trip::<StressRate>();
        names_are_distinct_and_round_trip::<DrivenFixed>();
        names_are_distinct_and_round_trip::<Faces>();
        names_are_distinct_and_round_trip::<ProbeFollow>();
        assert_eq!(
            ContactChoice::allowed(),
            "\"kernel_radius\" | \"penalty\" | \"surface\" | \"none\""
        );
    }
}
