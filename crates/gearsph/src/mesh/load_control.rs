//! The driver's approach that carries the target load: a root of load(approach) = target, found by secants kept
//! inside the bracket of the approaches tried.
//!
//! The load is not linear in the approach: the Hertzian contact stiffens with it, and where a pair enters or
//! leaves contact the curve has a kink. A secant through the origin alone (the first guess) converges only
//! linearly there and, across a kink, can step back and forth without reaching the tolerance. So after the first
//! point the secant goes through the last two points, and once the target is bracketed a step that would leave
//! the bracket is replaced by the false position between its ends, halved towards the end that stayed put
//! (Illinois); where two tries have not halved the bracket, a kink lies in it and the next try bisects it, so the
//! bracket shrinks at least as fast as bisection's every other try.

/// One solved approach and the load it carried, m and N/m.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Tried {
    approach: f64,
    load: f64,
}

/// The approaches tried at one position and the next one to try.
#[derive(Debug, Clone, Default)]
pub(crate) struct LoadSearch {
    target: f64,
    last: Option<Tried>,
    before: Option<Tried>,
    /// The largest approach below the target load and the smallest above it.
    below: Option<Tried>,
    above: Option<Tried>,
    /// Which end of the bracket the last false-position step kept (-1 below, +1 above), for Illinois' halving.
    kept: i8,
    /// The bracket's widths after each try since it closed, m.
    widths: Vec<f64>,
}

impl LoadSearch {
    pub(crate) fn new(target: f64) -> Self {
        LoadSearch {
            target,
            ..Default::default()
        }
    }

    /// Records that `approach` carried `load`, and returns the next approach to try.
    pub(crate) fn next(&mut self, approach: f64, load: f64) -> f64 {
        let now = Tried { approach, load };
        self.before = self.last.replace(now);
        if load < self.target {
            if self.below.is_none_or(|b| approach > b.approach) {
                self.below = Some(now);
            }
        } else if self.above.is_none_or(|a| approach < a.approach) {
            self.above = Some(now);
        }
        // The secant through the origin (the mesh is nearly linear at this load), at most doubling the approach.
        let through_origin = approach * (self.target / load).min(2.0);
        let secant = self
            .before
            .filter(|b| (load - b.load) * (approach - b.approach) > 0.0)
            .map(|b| approach + (self.target - load) * (approach - b.approach) / (load - b.load));
        let guess = secant.unwrap_or(through_origin).min(2.0 * approach);
        let (Some(lo), Some(hi)) = (self.below, self.above) else {
            return guess;
        };
        let width = hi.approach - lo.approach;
        self.widths.push(width);
        let n = self.widths.len();
        if n >= 3 && width > 0.5 * self.widths[n - 3] {
            // Two tries have not halved the bracket: a kink lies in it; bisect.
            self.kept = 0;
            return lo.approach + 0.5 * width;
        }
        if guess > lo.approach && guess < hi.approach {
            self.kept = 0;
            guess
        } else {
            self.false_position(lo, hi, load < self.target)
        }
    }

    /// The false position between the bracket's ends; the end kept twice in a row counts half (Illinois).
    fn false_position(&mut self, lo: Tried, hi: Tried, moved_below: bool) -> f64 {
        let side = if moved_below { 1 } else { -1 };
        let (mut f_lo, mut f_hi) = (lo.load - self.target, hi.load - self.target);
        if self.kept == side {
            if side > 0 {
                f_hi *= 0.5;
            } else {
                f_lo *= 0.5;
            }
        }
        self.kept = side;
        let x = lo.approach - f_lo * (hi.approach - lo.approach) / (f_hi - f_lo);
        if x > lo.approach && x < hi.approach {
            x
        } else {
            0.5 * (lo.approach + hi.approach)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Searches `curve` from `start` and returns the approaches tried until the load is within 1% of `target`.
    fn tries(curve: impl Fn(f64) -> f64, target: f64, start: f64) -> Vec<f64> {
        let mut search = LoadSearch::new(target);
        let mut approach = start;
        let mut tried = vec![approach];
        for _ in 0..30 {
            let load = curve(approach);
            if (load / target - 1.0).abs() < 0.01 {
                return tried;
            }
            approach = search.next(approach, load);
            tried.push(approach);
        }
        panic!("not reached: {tried:?}");
    }

    #[test]
    fn a_linear_mesh_is_reached_in_one_correction() {
        assert_eq!(tries(|d| 2e10 * d, 2e5, 1.3e-5).len(), 2);
    }

    #[test]
    fn a_hertzian_mesh_is_reached_in_a_few_corrections() {
        // F ~ d^1.5 from a start 30% short.
        let n = tries(|d: f64| 2e5 * (d / 1e-5).powf(1.5), 2e5, 0.7e-5).len();
        assert!(n <= 4, "{n}");
    }

    /// Two pairs of like stiffness, the second engaging at 86% of the target's approach (a pair about to leave
    /// contact): the origin's secant alone, d -> d T / F(d), has a slope near -1 there and steps back and forth
    /// across the kink (it is still 4% off after 8 tries); the bracketed search reaches 1% in a few.
    #[test]
    fn a_pair_about_to_leave_contact_is_reached() {
        let curve = |d: f64| 1.2e10 * d + 1.2e10 * (d - 1.35e-5).max(0.0);
        let (target, start) = (2.128e5, 1.30e-5);
        let mut origin_only = start;
        for _ in 0..8 {
            origin_only *= target / curve(origin_only);
        }
        let off = (curve(origin_only) / target - 1.0).abs();
        assert!(off > 0.01, "the origin's secant reached it: {off}");
        let n = tries(curve, target, start).len();
        assert!(n <= 5, "{n}");
    }

    /// From any start the bracket closes and at least halves every other try.
    #[test]
    fn a_stiff_pair_entering_just_below_the_target_is_reached_from_far() {
        // One pair of 1e10 N/m^2, a second of 2e11 engaging at an approach of 1e-5 m (1e5 N/m), target 1.1e5 N/m
        // (at 1.0048e-5 m), from an approach twice too large (20 times the load).
        let curve = |d: f64| 1e10 * d + 2e11 * (d - 1.0e-5).max(0.0);
        let n = tries(curve, 1.1e5, 2e-5).len();
        assert!(n <= 16, "{n}");
    }
}
