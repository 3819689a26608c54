//! Where things go on the image: rectangles of pixels and the world-to-pixel map of a field panel.

/// A rectangle of pixels: top-left corner and size.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PixelRect {
    /// Left column.
    pub x: i32,
    /// Top row.
    pub y: i32,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
}

impl PixelRect {
    /// The first column right of the rectangle.
    pub fn right(&self) -> i32 {
        self.x + self.width as i32
    }

    /// The first row below the rectangle.
    pub fn bottom(&self) -> i32 {
        self.y + self.height as i32
    }

    /// Whether pixel `(column, row)` lies inside.
    pub fn contains(&self, (x, y): (i64, i64)) -> bool {
        x >= self.x as i64
            && x < self.right() as i64
            && y >= self.y as i64
            && y < self.bottom() as i64
    }
}

/// Map from world coordinates (m, y up) to continuous pixel coordinates (x right, y down) with the same scale on
/// both axes. Pixel `(i, j)` covers `[i, i + 1) x [j, j + 1)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PixelMap {
    pixels_per_metre: f64,
    world_centre: [f64; 2],
    pixel_centre: [f64; 2],
}

impl PixelMap {
    /// The largest map that shows the world box `[min, max]` inside `area`, leaving `margin_px` pixels on every
    /// side, centred. `None` when the box is empty, not finite, or the area is smaller than the margins.
    pub fn fit(min: [f64; 2], max: [f64; 2], area: PixelRect, margin_px: f64) -> Option<Self> {
        let extent = [max[0] - min[0], max[1] - min[1]];
        let room = [
            area.width as f64 - 2.0 * margin_px,
            area.height as f64 - 2.0 * margin_px,
        ];
        if !(extent.iter().all(|e| e.is_finite() && *e >= 0.0) && room.iter().all(|r| *r > 0.0)) {
            return None;
        }
        let scale = [room[0] / extent[0], room[1] / extent[1]];
        let pixels_per_metre = scale[0].min(scale[1]);
        if !(pixels_per_metre.is_finite() && pixels_per_metre > 0.0) {
            return None;
        }
        Some(PixelMap {
            pixels_per_metre,
            world_centre: [0.5 * (min[0] + max[0]), 0.5 * (min[1] + max[1])],
            pixel_centre: [
                area.x as f64 + 0.5 * area.width as f64,
                area.y as f64 + 0.5 * area.height as f64,
            ],
        })
    }

    /// Continuous pixel coordinates of the world point `p`.
    pub fn to_pixel(&self, p: [f64; 2]) -> [f64; 2] {
        [
            self.pixel_centre[0] + (p[0] - self.world_centre[0]) * self.pixels_per_metre,
            self.pixel_centre[1] - (p[1] - self.world_centre[1]) * self.pixels_per_metre,
        ]
    }

    /// The world point at continuous pixel coordinates `q` (the inverse of [`PixelMap::to_pixel`]).
    pub fn to_world(&self, q: [f64; 2]) -> [f64; 2] {
        [
            self.world_centre[0] + (q[0] - self.pixel_centre[0]) / self.pixels_per_metre,
            self.world_centre[1] - (q[1] - self.pixel_centre[1]) / self.pixels_per_metre,
        ]
    }

    /// The pixel `(column, row)` that contains the world point `p`.
    pub fn pixel_of(&self, p: [f64; 2]) -> (i64, i64) {
        let q = self.to_pixel(p);
        (q[0].floor() as i64, q[1].floor() as i64)
    }

    /// Scale: pixels per metre, the same in x and y.
    pub fn pixels_per_metre(&self) -> f64 {
        self.pixels_per_metre
    }

    /// Pixel range `[first, end)` along one axis covered by a square of side `side_px` centred at `c`.
    /// Neighbouring squares of a regular lattice tile without gaps or overlaps; the pixel containing `c` is
    /// always covered.
    pub(crate) fn span(c: f64, side_px: f64) -> (i64, i64) {
        let first = (c - 0.5 * side_px).round() as i64;
        let end = ((c + 0.5 * side_px).round() as i64).max(first + 1);
        (first, end)
    }
}
