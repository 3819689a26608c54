//! Time-step control: the CFL condition on the P-wave speed plus particle speed, and the acceleration criterion.

use crate::math::Real;

/// Smallest time step allowed, as a fraction of the nominal one; below it the run is declared failed.
const DT_FLOOR_FRACTION: Real = 1e-3;

/// Computes dt = min(cfl h / (c + |v|_max), cfl sqrt(h / |a|_max)) with h the smallest smoothing length
/// (Monaghan 1992; Liu & Liu 2003 sec. 4.4).
#[derive(Clone, Copy, Debug)]
pub struct TimeStepControl {
    cfl: Real,
    h: Real,
    floor: Real,
}

impl TimeStepControl {
    /// A control for Courant number `cfl` and smallest smoothing length `h`.
    pub fn new(cfl: Real, h: Real) -> Self {
        TimeStepControl { cfl, h, floor: 0.0 }
    }

    /// The time step for the largest sound speed, particle speed and acceleration.
    pub fn dt(&self, c_max: Real, v_max: Real, a_max: Real) -> Real {
        let dt_cfl = self.cfl * self.h / (c_max + v_max);
        let dt_acc = if a_max > 0.0 {
            self.cfl * (self.h / a_max).sqrt()
        } else {
            Real::INFINITY
        };
        dt_cfl.min(dt_acc)
    }

    /// The floor below which the time step is said to have collapsed.
    pub fn floor(&self) -> Real {
        self.floor
    }

    /// Sets the floor from the nominal time step for sound speed `c_max`.
    pub fn set_floor_from(&mut self, c_max: Real) {
        self.floor = DT_FLOOR_FRACTION * self.dt(c_max, 0.0, 0.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cfl_and_acceleration_limits() {
        let c = TimeStepControl::new(0.3, 1e-4);
        assert!((c.dt(6000.0, 0.0, 0.0) - 0.3 * 1e-4 / 6000.0).abs() < 1e-20);
        assert!((c.dt(6000.0, 1000.0, 0.0) - 0.3 * 1e-4 / 7000.0).abs() < 1e-20);
        let a = 1e12;
        assert!((c.dt(6000.0, 0.0, a) - 0.3 * (1e-4 / a).sqrt()).abs() < 1e-20);
    }
}
