//! Particle pictures of a run's snapshots: each particle a disc of diameter `dx` (the case's
//! `resolution.dx`), coloured by fluid (water blue, air light blue-grey, walls dark grey, each
//! body its own colour; a legend at the right) or by a field (gauge pressure, speed or density,
//! with a colour bar in units at the right); the simulated time in the top left corner, the case
//! and the field in the top right, a scale bar at the bottom left.
//!
//! Discs are rasterised straight into an RGB buffer ([`Image`]) — a disc is a few rows of pixel
//! spans, each one square root — and only the text goes through plotters and the embedded font,
//! so a picture of 100,000 particles costs a few tens of milliseconds, most of it reading the
//! snapshot and encoding the PNG. Particles are drawn without antialiasing: fluid particles
//! first, then walls and bodies on top; a disc smaller than a pixel still sets the pixel its
//! centre lies in.
//!
//! A 3D run is drawn as a slice (by default the particles within `dx` of the domain's middle
//! plane normal to y, x to the right and z up) or as a view along an axis, far to near, walls left
//! out ([`crate::projection`]).
//!
//! The picture frames a fixed view of the whole run — the case's domain and every boundary
//! particle, with a margin of `dx` — and a field's colour range is fixed over the pictures made
//! together (from the 0.5 % and 99.5 % quantiles of up to eight of them, so that single fast air
//! particles do not wash out the scale), so pictures of one run compare. Gauge pressure uses the
//! diverging `coolwarm` map symmetric about 0 Pa; speed (from 0) and density the `viridis` map.
//! Density colours the particles of the densest fluid (the others keep their fluid colour): one
//! scale cannot show water at 1000 kg/m³ and air at 1.2 kg/m³ together.
//!
//! [`Renderer::prepare`] reads the snapshots it samples one at a time, as [`write_pictures`] and
//! [`crate::animation::write_animation`] do: at most one snapshot is in memory at once.

mod annotate;
mod layout;
mod prepare;
mod raster;
mod scale;
#[cfg(test)]
mod tests;

pub use layout::Layout;
pub use scale::FieldScale;

use crate::colour::{self, AIR, BACKGROUND, INK, Rgb, WALL};
use crate::error::PictureError;
use crate::image::Image;
use crate::projection::Section;
use crate::run_dir::{RunDir, SnapshotEntry};
use crate::snapshot_read::{Snapshot, SnapshotReader};
use glam::DVec2;
use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;

/// What colours the particles.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Field {
    /// The fluid (and wall or body) each particle belongs to.
    #[default]
    Fluid,
    /// Gauge pressure `P − P_bg` \[Pa\].
    Pressure,
    /// Speed `|v|` [m/s].
    Speed,
    /// Density [kg/m³] of the densest fluid.
    Density,
}

impl Field {
    /// Every field, in the order of the command line's help.
    pub const ALL: [Field; 4] = [Field::Fluid, Field::Pressure, Field::Speed, Field::Density];

    /// The lowercase name (`fluid`, `pressure`, `speed`, `density`), as in file names.
    pub fn name(self) -> &'static str {
        match self {
            Field::Fluid => "fluid",
            Field::Pressure => "pressure",
            Field::Speed => "speed",
            Field::Density => "density",
        }
    }
}

impl fmt::Display for Field {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Field {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Field::ALL
            .into_iter()
            .find(|f| f.name() == s.to_ascii_lowercase())
            .ok_or_else(|| {
                format!("unknown field {s:?} (expected fluid, pressure, speed or density)")
            })
    }
}

/// The size of a picture.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Size {
    /// Exactly `width × height` pixels; the view is fitted inside, keeping its aspect.
    Exact(u32, u32),
    /// This width \[px\], the height following the view's aspect.
    Width(u32),
}

/// The smallest width or height of a picture \[px\].
pub const MIN_SIDE: u32 = 64;
/// The largest width or height of a picture \[px\].
pub const MAX_SIDE: u32 = 8192;

impl Size {
    /// Parses `WxH` (e.g. `1280x720`), each side in [`MIN_SIDE`, `MAX_SIDE`].
    pub fn parse(s: &str) -> Result<Size, String> {
        let bad = || format!("bad size {s:?} (expected WIDTHxHEIGHT in pixels, e.g. 1280x720)");
        let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
        let w: u32 = w.trim().parse().map_err(|_| bad())?;
        let h: u32 = h.trim().parse().map_err(|_| bad())?;
        for side in [w, h] {
            if !(MIN_SIDE..=MAX_SIDE).contains(&side) {
                return Err(format!(
                    "bad size {s:?}: each side must be {MIN_SIDE} to {MAX_SIDE} pixels"
                ));
            }
        }
        Ok(Size::Exact(w, h))
    }
}

/// How to draw pictures.
#[derive(Clone, Debug, PartialEq)]
pub struct PictureOptions {
    /// What colours the particles.
    pub field: Field,
    /// The picture size.
    pub size: Size,
    /// The colour range of the field in SI units (Pa, m/s, kg/m³); `None`: from the snapshots.
    pub range: Option<(f64, f64)>,
    /// The part of the world drawn, lower left and upper right corners \[m\] on the picture's
    /// axes; `None`: the domain and every boundary particle.
    pub view: Option<(DVec2, DVec2)>,
    /// What part of a 3D run is drawn ([`crate::projection`]).
    pub section: Section,
}

impl Default for PictureOptions {
    fn default() -> Self {
        Self {
            field: Field::Fluid,
            size: Size::Width(1200),
            range: None,
            view: None,
            section: Section::Default,
        }
    }
}

/// One row of the legend of a fluid picture.
#[derive(Clone, Debug, PartialEq)]
pub struct LegendEntry {
    /// The colour.
    pub colour: Rgb,
    /// What it marks ("water", "wall", a body's name).
    pub label: String,
}

/// Draws the snapshots of one run with one view, one colour range and one legend.
#[derive(Clone, Debug)]
pub struct Renderer {
    field: Field,
    layout: Layout,
    dx: f64,
    scale: Option<FieldScale>,
    /// The fluid coloured by density, by index.
    density_fluid: Option<usize>,
    /// Colour of each fluid index.
    fluid_colours: Vec<Rgb>,
    body_names: Vec<String>,
    legend: Vec<LegendEntry>,
    time_decimals: usize,
    title: String,
}

impl Renderer {
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// The field scale (`None` for fluid pictures).
    pub fn scale(&self) -> Option<&FieldScale> {
        self.scale.as_ref()
    }

    /// The particle diameter \[m\] (the case's `dx`, or an estimate from the particle count).
    pub fn dx(&self) -> f64 {
        self.dx
    }

    /// The legend of a fluid picture (what is present: fluids, walls, bodies).
    pub fn legend(&self) -> &[LegendEntry] {
        &self.legend
    }

    /// Every colour a picture can hold but the antialiased text's: background, ink, fluids,
    /// walls, bodies and the colour map (for the palette of an animation).
    pub fn colours(&self) -> Vec<Rgb> {
        let mut c = vec![BACKGROUND, INK, WALL, AIR];
        c.extend(&self.fluid_colours);
        c.extend(colour::BODIES);
        if let Some(s) = &self.scale {
            c.extend(s.map.samples(160));
        }
        c
    }

    pub fn body_names(&self) -> &[String] {
        &self.body_names
    }
}

/// `count` indices spread evenly over `0..n`, first and last included (all when `count ≥ n`).
pub fn spread(n: usize, count: usize) -> Vec<usize> {
    if n == 0 || count == 0 {
        return Vec::new();
    }
    if count >= n {
        return (0..n).collect();
    }
    if count == 1 {
        return vec![n - 1];
    }
    let mut out: Vec<usize> = (0..count)
        .map(|k| ((k * (n - 1)) as f64 / (count - 1) as f64).round() as usize)
        .collect();
    out.dedup();
    out
}

/// The snapshots to draw (indices into `snapshots`): the nearest to each of `times` \[s\] when
/// there are any (in the order given, each once), else `count` spread over the run. A time further
/// than half the mean snapshot spacing outside the snapshots' span is refused with the span.
pub fn select_frames(
    snapshots: &[SnapshotEntry],
    times: &[f64],
    count: usize,
) -> Result<Vec<usize>, String> {
    if times.is_empty() {
        return Ok(spread(snapshots.len(), count));
    }
    let (Some(first), Some(last)) = (snapshots.first(), snapshots.last()) else {
        return Ok(Vec::new());
    };
    let slack = 0.5 * (last.time - first.time) / (snapshots.len() - 1).max(1) as f64;
    let mut out = Vec::new();
    for &t in times {
        if !(t >= first.time - slack && t <= last.time + slack) {
            return Err(format!(
                "--times: {t} s lies outside the run's snapshots (from {} to {} s)",
                first.time, last.time
            ));
        }
        let nearest = snapshots
            .iter()
            .enumerate()
            .min_by(|a, b| (a.1.time - t).abs().total_cmp(&(b.1.time - t).abs()))
            .map(|(i, _)| i);
        if let Some(i) = nearest
            && !out.contains(&i)
        {
            out.push(i);
        }
    }
    Ok(out)
}

fn no_snapshots(run: &RunDir) -> PictureError {
    PictureError::missing(
        &run.times_path(),
        "no snapshots to draw (a run with output.snapshots = \"none\" has none)",
    )
}

fn snapshot_entry(run: &RunDir, i: usize) -> Result<&SnapshotEntry, PictureError> {
    run.snapshots.get(i).ok_or_else(|| no_snapshots(run))
}

/// The file name of the picture of `field` for snapshot `index`: `FIELD_NNNNNN.png`.
pub fn picture_name(field: Field, index: usize) -> String {
    format!("{}_{index:06}.png", field.name())
}

/// Draws the snapshots `frames` (indices into `run.snapshots`) into `out_dir` (created), one PNG
/// each, named by [`picture_name`]. Returns the paths written.
pub fn write_pictures(
    run: &RunDir,
    options: &PictureOptions,
    frames: &[usize],
    out_dir: &Path,
) -> Result<Vec<PathBuf>, PictureError> {
    if frames.is_empty() {
        return Err(no_snapshots(run));
    }
    let mut reader = SnapshotReader::new();
    let mut snap = Snapshot::default();
    let renderer = Renderer::prepare(run, options, frames, &mut reader, &mut snap)?;
    crate::fsutil::create_dir(out_dir)?;
    // What a picture writer interrupted at once left behind.
    crate::fsutil::remove_stale_temporaries(out_dir);
    let mut img = Image::new(1, 1, BACKGROUND);
    let mut written = Vec::with_capacity(frames.len());
    for &f in frames {
        let entry = snapshot_entry(run, f)?;
        reader.read(&entry.path, entry.time, &mut snap)?;
        renderer.draw(&snap, &mut img);
        let path = out_dir.join(picture_name(options.field, entry.index));
        img.write_png(&path)?;
        written.push(path);
    }
    Ok(written)
}
