//! An animated GIF of a run: the pictures of [`crate::render`] of (up to `max_frames` of) its
//! snapshots, at `fps` frames per second, looping.
//!
//! One global palette serves every frame: the picture's own colours (background, fluids, walls,
//! bodies, 160 samples of the colour map) and a grey ramp for the antialiased text, at most 255;
//! index 255 is transparent. Pixels map to the palette through a 32 × 32 × 32 table of nearest
//! entries, built once. Each frame after the first holds only the rectangle that changed, with the
//! unchanged pixels inside it transparent over the previous frame, which keeps the file small
//! where the water is still. GIF delays are in hundredths of a second, so the frame rate is
//! rounded to one of 100/n.

use crate::colour::{BACKGROUND, INK, Rgb};
use crate::error::{IoError, PictureError};
use crate::fsutil::write_atomically_with;
use crate::image::Image;
use crate::render::{PictureOptions, Renderer, spread};
use crate::run_dir::RunDir;
use crate::snapshot_read::{Snapshot, SnapshotReader};
use std::borrow::Cow;
use std::path::Path;

/// How to make an animation.
#[derive(Clone, Debug, PartialEq)]
pub struct AnimationOptions {
    /// The pictures.
    pub picture: PictureOptions,
    /// Frames per second (0.5 to 100).
    pub fps: f64,
    /// At most this many frames: snapshots are skipped evenly beyond it.
    pub max_frames: usize,
}

/// What an animation holds.
#[derive(Clone, Debug, PartialEq)]
pub struct AnimationReport {
    /// Frames written.
    pub frames: usize,
    /// Frame size \[px\].
    pub width: u32,
    /// Frame size \[px\].
    pub height: u32,
    /// Delay between frames \[s\] (a whole number of hundredths).
    pub frame_delay: f64,
    /// File size \[bytes\].
    pub bytes: u64,
}

/// The transparent palette index.
const TRANSPARENT: u8 = 255;

/// Writes the animation of `run` to `path` (a `.gif`), atomically.
pub fn write_animation(
    run: &RunDir,
    options: &AnimationOptions,
    path: &Path,
) -> Result<AnimationReport, PictureError> {
    let frames: Vec<usize> = spread(run.snapshots.len(), options.max_frames.max(1));
    let mut reader = SnapshotReader::new();
    let mut snap = Snapshot::default();
    let renderer = Renderer::prepare(run, &options.picture, &frames, &mut reader, &mut snap)?;
    let (w, h) = (renderer.layout().width, renderer.layout().height);
    if w > u16::MAX as u32 || h > u16::MAX as u32 {
        return Err(PictureError::draw(
            path,
            "a GIF is at most 65535 pixels a side",
        ));
    }
    let palette = Palette::new(&renderer.colours());
    let delay_cs = (100.0 / options.fps.clamp(0.5, 100.0)).round().max(1.0) as u16;
    let mut img = Image::new(1, 1, BACKGROUND);
    let mut previous: Vec<u8> = Vec::new();
    let mut indices: Vec<u8> = Vec::new();
    let mut patch: Vec<u8> = Vec::new();
    let gif_error = |e: gif::EncodingError| match e {
        gif::EncodingError::Io(e) => PictureError::from(IoError::new("write", path, e)),
        e => PictureError::draw(path, e),
    };
    write_atomically_with(path, |file| {
        let mut encoder =
            gif::Encoder::new(file, w as u16, h as u16, &palette.bytes).map_err(gif_error)?;
        encoder
            .set_repeat(gif::Repeat::Infinite)
            .map_err(gif_error)?;
        for (k, &f) in frames.iter().enumerate() {
            let entry = &run.snapshots[f];
            reader.read(&entry.path, entry.time, &mut snap)?;
            renderer.draw(&snap, &mut img);
            indices.clear();
            indices.extend(img.rgb.chunks_exact(3).map(|p| palette.index(p)));
            let mut frame = gif::Frame {
                width: w as u16,
                height: h as u16,
                delay: delay_cs,
                dispose: gif::DisposalMethod::Keep,
                ..gif::Frame::default()
            };
            if k == 0 {
                frame.buffer = Cow::Borrowed(&indices);
                encoder.write_frame(&frame).map_err(gif_error)?;
            } else {
                let Some([x0, y0, x1, y1]) = changed(&previous, &indices, w as usize) else {
                    // Nothing changed: a one-pixel transparent frame keeps the timing.
                    frame.width = 1;
                    frame.height = 1;
                    frame.transparent = Some(TRANSPARENT);
                    frame.buffer = Cow::Borrowed(&[TRANSPARENT]);
                    encoder.write_frame(&frame).map_err(gif_error)?;
                    continue;
                };
                patch.clear();
                for y in y0..y1 {
                    let row = y * w as usize;
                    for x in x0..x1 {
                        let (now, was) = (indices[row + x], previous[row + x]);
                        patch.push(if now == was { TRANSPARENT } else { now });
                    }
                }
                frame.left = x0 as u16;
                frame.top = y0 as u16;
                frame.width = (x1 - x0) as u16;
                frame.height = (y1 - y0) as u16;
                frame.transparent = Some(TRANSPARENT);
                frame.buffer = Cow::Borrowed(&patch);
                encoder.write_frame(&frame).map_err(gif_error)?;
            }
            std::mem::swap(&mut previous, &mut indices);
        }
        encoder.into_inner().map_err(gif_error)?;
        Ok::<(), PictureError>(())
    })?;
    let bytes = std::fs::metadata(path).map(|m| m.len()).unwrap_or(0);
    Ok(AnimationReport {
        frames: frames.len(),
        width: w,
        height: h,
        frame_delay: delay_cs as f64 / 100.0,
        bytes,
    })
}

/// The bounding rectangle (`x0, y0, x1, y1`, exclusive ends) of the pixels that differ.
fn changed(a: &[u8], b: &[u8], w: usize) -> Option<[usize; 4]> {
    let h = a.len() / w;
    let row_differs = |y: usize| a[y * w..(y + 1) * w] != b[y * w..(y + 1) * w];
    let y0 = (0..h).find(|&y| row_differs(y))?;
    let y1 = (y0..h).rev().find(|&y| row_differs(y))? + 1;
    let (mut x0, mut x1) = (w, 0);
    for y in y0..y1 {
        let (ra, rb) = (&a[y * w..(y + 1) * w], &b[y * w..(y + 1) * w]);
        if let Some(first) = (0..w).find(|&x| ra[x] != rb[x]) {
            x0 = x0.min(first);
            let last = (first..w).rev().find(|&x| ra[x] != rb[x]).unwrap_or(first);
            x1 = x1.max(last + 1);
        }
    }
    Some([x0, y0, x1, y1])
}

/// A palette of at most 255 colours and the table of nearest entries.
struct Palette {
    /// RGB triples, 256 entries (the last is the transparent one).
    bytes: Vec<u8>,
    /// Nearest entry for each colour at 5 bits a channel.
    table: Vec<u8>,
}

impl Palette {
    fn new(colours: &[Rgb]) -> Self {
        let mut entries: Vec<Rgb> = Vec::with_capacity(255);
        let add = |c: Rgb, entries: &mut Vec<Rgb>| {
            if entries.len() < 255 && !entries.contains(&c) {
                entries.push(c);
            }
        };
        // The greys of antialiased text on the background come first, so they always fit.
        for k in 0..24 {
            add(BACKGROUND.lerp(INK, k as f64 / 23.0), &mut entries);
        }
        for &c in colours {
            add(c, &mut entries);
        }
        let mut bytes = Vec::with_capacity(3 * 256);
        for c in &entries {
            bytes.extend_from_slice(&[c.0, c.1, c.2]);
        }
        bytes.resize(3 * 256, 0);
        let mut table = vec![0u8; 1 << 15];
        for (cell, t) in table.iter_mut().enumerate() {
            let centre = |v: usize| ((v << 3) | 4) as i32;
            let (r, g, b) = (
                centre(cell >> 10),
                centre((cell >> 5) & 31),
                centre(cell & 31),
            );
            let mut best = (i32::MAX, 0);
            for (i, c) in entries.iter().enumerate() {
                let d = (r - c.0 as i32).pow(2) + (g - c.1 as i32).pow(2) + (b - c.2 as i32).pow(2);
                if d < best.0 {
                    best = (d, i);
                }
            }
            *t = best.1 as u8;
        }
        // Exact colours map to themselves even where a cell's centre is nearer another entry.
        for (i, c) in entries.iter().enumerate() {
            table[Self::cell(c.0, c.1, c.2)] = i as u8;
        }
        Self { bytes, table }
    }

    #[inline]
    fn cell(r: u8, g: u8, b: u8) -> usize {
        ((r as usize >> 3) << 10) | ((g as usize >> 3) << 5) | (b as usize >> 3)
    }

    #[inline]
    fn index(&self, p: &[u8]) -> u8 {
        self.table[Self::cell(p[0], p[1], p[2])]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::colour::{AIR, WATER};

    #[test]
    fn palette_keeps_exact_colours() {
        let p = Palette::new(&[WATER, AIR]);
        let at = |c: Rgb| {
            let i = p.index(&[c.0, c.1, c.2]) as usize;
            Rgb(p.bytes[3 * i], p.bytes[3 * i + 1], p.bytes[3 * i + 2])
        };
        assert_eq!(at(WATER), WATER);
        assert_eq!(at(AIR), AIR);
        assert_eq!(at(BACKGROUND), BACKGROUND);
        assert_eq!(at(INK), INK);
    }

    #[test]
    fn changed_rectangle() {
        let a = vec![0u8; 12];
        let mut b = a.clone();
        assert_eq!(changed(&a, &b, 4), None);
        b[5] = 1;
        b[10] = 1;
        assert_eq!(changed(&a, &b, 4), Some([1, 1, 3, 3]));
    }
}
