//! Geometry of the simple body shapes: bounding boxes, membership, thickness, and the overlap test between two
//! bodies used by validation.

use super::{Point, Shape};
use std::f64::consts::PI;

/// Relative tolerance of the overlap test: bodies that only touch (within this fraction of their size and
/// position) do not overlap.
pub(super) const OVERLAP_TOLERANCE: f64 = 1e-12;

/// Result of [`overlap`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Overlap {
    /// The interiors are disjoint (touching allowed).
    None,
    /// The interiors intersect (exact test).
    Exact,
    /// A cylinder's bounding box intersects the other body (cylinders are tested by their bounding box).
    BoundingBox,
}

impl Shape {
    /// The shape's name in case files: "rectangle", "disc", ...
    pub fn name(&self) -> &'static str {
        match self {
            Shape::Rectangle { .. } => "rectangle",
            Shape::Disc { .. } => "disc",
            Shape::Annulus { .. } => "annulus",
            Shape::Box { .. } => "box",
            Shape::Sphere { .. } => "sphere",
            Shape::Cylinder { .. } => "cylinder",
        }
    }

    /// Whether the shape is one of the 2D shapes (rectangle, disc, annulus).
    pub fn is_2d(&self) -> bool {
        matches!(
            self,
            Shape::Rectangle { .. } | Shape::Disc { .. } | Shape::Annulus { .. }
        )
    }

    /// The number of coordinates the shape uses, 2 or 3.
    fn axes(&self) -> usize {
        if self.is_2d() {
            2
        } else {
            3
        }
    }

    /// The centroid, m.
    pub fn centroid(&self) -> Point {
        match *self {
            Shape::Rectangle { min, max } | Shape::Box { min, max } => [
                0.5 * (min[0] + max[0]),
                0.5 * (min[1] + max[1]),
                0.5 * (min[2] + max[2]),
            ],
            Shape::Disc { center, .. }
            | Shape::Annulus { center, .. }
            | Shape::Sphere { center, .. }
            | Shape::Cylinder { center, .. } => center,
        }
    }

    /// The cylinder's axis scaled to unit length ([0, 0, 1] for a zero axis or another shape).
    pub fn unit_axis(&self) -> Point {
        match *self {
            Shape::Cylinder { axis, .. } => {
                let n = norm(axis);
                if n > 0.0 {
                    [axis[0] / n, axis[1] / n, axis[2] / n]
                } else {
                    [0.0, 0.0, 1.0]
                }
            }
            _ => [0.0, 0.0, 1.0],
        }
    }

    /// The axis-aligned bounding box (min, max), m; 2D shapes have z = 0 at both corners.
    pub fn bounding_box(&self) -> (Point, Point) {
        let around = |c: Point, e: Point| {
            (
                [c[0] - e[0], c[1] - e[1], c[2] - e[2]],
                [c[0] + e[0], c[1] + e[1], c[2] + e[2]],
            )
        };
        match *self {
            Shape::Rectangle { min, max } | Shape::Box { min, max } => (min, max),
            Shape::Disc { center, radius } | Shape::Annulus { center, radius, .. } => {
                around(center, [radius, radius, 0.0])
            }
            Shape::Sphere { center, radius } => around(center, [radius; 3]),
            Shape::Cylinder {
                center,
                radius,
                length,
                ..
            } => {
                let a = self.unit_axis();
                let e =
                    a.map(|ai| ai.abs() * 0.5 * length + radius * (1.0 - ai * ai).max(0.0).sqrt());
                around(center, e)
            }
        }
    }

    /// Whether `x` lies in the closed shape (2D shapes look only at x and y).
    pub fn contains(&self, x: Point) -> bool {
        match *self {
            Shape::Rectangle { min, max } => (0..2).all(|i| min[i] <= x[i] && x[i] <= max[i]),
            Shape::Box { min, max } => (0..3).all(|i| min[i] <= x[i] && x[i] <= max[i]),
            Shape::Disc { center, radius } => distance(x, center, 2) <= radius,
            Shape::Annulus {
                center,
                radius,
                inner_radius,
            } => {
                let d = distance(x, center, 2);
                inner_radius <= d && d <= radius
            }
            Shape::Sphere { center, radius } => distance(x, center, 3) <= radius,
            Shape::Cylinder {
                center,
                radius,
                inner_radius,
                length,
                ..
            } => {
                let a = self.unit_axis();
                let r = sub(x, center);
                let along = dot(r, a);
                let radial = (dot(r, r) - along * along).max(0.0).sqrt();
                along.abs() <= 0.5 * length
                    && radial <= radius
                    && radial >= inner_radius.unwrap_or(0.0)
            }
        }
    }

    /// The thickness of the thinnest part, m: a rectangle's or box's smallest side, a disc's or sphere's
    /// diameter, an annulus's wall, a cylinder's length or its diameter (wall when hollow), whichever is less.
    pub fn thinnest(&self) -> f64 {
        match *self {
            Shape::Rectangle { min, max } => (max[0] - min[0]).min(max[1] - min[1]),
            Shape::Box { min, max } => (max[0] - min[0]).min(max[1] - min[1]).min(max[2] - min[2]),
            Shape::Disc { radius, .. } | Shape::Sphere { radius, .. } => 2.0 * radius,
            Shape::Annulus {
                radius,
                inner_radius,
                ..
            } => radius - inner_radius,
            Shape::Cylinder {
                radius,
                inner_radius,
                length,
                ..
            } => length.min(inner_radius.map_or(2.0 * radius, |ri| radius - ri)),
        }
    }

    /// Area (2D shapes, m^2) or volume (3D shapes, m^3).
    pub fn measure(&self) -> f64 {
        match *self {
            Shape::Rectangle { min, max } => (max[0] - min[0]) * (max[1] - min[1]),
            Shape::Box { min, max } => (max[0] - min[0]) * (max[1] - min[1]) * (max[2] - min[2]),
            Shape::Disc { radius, .. } => PI * radius * radius,
            Shape::Annulus {
                radius,
                inner_radius,
                ..
            } => PI * (radius * radius - inner_radius * inner_radius),
            Shape::Sphere { radius, .. } => 4.0 / 3.0 * PI * radius.powi(3),
            Shape::Cylinder {
                radius,
                inner_radius,
                length,
                ..
            } => {
                let ri = inner_radius.unwrap_or(0.0);
                PI * (radius * radius - ri * ri) * length
            }
        }
    }

    /// The shape as a ring about a centre (center, inner radius, outer radius), for discs, annuli and spheres.
    fn ring(&self) -> Option<(Point, f64, f64)> {
        match *self {
            Shape::Disc { center, radius } | Shape::Sphere { center, radius } => {
                Some((center, 0.0, radius))
            }
            Shape::Annulus {
                center,
                radius,
                inner_radius,
            } => Some((center, inner_radius, radius)),
            _ => None,
        }
    }
}

/// Whether the interiors of two shapes intersect. Exact for rectangles, boxes, discs, annuli and spheres (both
/// closed, so touching is not overlapping, within [`OVERLAP_TOLERANCE`]); a cylinder is replaced by its bounding
/// box, which may report an overlap that is not there (a body in a hollow cylinder's bore, or near its edge).
pub(super) fn overlap(a: &Shape, b: &Shape) -> Overlap {
    let axes = a.axes().min(b.axes());
    let tol = OVERLAP_TOLERANCE * scale(a).max(scale(b));
    let as_box = |s: &Shape| match s {
        Shape::Cylinder { .. } => Some(s.bounding_box()),
        Shape::Rectangle { min, max } | Shape::Box { min, max } => Some((*min, *max)),
        _ => None,
    };
    let exact = !matches!(a, Shape::Cylinder { .. }) && !matches!(b, Shape::Cylinder { .. });
    let hit = match (a.ring(), b.ring()) {
        (Some(ra), Some(rb)) => rings_overlap(ra, rb, axes, tol),
        (Some(r), None) => as_box(b).is_some_and(|bx| box_ring_overlap(bx, r, axes, tol)),
        (None, Some(r)) => as_box(a).is_some_and(|bx| box_ring_overlap(bx, r, axes, tol)),
        (None, None) => match (as_box(a), as_box(b)) {
            (Some(ba), Some(bb)) => boxes_overlap(ba, bb, axes, tol),
            _ => false,
        },
    };
    match (hit, exact) {
        (false, _) => Overlap::None,
        (true, true) => Overlap::Exact,
        (true, false) => Overlap::BoundingBox,
    }
}

/// The length scale of a shape for the relative tolerance: the largest absolute bounding-box coordinate or
/// extent.
fn scale(s: &Shape) -> f64 {
    let (lo, hi) = s.bounding_box();
    (0..3)
        .map(|i| lo[i].abs().max(hi[i].abs()).max(hi[i] - lo[i]))
        .fold(0.0, f64::max)
}

/// Two boxes' interiors intersect: on every axis the common interval is longer than `tol`.
fn boxes_overlap(a: (Point, Point), b: (Point, Point), axes: usize, tol: f64) -> bool {
    (0..axes).all(|i| a.1[i].min(b.1[i]) - a.0[i].max(b.0[i]) > tol)
}

/// A box and the ring inner <= |x - c| <= outer: the distances from c to the box's points fill [near, far], and
/// the interiors meet when (near, far) and (inner, outer) overlap.
fn box_ring_overlap(
    bx: (Point, Point),
    (c, inner, outer): (Point, f64, f64),
    axes: usize,
    tol: f64,
) -> bool {
    let (mut near, mut far) = (0.0, 0.0);
    for ((ci, lo), hi) in c.iter().zip(bx.0).zip(bx.1).take(axes) {
        let below = (lo - ci).max(0.0).max(ci - hi);
        near += below * below;
        let most = (ci - lo).abs().max((ci - hi).abs());
        far += most * most;
    }
    near.sqrt() < outer - tol && far.sqrt() > inner + tol
}

/// Two rings (discs and spheres have inner radius 0) with centres d apart meet where some radius rho about the
/// first, inner_a < rho < outer_a, has distances |d - rho| .. d + rho from the second centre reaching into
/// (inner_b, outer_b): rho in (max(inner_a, d - outer_b, inner_b - d), min(outer_a, d + outer_b)).
fn rings_overlap(a: (Point, f64, f64), b: (Point, f64, f64), axes: usize, tol: f64) -> bool {
    let d = distance(a.0, b.0, axes);
    let lo = a.1.max(d - b.2).max(b.1 - d);
    let hi = a.2.min(d + b.2);
    hi - lo > tol
}

fn sub(a: Point, b: Point) -> Point {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot(a: Point, b: Point) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Euclidean length of a point.
pub(super) fn norm(a: Point) -> f64 {
    dot(a, a).sqrt()
}

/// Distance between two points over the first `axes` coordinates.
fn distance(a: Point, b: Point, axes: usize) -> f64 {
    (0..axes).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Shape {
        Shape::Rectangle {
            min: [x0, y0, 0.0],
            max: [x1, y1, 0.0],
        }
    }

    fn disc(x: f64, y: f64, r: f64) -> Shape {
        Shape::Disc {
            center: [x, y, 0.0],
            radius: r,
        }
    }

    fn annulus(x: f64, y: f64, r: f64, ri: f64) -> Shape {
        Shape::Annulus {
            center: [x, y, 0.0],
            radius: r,
            inner_radius: ri,
        }
    }

    #[test]
    fn touching_rectangles_do_not_overlap() {
        assert_eq!(
            overlap(
                &rect(-0.02, -0.005, 0.0, 0.005),
                &rect(0.0, -0.005, 0.02, 0.005)
            ),
            Overlap::None
        );
        assert_eq!(
            overlap(
                &rect(-0.02, -0.005, 1e-6, 0.005),
                &rect(0.0, -0.005, 0.02, 0.005)
            ),
            Overlap::Exact
        );
        assert_eq!(
            overlap(&rect(0.0, 0.0, 1.0, 1.0), &rect(1.0, 1.0, 2.0, 2.0)),
            Overlap::None
        );
    }

    #[test]
    fn discs_and_rings() {
        assert_eq!(
            overlap(&disc(0.0, 0.0, 1.0), &disc(2.0, 0.0, 1.0)),
            Overlap::None
        );
        assert_eq!(
            overlap(&disc(0.0, 0.0, 1.0), &disc(1.9, 0.0, 1.0)),
            Overlap::Exact
        );
        // A disc in the bore of a ring, touching it, and one crossing its wall.
        assert_eq!(
            overlap(&annulus(0.0, 0.0, 2.0, 1.0), &disc(0.0, 0.0, 1.0)),
            Overlap::None
        );
        assert_eq!(
            overlap(&annulus(0.0, 0.0, 2.0, 1.0), &disc(0.5, 0.0, 0.6)),
            Overlap::Exact
        );
        // Concentric rings meet when their radial intervals do.
        assert_eq!(
            overlap(&annulus(0.0, 0.0, 2.0, 1.0), &annulus(0.0, 0.0, 3.0, 2.0)),
            Overlap::None
        );
        assert_eq!(
            overlap(&annulus(0.0, 0.0, 2.0, 1.0), &annulus(0.0, 0.0, 3.0, 1.5)),
            Overlap::Exact
        );
        // A small ring far inside a big one's bore.
        assert_eq!(
            overlap(&annulus(0.0, 0.0, 10.0, 9.0), &annulus(1.0, 0.0, 2.0, 1.0)),
            Overlap::None
        );
    }

    #[test]
    fn rectangle_and_round_shapes() {
        assert_eq!(
            overlap(&rect(1.0, -1.0, 2.0, 1.0), &disc(0.0, 0.0, 1.0)),
            Overlap::None
        );
        assert_eq!(
            overlap(&rect(0.9, -1.0, 2.0, 1.0), &disc(0.0, 0.0, 1.0)),
            Overlap::Exact
        );
        // Corner near the disc: distance sqrt(2) * 0.75 > 1.
        assert_eq!(
            overlap(&rect(0.75, 0.75, 2.0, 2.0), &disc(0.0, 0.0, 1.0)),
            Overlap::None
        );
        // A rectangle inside a ring's bore.
        assert_eq!(
            overlap(&rect(-0.5, -0.5, 0.5, 0.5), &annulus(0.0, 0.0, 2.0, 1.0)),
            Overlap::None
        );
        assert_eq!(
            overlap(&rect(-0.8, -0.8, 0.8, 0.8), &annulus(0.0, 0.0, 2.0, 1.0)),
            Overlap::Exact
        );
    }

    #[test]
    fn cylinders_use_their_bounding_box() {
        let c = Shape::Cylinder {
            center: [0.0; 3],
            radius: 1.0,
            inner_radius: None,
            axis: [0.0, 0.0, 2.0],
            length: 2.0,
        };
        let (lo, hi) = c.bounding_box();
        assert_eq!((lo, hi), ([-1.0, -1.0, -1.0], [1.0, 1.0, 1.0]));
        let s = Shape::Sphere {
            center: [1.6, 1.6, 0.0],
            radius: 1.0,
        };
        assert_eq!(overlap(&c, &s), Overlap::BoundingBox);
        let far = Shape::Sphere {
            center: [3.0, 0.0, 0.0],
            radius: 1.0,
        };
        assert_eq!(overlap(&c, &far), Overlap::None);
        assert!(c.contains([0.5, 0.5, 0.9]));
        assert!(!c.contains([0.8, 0.8, 0.0]));
    }

    #[test]
    fn thinnest_parts() {
        assert_eq!(rect(0.0, 0.0, 2.0, 1.0).thinnest(), 1.0);
        assert_eq!(annulus(0.0, 0.0, 2.0, 1.5).thinnest(), 0.5);
        assert_eq!(disc(0.0, 0.0, 1.0).thinnest(), 2.0);
    }
}
