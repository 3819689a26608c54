//! Colour maps from a value in [0, 1] to an sRGB colour.

/// Colour of values that are not numbers (NaN): mid grey, outside every map's range of hues.
pub const NAN_COLOUR: [u8; 3] = [128, 128, 128];

/// A colour map.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Colormap {
    /// Perceptually uniform dark blue - green - yellow (matplotlib's default); for magnitudes such as von Mises
    /// stress.
    Viridis,
    /// Google's improved rainbow, dark blue - cyan - yellow - red - dark red; strong contrast for wave fronts.
    Turbo,
    /// Blue - near-white - red, ColorBrewer's RdBu: #F7F7F7 at the middle of the range; for signed quantities
    /// such as sigma_xx. The range derived from data is symmetric about zero, so the near-white means zero, and a
    /// body at zero stress is still told from the white background.
    Diverging,
}

impl Colormap {
    /// The colour at `t` in [0, 1] (0: low end, 1: high end); `t` outside is clamped, NaN gives [`NAN_COLOUR`].
    pub fn rgb(self, t: f64) -> [u8; 3] {
        if t.is_nan() {
            return NAN_COLOUR;
        }
        let t = t.clamp(0.0, 1.0);
        let c = match self {
            Colormap::Viridis => interpolate_anchors(&VIRIDIS_ANCHORS, t),
            Colormap::Turbo => interpolate_anchors(&TURBO_ANCHORS, t),
            Colormap::Diverging => interpolate_anchors(&DIVERGING_ANCHORS, t),
        };
        c.map(|v| (v * 255.0).round().clamp(0.0, 255.0) as u8)
    }
}

/// Piecewise-linear interpolation between anchors at equal spacing in t, t in [0, 1].
fn interpolate_anchors(anchors: &[[f64; 3]], t: f64) -> [f64; 3] {
    let last = anchors.len() - 1;
    let s = t * last as f64;
    let i = (s.floor() as usize).min(last - 1);
    let f = s - i as f64;
    let (a, b) = (anchors[i], anchors[i + 1]);
    [
        a[0] + f * (b[0] - a[0]),
        a[1] + f * (b[1] - a[1]),
        a[2] + f * (b[2] - a[2]),
    ]
}

/// Viridis at t = k/32, k = 0..=32, sampled (linearly, at fractional index 255 k / 32) from the published
/// 256-entry table of van der Walt, Smith and Firing (2015), CC0, as listed in matplotlib's
/// `lib/matplotlib/_cm_listed.py` (`_viridis_data`). Linear interpolation between these anchors stays within
/// 1.7/255 of every entry of the full table.
const VIRIDIS_ANCHORS: [[f64; 3]; 33] = [
    [0.2670, 0.0049, 0.3294],
    [0.2770, 0.0502, 0.3755],
    [0.2823, 0.0946, 0.4170],
    [0.2829, 0.1354, 0.4530],
    [0.2789, 0.1749, 0.4830],
    [0.2708, 0.2133, 0.5066],
    [0.2593, 0.2507, 0.5244],
    [0.2454, 0.2867, 0.5370],
    [0.2302, 0.3213, 0.5455],
    [0.2148, 0.3545, 0.5510],
    [0.2000, 0.3864, 0.5545],
    [0.1861, 0.4173, 0.5567],
    [0.1733, 0.4474, 0.5579],
    [0.1613, 0.4770, 0.5581],
    [0.1497, 0.5064, 0.5573],
    [0.1384, 0.5358, 0.5551],
    [0.1281, 0.5651, 0.5509],
    [0.1209, 0.5945, 0.5442],
    [0.1203, 0.6238, 0.5343],
    [0.1310, 0.6529, 0.5208],
    [0.1554, 0.6815, 0.5032],
    [0.1930, 0.7096, 0.4812],
    [0.2415, 0.7366, 0.4545],
    [0.2986, 0.7624, 0.4230],
    [0.3629, 0.7867, 0.3866],
    [0.4330, 0.8091, 0.3453],
    [0.5081, 0.8292, 0.2992],
    [0.5873, 0.8470, 0.2489],
    [0.6694, 0.8622, 0.1954],
    [0.7529, 0.8751, 0.1427],
    [0.8359, 0.8861, 0.1025],
    [0.9166, 0.8961, 0.1008],
    [0.9932, 0.9062, 0.1439],
];

/// Turbo at t = k/32, k = 0..=32, sampled (linearly, at fractional index 255 k / 32) from the published
/// 256-entry table of A. Mikhailov, "Turbo, An Improved Rainbow Colormap for Visualization", Google AI Blog
/// (2019), Apache-2.0, as listed in matplotlib's `lib/matplotlib/_cm_listed.py` (`_turbo_data`). The
/// published polynomial approximation is off by up to 32/255 at the ends, so anchors are used; linear
/// interpolation between them stays within 1.8/255 of every entry of the full table.
const TURBO_ANCHORS: [[f64; 3]; 33] = [
    [0.1900, 0.0718, 0.2322],
    [0.2249, 0.1632, 0.4502],
    [0.2509, 0.2517, 0.6324],
    [0.2680, 0.3373, 0.7790],
    [0.2762, 0.4199, 0.8897],
    [0.2755, 0.4996, 0.9648],
    [0.2594, 0.5777, 0.9986],
    [0.2153, 0.6567, 0.9806],
    [0.1602, 0.7332, 0.9252],
    [0.1130, 0.8034, 0.8482],
    [0.0927, 0.8634, 0.7655],
    [0.1179, 0.9101, 0.6900],
    [0.1922, 0.9474, 0.5993],
    [0.2992, 0.9758, 0.4953],
    [0.4210, 0.9935, 0.3912],
    [0.5400, 0.9991, 0.3005],
    [0.6384, 0.9910, 0.2365],
    [0.7205, 0.9669, 0.2073],
    [0.7994, 0.9277, 0.2042],
    [0.8704, 0.8768, 0.2146],
    [0.9290, 0.8173, 0.2261],
    [0.9707, 0.7523, 0.2262],
    [0.9921, 0.6810, 0.2059],
    [0.9963, 0.5952, 0.1724],
    [0.9853, 0.5018, 0.1324],
    [0.9610, 0.4084, 0.0921],
    [0.9253, 0.3229, 0.0577],
    [0.8797, 0.2521, 0.0349],
    [0.8230, 0.1909, 0.0195],
    [0.7547, 0.1367, 0.0093],
    [0.6747, 0.0895, 0.0045],
    [0.5830, 0.0492, 0.0049],
    [0.4796, 0.0158, 0.0106],
];

/// Blue - near-white - red, linear in sRGB; the ends and the middle are those of ColorBrewer's RdBu scheme
/// (C. Brewer, colorbrewer2.org): #2166AC, #F7F7F7 and #B2182B.
const DIVERGING_ANCHORS: [[f64; 3]; 3] = [
    [33.0 / 255.0, 102.0 / 255.0, 172.0 / 255.0],
    [247.0 / 255.0, 247.0 / 255.0, 247.0 / 255.0],
    [178.0 / 255.0, 24.0 / 255.0, 43.0 / 255.0],
];
