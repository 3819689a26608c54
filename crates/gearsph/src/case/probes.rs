//! `[[probe]]`: points where fields are interpolated.

use super::Point;

/// `[[probe]]`: a point where fields are interpolated.
#[derive(Debug, Clone, PartialEq)]
pub struct ProbeSpec {
    /// `name`: unique among probes; the `probe` column of probes.csv.
    pub name: String,
    /// `position`: m, one number per dimension; for a probe that follows the material, its reference point.
    pub position: Point,
    /// `follow`: what the probe moves with. `None` (the key left out): chosen when the run is set up, the
    /// material when the point lies in a body that moves, space otherwise.
    pub follow: Option<ProbeFollow>,
}

/// `[[probe]] follow`: what a probe moves with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProbeFollow {
    /// `"material"`: the particles around its reference point, carried by the body's motion.
    Material,
    /// `"space"`: a fixed point in space, read from whichever particles are near it.
    Space,
}
