//! Text in DejaVu Sans (embedded by the `dejavu` crate), rasterised with ab_glyph: each glyph at
//! its advance, kerned, with its own bearing. Plotters 0.3.7's ab_glyph path drops the glyphs'
//! bearings (letters sit unevenly), so pictures draw text with [`rasterise`] and plots go through a
//! backend that does ([`crate::plot`]).
//!
//! `size` is the line height in pixels (ascent − descent), as plotters' font size.

use ab_glyph::{Font, FontRef, GlyphId, PxScale, ScaleFont, point};
use std::sync::OnceLock;

/// DejaVu Sans regular and bold, parsed once.
fn fonts() -> &'static Option<[FontRef<'static>; 2]> {
    static FONTS: OnceLock<Option<[FontRef<'static>; 2]>> = OnceLock::new();
    FONTS.get_or_init(|| {
        let regular = FontRef::try_from_slice(dejavu::sans::regular()).ok()?;
        let bold = FontRef::try_from_slice(dejavu::sans::bold()).ok()?;
        Some([regular, bold])
    })
}

/// Where each glyph of `text` starts on its line, kerned: calls `at(glyph, caret)` for each, and
/// returns the caret after the last \[px\].
fn lay_out<F: Font>(
    scaled: &impl ScaleFont<F>,
    text: &str,
    mut at: impl FnMut(GlyphId, f32),
) -> f32 {
    let mut caret = 0.0f32;
    let mut prev: Option<GlyphId> = None;
    for c in text.chars() {
        let id = scaled.glyph_id(c);
        if let Some(p) = prev {
            caret += scaled.kern(p, id);
        }
        at(id, caret);
        caret += scaled.h_advance(id);
        prev = Some(id);
    }
    caret
}

/// The width and height \[px\] of `text` at line height `size` \[px\].
pub fn measure(text: &str, size: f64, bold: bool) -> (i32, i32) {
    let Some(fonts) = fonts() else {
        return (0, 0);
    };
    let scaled = fonts[bold as usize].as_scaled(PxScale::from(size as f32));
    let caret = lay_out(&scaled, text, |_, _| {});
    (
        caret.ceil() as i32,
        (scaled.ascent() - scaled.descent()).ceil() as i32,
    )
}

/// Calls `plot(x, y, coverage)` for every pixel `text` covers, with the top left of its line box
/// (the ascent line at the start of the text) at (0, 0); coverage in (0, 1].
pub fn rasterise(text: &str, size: f64, bold: bool, mut plot: impl FnMut(i32, i32, f32)) {
    let Some(fonts) = fonts() else {
        return;
    };
    let font = &fonts[bold as usize];
    let scale = PxScale::from(size as f32);
    let scaled = font.as_scaled(scale);
    let ascent = scaled.ascent();
    lay_out(&scaled, text, |id, caret| {
        let glyph = id.with_scale_and_position(scale, point(caret, ascent));
        if let Some(outline) = font.outline_glyph(glyph) {
            let b = outline.px_bounds();
            let (x0, y0) = (b.min.x as i32, b.min.y as i32);
            outline.draw(|x, y, coverage| {
                if coverage > 0.0 {
                    plot(x0 + x as i32, y0 + y as i32, coverage.min(1.0));
                }
            });
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn glyphs_lie_inside_the_measured_box() {
        let (w, h) = measure("water 1.5 m", 20.0, false);
        assert!(w > 60 && w < 160, "{w}");
        assert_eq!(h, 20);
        let (mut max_x, mut max_y, mut n) = (0, 0, 0);
        rasterise("water 1.5 m", 20.0, false, |x, y, _| {
            assert!(x >= 0 && y >= 0, "({x}, {y})");
            max_x = max_x.max(x);
            max_y = max_y.max(y);
            n += 1;
        });
        assert!(n > 100);
        assert!(max_x <= w && max_y <= h, "{max_x} {max_y} in {w} x {h}");
        assert!(measure("ab", 20.0, true).0 > measure("ab", 20.0, false).0 - 1);
    }
}
