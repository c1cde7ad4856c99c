//! The annotations around the particles: the time, the title, the scale bar, and the legend
//! or colour bar at the right (and the widths they take).

use super::scale::{nice_ticks, tick_decimals};
use super::{FieldScale, LegendEntry, Renderer};
use crate::colour::INK;
use crate::image::{Anchor, Image};

impl Renderer {
    /// The time, the title, the scale bar and the legend or colour bar.
    pub(super) fn overlay(&self, time: f64, img: &mut Image) {
        let l = &self.layout;
        let font = l.font;
        let top_mid = (0.5 * l.top) as i32;
        let time = if time.is_finite() {
            // + 0.0 turns −0 into 0.
            format!("t = {:.*} s", self.time_decimals, time + 0.0)
        } else {
            "t = ?".into()
        };
        img.text(&time, l.plot[0] as i32, top_mid, font, INK, Anchor::Left);
        if !self.title.is_empty() {
            let right = (l.width as f64 - (0.6 * font).round()) as i32;
            img.text(&self.title, right, top_mid, 0.85 * font, INK, Anchor::Right);
        }

        // Scale bar: the largest 1, 2 or 5 × 10^k metres within a quarter of the view.
        let span = l.view_max.x - l.view_min.x;
        let length = nice_below(0.25 * span);
        let px = length * l.px_per_m;
        let y = (l.bottom + 0.5 * (l.height as f64 - l.bottom)).round();
        let x0 = l.plot[0].round();
        let thick = (0.3 * font).round().max(2.0);
        img.fill_rect(
            x0 as i64,
            (y - 0.5 * thick) as i64,
            (x0 + px.max(1.0)) as i64,
            (y + 0.5 * thick) as i64,
            INK,
        );
        img.text(
            &format_length(length),
            (x0 + px + 0.5 * font) as i32,
            y as i32,
            0.85 * font,
            INK,
            Anchor::Left,
        );

        match &self.scale {
            None => self.draw_legend(img),
            Some(s) => self.draw_colour_bar(s, img),
        }
    }

    fn draw_legend(&self, img: &mut Image) {
        let l = &self.layout;
        let font = 0.85 * l.font;
        let x = l.band_x;
        let mut y = l.top + 0.5 * font;
        for e in &self.legend {
            let s = font.round();
            img.fill_rect(x as i64, y as i64, (x + s) as i64, (y + s) as i64, e.colour);
            img.text(
                &e.label,
                (x + 1.5 * s) as i32,
                (y + 0.5 * s) as i32,
                font,
                INK,
                Anchor::Left,
            );
            y += 1.6 * s;
        }
    }

    fn draw_colour_bar(&self, s: &FieldScale, img: &mut Image) {
        let l = &self.layout;
        let font = 0.85 * l.font;
        let x0 = l.band_x.round();
        img.text(
            &s.quantity,
            x0 as i32,
            l.top as i32,
            font,
            INK,
            Anchor::TopLeft,
        );
        img.text(
            &format!("[{}]", s.unit),
            x0 as i32,
            (l.top + 1.2 * font) as i32,
            font,
            INK,
            Anchor::TopLeft,
        );
        let bar_top = (l.top + 3.0 * font).round();
        let bar_bottom = l.bottom.round().max(bar_top + 8.0);
        let bar_w = font.round();
        let rows = (bar_bottom - bar_top) as i64;
        for k in 0..rows {
            let t = 1.0 - (k as f64 + 0.5) / rows as f64;
            let c = s.map.at(t);
            let y = bar_top as i64 + k;
            img.fill_rect(x0 as i64, y, (x0 + bar_w) as i64, y + 1, c);
        }
        let (lo, hi) = (s.lo * s.factor, s.hi * s.factor);
        let ticks = nice_ticks(
            lo,
            hi,
            ((rows as f64) / (2.5 * font)).clamp(2.0, 8.0) as usize,
        );
        let decimals = tick_decimals(&ticks);
        for v in ticks {
            let t = (v - lo) / (hi - lo);
            let y = bar_bottom - t * (bar_bottom - bar_top);
            img.fill_rect(
                (x0 + bar_w) as i64,
                y as i64,
                (x0 + bar_w + 0.4 * font) as i64,
                y as i64 + 1,
                INK,
            );
            img.text(
                &format!("{v:.decimals$}"),
                (x0 + bar_w + 0.6 * font) as i32,
                y as i32,
                font,
                INK,
                Anchor::Left,
            );
        }
    }
}

/// The largest 1, 2 or 5 × 10^k not above `x` (> 0).
pub(super) fn nice_below(x: f64) -> f64 {
    if !(x > 0.0 && x.is_finite()) {
        return 1.0;
    }
    let e = 10f64.powf(x.log10().floor());
    [5.0, 2.0, 1.0]
        .into_iter()
        .map(|m| m * e)
        .find(|&v| v <= x * (1.0 + 1e-9))
        .unwrap_or(e)
}

/// A length for a scale bar: `2 m`, `50 cm`, `5 mm`.
pub(super) fn format_length(l: f64) -> String {
    let trim = |v: f64| {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    };
    if l >= 1.0 {
        format!("{} m", trim(l))
    } else if l >= 0.01 {
        format!("{} cm", trim(l * 100.0))
    } else if l >= 1e-3 {
        format!("{} mm", trim(l * 1000.0))
    } else {
        format!("{l:.1e} m")
    }
}

pub(super) fn legend_width(legend: &[LegendEntry], font: f64) -> f64 {
    let f = 0.85 * font;
    let text = legend
        .iter()
        .map(|e| Image::text_size(&e.label, f).0)
        .max()
        .unwrap_or(0) as f64;
    (text + 2.5 * f).max(4.0 * font)
}

pub(super) fn colour_bar_width(s: &FieldScale, font: f64) -> f64 {
    let f = 0.85 * font;
    let ticks = nice_ticks(s.lo * s.factor, s.hi * s.factor, 8);
    let d = tick_decimals(&ticks);
    let labels = ticks
        .iter()
        .map(|v| Image::text_size(&format!("{v:.d$}"), f).0)
        .max()
        .unwrap_or(0) as f64;
    let title = Image::text_size(&s.quantity, f)
        .0
        .max(Image::text_size(&format!("[{}]", s.unit), f).0) as f64;
    (f + 0.6 * font + labels).max(title) + 0.6 * font
}
