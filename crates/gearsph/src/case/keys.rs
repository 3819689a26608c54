//! The keys of a case file by section and by shape, and the hints they give on a key in the wrong place.

/// The sections of a case file and their keys, to tell a user which section a misplaced key belongs in.
pub(super) const SECTION_KEYS: &[(&str, &[&str])] = &[
    ("domain", &["dimension", "plane"]),
    (
        "discretization",
        &[
            "spacing",
            "smoothing_ratio",
            "kernel",
            "contact_radius",
            "surface_spacing",
            "grading",
        ],
    ),
    (
        "solver",
        &[
            "end_time",
            "cfl",
            "scheme",
            "formulation",
            "contact",
            "friction",
            "correction",
            "stress_rate",
            "artificial_viscosity",
            "artificial_stress",
            "hourglass",
            "penalty",
        ],
    ),
    (
        "output",
        &[
            "dir",
            "snapshot_interval",
            "history_interval",
            "profile_times",
        ],
    ),
    (
        "gear_pair",
        &[
            "module",
            "pressure_angle_deg",
            "face_width",
            "faces",
            "misalignment",
            "addendum",
            "dedendum",
            "root_radius",
            "backlash",
            "initial_gap",
            "rim",
            "hold_depth",
            "bore",
            "surface_layers",
            "driver",
            "driven",
        ],
    ),
];

/// Keys of each shape, besides the keys every body has.
pub(super) const SHAPE_KEYS: &[(&str, &[&str])] = &[
    ("rectangle", &["min", "max", "center"]),
    ("disc", &["center", "radius"]),
    ("annulus", &["center", "radius", "inner_radius"]),
    ("box", &["min", "max", "center"]),
    ("sphere", &["center", "radius"]),
    (
        "cylinder",
        &["center", "radius", "inner_radius", "axis", "length"],
    ),
];

/// The shapes of each dimension.
pub(super) const SHAPES_2D: [&str; 3] = ["rectangle", "disc", "annulus"];
pub(super) const SHAPES_3D: [&str; 3] = ["box", "sphere", "cylinder"];

/// Which section holds `key`, for the hint on a misplaced key.
pub(super) fn elsewhere(here: &str, key: &str) -> Option<String> {
    SECTION_KEYS
        .iter()
        .find(|(s, keys)| *s != here && keys.contains(&key))
        .map(|(s, _)| format!("`{key}` belongs in [{s}] ({s}.{key})"))
}

/// Explains a key that belongs to another shape than the body's `shape`.
pub(super) fn shape_key_hint(shape: &str, key: &str) -> Option<String> {
    let keys = SHAPE_KEYS.iter().find(|(n, _)| *n == shape)?.1;
    let of_other = SHAPE_KEYS
        .iter()
        .any(|(n, k)| *n != shape && k.contains(&key));
    of_other.then(|| {
        format!(
            "`{key}` is not a key of a {shape}, whose shape keys are {}",
            keys.join(", ")
        )
    })
}
