//! An RGB picture in memory, drawn into directly (rectangles, discs) or through plotters (text,
//! charts), and written as PNG.
//!
//! Text uses DejaVu Sans, embedded in the binary (the `dejavu` crate), through [`crate::text`]; the
//! same font is registered with plotters as [`FONT`] ([`register_fonts`]) for the text sizes it
//! estimates itself (legends), so nothing needs a system font.

use crate::colour::Rgb;
use crate::error::{IoError, PictureError};
use crate::fsutil::write_atomically_with;
use plotters::prelude::FontStyle;
use std::path::Path;
use std::sync::OnceLock;

/// The font family name under which DejaVu Sans is registered with plotters.
pub const FONT: &str = "sans-serif";

/// Registers DejaVu Sans (regular and bold) with plotters as [`FONT`]; later calls do nothing.
pub fn register_fonts() {
    static DONE: OnceLock<()> = OnceLock::new();
    DONE.get_or_init(|| {
        // The embedded fonts are valid TrueType files; a failure would only lose the text.
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular());
        let _ = plotters::style::register_font(FONT, FontStyle::Bold, dejavu::sans::bold());
    });
}

/// Where a text's anchor point lies on the text.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Anchor {
    /// Top left corner.
    TopLeft,
    /// Top right corner.
    TopRight,
    /// Middle of the left side.
    Left,
    /// Middle of the right side.
    Right,
    /// Centre.
    Centre,
    /// Middle of the bottom side.
    Bottom,
}

/// An RGB picture, 3 bytes a pixel, rows top to bottom.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Image {
    /// Width \[px\].
    pub width: u32,
    /// Height \[px\].
    pub height: u32,
    /// `3 · width · height` bytes, row-major from the top left.
    pub rgb: Vec<u8>,
}

impl Image {
    /// A `width × height` picture filled with `background`.
    pub fn new(width: u32, height: u32, background: Rgb) -> Self {
        let mut img = Self {
            width,
            height,
            rgb: Vec::new(),
        };
        img.resize(width, height, background);
        img
    }

    /// Makes the picture `width × height` and fills it with `background`, reusing the buffer.
    pub fn resize(&mut self, width: u32, height: u32, background: Rgb) {
        self.width = width;
        self.height = height;
        let n = width as usize * height as usize;
        self.rgb.clear();
        self.rgb.reserve(3 * n);
        for _ in 0..n {
            self.rgb
                .extend_from_slice(&[background.0, background.1, background.2]);
        }
    }

    /// The colour of pixel (`x`, `y`), `None` outside.
    pub fn get(&self, x: u32, y: u32) -> Option<Rgb> {
        if x >= self.width || y >= self.height {
            return None;
        }
        let i = 3 * (y as usize * self.width as usize + x as usize);
        Some(Rgb(self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]))
    }

    /// Fills the pixels `x0 ≤ x < x1`, `y0 ≤ y < y1` (clipped to the picture).
    pub fn fill_rect(&mut self, x0: i64, y0: i64, x1: i64, y1: i64, c: Rgb) {
        let (w, h) = (self.width as i64, self.height as i64);
        let (x0, x1) = (x0.clamp(0, w), x1.clamp(0, w));
        let (y0, y1) = (y0.clamp(0, h), y1.clamp(0, h));
        for y in y0..y1 {
            let row = 3 * (y * w) as usize;
            for px in self.rgb[row + 3 * x0 as usize..row + 3 * x1 as usize].chunks_exact_mut(3) {
                px.copy_from_slice(&[c.0, c.1, c.2]);
            }
        }
    }

    /// Draws `text` at pixel (`x`, `y`) with the anchor `anchor`, `size` pixels high (the line
    /// height), antialiased over what is there.
    pub fn text(&mut self, text: &str, x: i32, y: i32, size: f64, c: Rgb, anchor: Anchor) {
        let (w, h) = crate::text::measure(text, size, false);
        let (dx, dy) = match anchor {
            Anchor::TopLeft => (0, 0),
            Anchor::TopRight => (-w, 0),
            Anchor::Left => (0, -h / 2),
            Anchor::Right => (-w, -h / 2),
            Anchor::Centre => (-w / 2, -h / 2),
            Anchor::Bottom => (-w / 2, -h),
        };
        let (width, height) = (self.width as i32, self.height as i32);
        let rgb = &mut self.rgb;
        crate::text::rasterise(text, size, false, |px, py, coverage| {
            let (px, py) = (px + x + dx, py + y + dy);
            if px < 0 || py < 0 || px >= width || py >= height {
                return;
            }
            let i = 3 * (py as usize * width as usize + px as usize);
            let t = coverage as f64;
            let was = Rgb(rgb[i], rgb[i + 1], rgb[i + 2]);
            let now = was.lerp(c, t);
            rgb[i..i + 3].copy_from_slice(&[now.0, now.1, now.2]);
        });
    }

    /// The width and height \[px\] of `text` drawn `size` pixels high.
    pub fn text_size(text: &str, size: f64) -> (u32, u32) {
        let (w, h) = crate::text::measure(text, size, false);
        (w.max(0) as u32, h.max(0) as u32)
    }

    /// The PNG encoding of the picture.
    pub fn encode_png<W: std::io::Write>(&self, w: W) -> Result<(), png::EncodingError> {
        let mut encoder = png::Encoder::new(w, self.width, self.height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_compression(png::Compression::Fast);
        let mut writer = encoder.write_header()?;
        writer.write_image_data(&self.rgb)?;
        writer.finish()
    }

    /// Writes the picture to `path` as PNG, atomically.
    pub fn write_png(&self, path: &Path) -> Result<(), PictureError> {
        write_atomically_with(path, |w| {
            self.encode_png(w).map_err(|e| match e {
                png::EncodingError::IoError(e) => IoError::new("write", path, e).into(),
                e => PictureError::draw(path, e),
            })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::colour::{BACKGROUND, INK};

    #[test]
    fn rectangles_text_and_png() {
        let mut img = Image::new(120, 40, BACKGROUND);
        img.fill_rect(-5, -5, 10, 10, INK);
        assert_eq!(img.get(0, 0), Some(INK));
        assert_eq!(img.get(10, 10), Some(BACKGROUND));
        assert_eq!(img.get(120, 0), None);
        img.text("t = 1 s", 20, 5, 20.0, INK, Anchor::TopLeft);
        let inked = img.rgb.chunks(3).filter(|p| p[0] < 128).count();
        assert!(
            inked > 100 + 20,
            "the text drew {} dark pixels",
            inked - 100
        );
        let (w, h) = Image::text_size("t = 1 s", 20.0);
        assert!(w > 30 && h > 10, "{w} x {h}");
        let mut png = Vec::new();
        img.encode_png(&mut png).unwrap();
        let decoder = png::Decoder::new(&png[..]);
        let reader = decoder.read_info().unwrap();
        assert_eq!((reader.info().width, reader.info().height), (120, 40));
    }
}
