//! The picture's layout: where the plot, the annotations and the legend or colour bar go, and
//! the map from the world to pixels.

use super::{MAX_SIDE, MIN_SIDE, Size};
use glam::DVec2;

/// The position of the picture's parts \[px\] and the map from the world \[m\] to pixels.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    /// Picture width \[px\].
    pub width: u32,
    /// Picture height \[px\].
    pub height: u32,
    /// The area the particles are drawn in: left, top, right, bottom \[px\].
    pub plot: [f64; 4],
    /// The world point at the picture's plot origin (view's lower left corner) \[m\].
    pub view_min: DVec2,
    /// The world point at the view's upper right corner \[m\].
    pub view_max: DVec2,
    /// Pixels per metre.
    pub px_per_m: f64,
    /// Text height \[px\].
    pub font: f64,
    /// Left edge of the band at the right (legend or colour bar) \[px\].
    pub band_x: f64,
    /// Bottom of the top band \[px\].
    pub top: f64,
    /// Top of the bottom band \[px\].
    pub bottom: f64,
    /// Offsets that centre the view in the plot area \[px\].
    origin: (f64, f64),
}

impl Layout {
    /// Lays out a picture of the world rectangle `view_min`–`view_max` \[m\] of `size`, with a
    /// band at the right of `band(font)` pixels for a text height of `font` pixels.
    pub fn new(view_min: DVec2, view_max: DVec2, size: Size, band: impl Fn(f64) -> f64) -> Self {
        let extent = (view_max - view_min).max(DVec2::splat(1e-12));
        let (width, fixed_height) = match size {
            Size::Exact(w, h) => (w, Some(h)),
            Size::Width(w) => (w, None),
        };
        let font_of = |w: f64, h: f64| (w / 55.0).min(h / 16.0).clamp(9.0, 28.0).round();
        let margin = |font: f64| (0.6 * font).round();
        let top_of = |font: f64| (2.0 * font).round();
        let bottom_of = |font: f64| (2.4 * font).round();
        let height = fixed_height.unwrap_or_else(|| {
            let font = font_of(width as f64, f64::INFINITY);
            let plot_w = width as f64 - 2.0 * margin(font) - band(font);
            let plot_h = plot_w.max(1.0) * extent.y / extent.x;
            ((plot_h + top_of(font) + bottom_of(font)).round() as u32)
                .clamp(MIN_SIDE.max(width / 4), MAX_SIDE.min(3 * width))
        });
        let font = font_of(width as f64, height as f64);
        let band_w = band(font);
        let (w, h) = (width as f64, height as f64);
        let plot = [
            margin(font),
            top_of(font),
            (w - margin(font) - band_w).max(margin(font) + 1.0),
            (h - bottom_of(font)).max(top_of(font) + 1.0),
        ];
        let px_per_m = ((plot[2] - plot[0]) / extent.x).min((plot[3] - plot[1]) / extent.y);
        let used = extent * px_per_m;
        let origin = (
            plot[0] + 0.5 * (plot[2] - plot[0] - used.x),
            plot[3] - 0.5 * (plot[3] - plot[1] - used.y),
        );
        Self {
            width,
            height,
            plot,
            view_min,
            view_max,
            px_per_m,
            font,
            band_x: plot[2] + margin(font),
            top: plot[1],
            bottom: plot[3],
            origin,
        }
    }

    /// The pixel position (x right, y down, pixel centres at half-integers) of world point `p` \[m\].
    #[inline]
    pub fn to_pixel(&self, p: DVec2) -> (f64, f64) {
        (
            self.origin.0 + (p.x - self.view_min.x) * self.px_per_m,
            self.origin.1 - (p.y - self.view_min.y) * self.px_per_m,
        )
    }
}
