//! The involute function and its inverse.

/// The involute function inv(a) = tan a - a (a in radians): the polar angle swept by an involute of a circle
/// between its base point and the point where the pressure angle is `a`.
pub fn inv(a: f64) -> f64 {
    a.tan() - a
}

/// The inverse of [`inv`]: the pressure angle a in [0, pi/2) with tan a - a = `y`, for `y >= 0`.
///
/// Newton's method on f(a) = tan a - a - y, f'(a) = tan^2 a. f is increasing and convex on (0, pi/2), so Newton
/// started above the root decreases monotonically onto it. Both (3y)^(1/3) (since inv a > a^3/3) and
/// atan(y + pi/2) (since tan a = y + a < y + pi/2) lie above the root; the smaller is the start.
/// Returns NaN for a negative or non-finite `y`.
pub fn inv_inverse(y: f64) -> f64 {
    if !y.is_finite() || y < 0.0 {
        return f64::NAN;
    }
    if y == 0.0 {
        return 0.0;
    }
    let mut a = (3.0 * y)
        .cbrt()
        .min((y + std::f64::consts::FRAC_PI_2).atan());
    for _ in 0..200 {
        let t = a.tan();
        let next = a - (t - a - y) / (t * t);
        if next.is_nan() || next >= a {
            break;
        }
        a = next;
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_round_trips_from_small_to_steep_angles() {
        // From 3 to 80 degrees the angle comes back to 1e-13 relative.
        for i in 50..=1400 {
            let a = i as f64 * 1e-3;
            let back = inv_inverse(inv(a));
            assert!((back - a).abs() < 1e-13 * a, "a = {a}: got {back}");
        }
        // Below, tan a - a itself carries the rounding of tan a: the involute of the result matches y instead.
        for k in 1..=40 {
            let y = 10f64.powf(-k as f64 / 2.0);
            assert!(
                (inv(inv_inverse(y)) - y).abs() < 1e-12 * y + 1e-18,
                "y = {y}"
            );
        }
        assert_eq!(inv_inverse(0.0), 0.0);
        assert!(inv_inverse(-1.0).is_nan());
    }

    #[test]
    fn twenty_degrees_has_the_tabulated_involute() {
        // ISO/AGMA tables: inv 20 deg = 0.014904383867336446.
        assert!((inv(20f64.to_radians()) - 0.014_904_383_867_336_446).abs() < 1e-17);
    }
}
