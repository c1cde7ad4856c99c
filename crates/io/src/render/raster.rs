//! The raster drawing: each particle a disc of pixels, fluids first, then walls and bodies (a
//! view along an axis: far to near).

use super::Renderer;
use super::scale::field_value;
use crate::colour::{self, BACKGROUND, Rgb, WALL, body_colour};
use crate::image::Image;
use crate::snapshot_read::{Kind, Snapshot};

impl Renderer {
    /// Draws `snap` into `img` (resized to the layout's size).
    pub fn draw(&self, snap: &Snapshot, img: &mut Image) {
        let l = &self.layout;
        img.resize(l.width, l.height, BACKGROUND);
        let r = 0.5 * self.dx * l.px_per_m;
        let clip = [
            l.plot[0].floor() as i64,
            l.plot[1].floor() as i64,
            l.plot[2].ceil() as i64,
            l.plot[3].ceil() as i64,
        ];
        let colour_of = |i: usize| match snap.kind[i] {
            Kind::Fluid => {
                let f = snap.fluid[i];
                match (
                    &self.scale,
                    field_value(self.field, self.density_fluid, snap, i),
                ) {
                    (Some(s), Some(v)) => s.colour(v),
                    _ => self
                        .fluid_colours
                        .get(f.max(0) as usize)
                        .copied()
                        .unwrap_or(colour::OTHER_FLUIDS[0]),
                }
            }
            Kind::Wall => WALL,
            Kind::Body => body_colour(snap.body[i]),
        };
        let mut draw = |i: usize| {
            let (x, y) = l.to_pixel(snap.pos[i]);
            disc(img, x, y, r, colour_of(i), clip);
        };
        if snap.depth_sorted {
            // A view along an axis: far to near, as the snapshot is ordered.
            (0..snap.len()).for_each(&mut draw);
        } else {
            // Fluids first, then walls and bodies on top.
            let fluid = |i: &usize| snap.kind[*i] == Kind::Fluid;
            (0..snap.len()).filter(fluid).for_each(&mut draw);
            (0..snap.len()).filter(|i| !fluid(i)).for_each(&mut draw);
        }
        self.overlay(snap.time, img);
    }
}

/// Fills the pixels whose centres lie within `r` of (`cx`, `cy`); a disc smaller than a pixel
/// sets the pixel its centre lies in. Clipped to `clip` (left, top, right, bottom, exclusive).
#[inline]
pub(super) fn disc(img: &mut Image, cx: f64, cy: f64, r: f64, c: Rgb, clip: [i64; 4]) {
    if !(cx.is_finite() && cy.is_finite()) {
        return;
    }
    let w = img.width as usize;
    let px = [c.0, c.1, c.2];
    if r < 0.75 {
        let (x, y) = (cx.floor() as i64, cy.floor() as i64);
        if x >= clip[0] && x < clip[2] && y >= clip[1] && y < clip[3] {
            let i = 3 * (y as usize * w + x as usize);
            img.rgb[i..i + 3].copy_from_slice(&px);
        }
        return;
    }
    let y0 = ((cy - r - 0.5).ceil() as i64).max(clip[1]);
    let y1 = ((cy + r - 0.5).floor() as i64).min(clip[3] - 1);
    let r2 = r * r;
    for y in y0..=y1 {
        let dy = y as f64 + 0.5 - cy;
        let h2 = r2 - dy * dy;
        if h2 < 0.0 {
            continue;
        }
        let half = h2.sqrt();
        let x0 = ((cx - half - 0.5).ceil() as i64).max(clip[0]);
        let x1 = ((cx + half - 0.5).floor() as i64).min(clip[2] - 1);
        if x1 < x0 {
            continue;
        }
        let row = y as usize * w;
        for p in img.rgb[3 * (row + x0 as usize)..3 * (row + x1 as usize + 1)].chunks_exact_mut(3) {
            p.copy_from_slice(&px);
        }
    }
}
