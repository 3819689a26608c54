//! `[[body]]` entries: a body's name, its shape and the shape's keys, material, initial motion, held box and
//! cantilever mode.

use crate::case::keys::{SHAPES_2D, SHAPES_3D, SHAPE_KEYS};
use crate::case::reader::{number_value, quote, suggest, Invalid, TableReader};
use crate::case::{BodySpec, CantileverMode, FixedBox, Point, Problem, Shape, STEEL};
use toml::Value;

/// A stand-in shape for a body whose shape cannot be read, so the other keys are still checked.
const STAND_IN: Shape = Shape::Rectangle {
    min: [0.0; 3],
    max: [1.0; 3],
};

/// A body, and whether its shape could be read (otherwise it is [`STAND_IN`]).
pub(super) fn body(
    p: &mut Vec<Problem>,
    t: &mut TableReader,
    dim: Option<usize>,
    index: usize,
) -> (BodySpec, bool) {
    let name = match t.string(p, "name") {
        Ok(Some(n)) => n.to_string(),
        Ok(None) => {
            p.push(Problem::new(
                t.key("name"),
                "missing; every body needs a name",
            ));
            format!("body{index}")
        }
        Err(Invalid) => format!("body{index}"),
    };
    let shape = match shape_name(p, t, dim) {
        Some(s) => shape(p, t, s, dim),
        None => {
            for (_, keys) in SHAPE_KEYS {
                for k in *keys {
                    t.allow(k);
                }
            }
            None
        }
    };
    let shape_ok = shape.is_some();
    let shape = shape.unwrap_or(STAND_IN);
    let material = t.string_or(p, "material", STEEL);
    let velocity = t
        .point(p, "velocity", dim)
        .ok()
        .flatten()
        .unwrap_or([0.0; 3]);
    let angular_velocity = angular_velocity(p, t, dim);
    let rotation_center = match shape {
        Shape::Rectangle { .. } | Shape::Box { .. } if shape_ok => t
            .point(p, "center", dim)
            .ok()
            .flatten()
            .unwrap_or_else(|| shape.centroid()),
        _ => shape.centroid(),
    };
    let fixed = fixed_box(p, t, dim);
    let cantilever_mode = cantilever_mode(p, t);
    if !shape_ok {
        t.allow("center");
    }
    (
        BodySpec {
            name,
            shape,
            material,
            velocity,
            angular_velocity,
            rotation_center,
            fixed,
            cantilever_mode,
        },
        shape_ok,
    )
}

/// `shape`: a shape of the dimension (either dimension's when the dimension itself is wrong); `None`
/// (recorded) when absent or not such a shape.
fn shape_name<'a>(
    p: &mut Vec<Problem>,
    t: &mut TableReader<'a>,
    dim: Option<usize>,
) -> Option<&'a str> {
    let three_d = dim == Some(3);
    let (valid, other): (&[&str], &[&str]) = if three_d {
        (&SHAPES_3D, &SHAPES_2D)
    } else {
        (&SHAPES_2D, &SHAPES_3D)
    };
    let d = dim.unwrap_or(2);
    match t.string(p, "shape") {
        Ok(Some(s)) if valid.contains(&s) || (dim.is_none() && other.contains(&s)) => Some(s),
        Ok(Some(s)) => {
            let hint = if other.contains(&s) {
                format!("a {}D shape; in {d}D use ", if three_d { 2 } else { 3 })
            } else {
                suggest(s, valid)
                    .map(|n| format!("did you mean \"{n}\"? "))
                    .unwrap_or_default()
                    + "expected "
            };
            let list = valid
                .iter()
                .map(|n| format!("\"{n}\""))
                .collect::<Vec<_>>()
                .join(", ");
            p.push(Problem::with_value(
                t.key("shape"),
                quote(&Value::String(s.to_string())),
                format!("{hint}{list}"),
            ));
            None
        }
        Ok(None) => {
            let list = valid
                .iter()
                .map(|n| format!("\"{n}\""))
                .collect::<Vec<_>>()
                .join(", ");
            p.push(Problem::new(
                t.key("shape"),
                format!("missing; one of {list}"),
            ));
            None
        }
        Err(Invalid) => None,
    }
}

/// `angular_velocity`: a 3-vector in 3D; in 2D a number, about z (stored in the z component).
fn angular_velocity(p: &mut Vec<Problem>, t: &mut TableReader, dim: Option<usize>) -> Point {
    if dim == Some(3) {
        t.point(p, "angular_velocity", dim)
            .ok()
            .flatten()
            .unwrap_or([0.0; 3])
    } else {
        match t.value("angular_velocity") {
            None => [0.0; 3],
            Some(v) => match number_value(v) {
                Ok(w) => [0.0, 0.0, w],
                Err(_) => {
                    t.wrong(p, "angular_velocity", v, "a number (rad/s, about z) in 2D");
                    [0.0; 3]
                }
            },
        }
    }
}

/// `fixed = { min, max }`, both corners required.
fn fixed_box(p: &mut Vec<Problem>, t: &mut TableReader, dim: Option<usize>) -> Option<FixedBox> {
    match t.table(p, "fixed") {
        Ok(Some(mut f)) => {
            let min = f.point(p, "min", dim);
            let max = f.point(p, "max", dim);
            for (k, v) in [("min", &min), ("max", &max)] {
                if let Ok(None) = v {
                    p.push(Problem::new(
                        f.key(k),
                        format!("missing; the held box's {k} corner, m"),
                    ));
                }
            }
            f.finish(p, &|_| None);
            match (min, max) {
                (Ok(Some(min)), Ok(Some(max))) => Some(FixedBox { min, max }),
                _ => None,
            }
        }
        _ => None,
    }
}

/// `cantilever_mode = { root_x, length, tip_velocity }`, all required.
fn cantilever_mode(p: &mut Vec<Problem>, t: &mut TableReader) -> Option<CantileverMode> {
    match t.table(p, "cantilever_mode") {
        Ok(Some(mut f)) => {
            let mut ok = true;
            let root_x = f.required_number(p, "root_x", "x of the clamped end, m", 0.0, &mut ok);
            let length = f.required_number(p, "length", "the free length, m", 1.0, &mut ok);
            let tip_velocity =
                f.required_number(p, "tip_velocity", "v_y at the free end, m/s", 0.0, &mut ok);
            f.finish(p, &|_| None);
            ok.then_some(CantileverMode {
                root_x,
                length,
                tip_velocity,
            })
        }
        _ => None,
    }
}

/// A required point of a shape; `None` (recorded) when absent or wrong.
fn shape_point(
    p: &mut Vec<Problem>,
    t: &mut TableReader,
    key: &'static str,
    dim: Option<usize>,
    what: &str,
) -> Option<Point> {
    match t.point(p, key, dim) {
        Ok(Some(x)) => Some(x),
        Ok(None) => {
            p.push(Problem::new(t.key(key), format!("missing; {what}, m")));
            None
        }
        Err(Invalid) => None,
    }
}

/// The shape `name` from its keys; `None` (recorded) when a key is missing or wrong.
fn shape(
    p: &mut Vec<Problem>,
    t: &mut TableReader,
    name: &str,
    dim: Option<usize>,
) -> Option<Shape> {
    let mut ok = true;
    let shape = match name {
        "rectangle" | "box" => {
            let min = shape_point(
                p,
                t,
                "min",
                dim,
                &format!("a {name} needs its lower corner `min`"),
            );
            let max = shape_point(
                p,
                t,
                "max",
                dim,
                &format!("a {name} needs its upper corner `max`"),
            );
            let (min, max) = (min?, max?);
            if name == "box" {
                Shape::Box { min, max }
            } else {
                Shape::Rectangle { min, max }
            }
        }
        "disc" | "sphere" | "annulus" | "cylinder" => {
            let center = shape_point(p, t, "center", dim, &format!("a {name} needs its `center`"));
            let radius = t.required_number(
                p,
                "radius",
                &format!("a {name} needs its `radius`, m"),
                1.0,
                &mut ok,
            );
            let shape = match name {
                "disc" => Shape::Disc {
                    center: center.unwrap_or_default(),
                    radius,
                },
                "sphere" => Shape::Sphere {
                    center: center.unwrap_or_default(),
                    radius,
                },
                "annulus" => {
                    let what = "an annulus needs its `inner_radius`, m";
                    let inner_radius =
                        t.required_number(p, "inner_radius", what, 0.5 * radius, &mut ok);
                    Shape::Annulus {
                        center: center.unwrap_or_default(),
                        radius,
                        inner_radius,
                    }
                }
                _ => {
                    let inner_radius = t.number(p, "inner_radius").unwrap_or_else(|Invalid| {
                        ok = false;
                        None
                    });
                    let axis = t.point(p, "axis", dim).unwrap_or_else(|Invalid| {
                        ok = false;
                        None
                    });
                    let length = t.required_number(
                        p,
                        "length",
                        "a cylinder needs its `length` along the axis, m",
                        1.0,
                        &mut ok,
                    );
                    Shape::Cylinder {
                        center: center.unwrap_or_default(),
                        radius,
                        inner_radius,
                        axis: axis.unwrap_or([0.0, 0.0, 1.0]),
                        length,
                    }
                }
            };
            center?;
            shape
        }
        _ => return None,
    };
    ok.then_some(shape)
}
