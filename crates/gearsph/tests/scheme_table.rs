//! The scheme table (`gearsph::case::scheme`): every contact model it lists is accepted where its row says and
//! refused elsewhere, with a message that names the key, the value and what goes with it; and `"none"`, a row
//! like the others, reaches the solver and lets bodies pass through each other.

use gearsph::case::scheme::CONTACT_ROWS;
use gearsph::case::{Case, FormulationChoice};

fn case(sets: &[String]) -> Result<Case, String> {
    Case::from_toml("", "test.toml", sets).map_err(|e| e.to_string())
}

fn sets(items: &[&str]) -> Vec<String> {
    items.iter().map(|s| s.to_string()).collect()
}

/// Each row against each formulation, in 2D and 3D, on the paper's gear pair with fitted layers: accepted
/// exactly where the row allows it, and refused naming `solver.contact` and the formulations it goes with.
#[test]
fn each_row_is_accepted_where_it_says_and_refused_elsewhere() {
    for row in CONTACT_ROWS {
        for (formulation, choice) in [
            ("updated_lagrangian", FormulationChoice::UpdatedLagrangian),
            ("total_lagrangian", FormulationChoice::TotalLagrangian),
        ] {
            for dimension in [2, 3] {
                let s = sets(&[
                    &format!("solver.contact=\"{}\"", row.name),
                    &format!("solver.formulation=\"{formulation}\""),
                    &format!("domain.dimension={dimension}"),
                    "gear_pair.surface_layers=2",
                    "discretization.spacing=0.4e-3",
                ]);
                let allowed = row.formulations.contains(&choice) && (dimension == 2 || row.three_d);
                match case(&s) {
                    Ok(c) => {
                        assert!(allowed, "{} {formulation} {dimension}D accepted", row.name);
                        assert_eq!(c.solver.contact.name(), row.name);
                    }
                    Err(e) => {
                        assert!(
                            !allowed,
                            "{} {formulation} {dimension}D refused: {e}",
                            row.name
                        );
                        assert!(
                            e.contains(&format!("solver.contact = \"{}\"", row.name)),
                            "{e}"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn graded_particles_go_with_the_rows_that_take_them() {
    for row in CONTACT_ROWS {
        let s = sets(&[
            &format!("solver.contact=\"{}\"", row.name),
            "solver.formulation=\"total_lagrangian\"",
            "discretization.surface_spacing=0.05e-3",
        ]);
        let allowed = row.graded
            && row
                .formulations
                .contains(&FormulationChoice::TotalLagrangian);
        match case(&s) {
            Ok(_) => assert!(allowed, "{} accepted graded particles", row.name),
            Err(e) => {
                assert!(!allowed, "{}: {e}", row.name);
                assert!(e.contains("discretization.surface_spacing"), "{e}");
            }
        }
    }
}

/// `solver.contact = "none"` from a case file: two blocks driven into each other pass through; the run's
/// history shows no contact force at any row, while the same blocks with the penalty contact do touch.
#[test]
fn no_contact_case_runs_and_its_bodies_pass_through() {
    let text = |contact: &str| {
        format!(
            r#"
[discretization]
spacing = 0.5e-3

[solver]
scheme = "recommended"
contact = "{contact}"
end_time = 6e-6

[output]
history_interval = 1e-6
snapshot_interval = 6e-6

[[body]]
name = "left"
shape = "rectangle"
min = [-5.25e-3, 0.0]
max = [-0.25e-3, 4e-3]
material = "steel"
velocity = [200.0, 0.0]

[[body]]
name = "right"
shape = "rectangle"
min = [0.25e-3, 0.0]
max = [5.25e-3, 4e-3]
material = "steel"
velocity = [-200.0, 0.0]
"#
        )
    };
    let force_column = |contact: &str| -> Vec<f64> {
        let case =
            Case::from_toml(&text(contact), "blocks.toml", &[]).unwrap_or_else(|e| panic!("{e}"));
        let dir =
            std::env::temp_dir().join(format!("gearsph-scheme-{contact}-{}", std::process::id()));
        let mut opts = gearsph::run::RunOptions::new(&dir);
        opts.force = true;
        opts.figures = false;
        gearsph::run::run_case(&case, &opts).unwrap();
        let history = std::fs::read_to_string(dir.join("history.csv")).unwrap();
        std::fs::remove_dir_all(&dir).ok();
        let mut lines = history.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let k = header
            .iter()
            .position(|h| *h == "contact_force_n")
            .expect("contact_force_n column");
        lines
            .map(|l| l.split(',').nth(k).unwrap().parse::<f64>().unwrap())
            .collect()
    };
    let none = force_column("none");
    assert!(none.len() >= 6, "{none:?}");
    assert!(none.iter().all(|&f| f == 0.0), "{none:?}");
    let penalty = force_column("penalty");
    assert!(penalty.iter().any(|&f| f > 0.0), "{penalty:?}");
}
