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

use crate::colour::{self, AIR, BACKGROUND, ColourMap, INK, Rgb, WALL, body_colour, fluid_colour};
use crate::error::PictureError;
use crate::image::{Anchor, Image};
use crate::run_dir::{RunDir, SnapshotEntry};
use crate::snapshot_read::{Kind, Snapshot, SnapshotReader};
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
    /// The part of the world drawn, lower left and upper right corners \[m\]; `None`: the domain
    /// and every boundary particle.
    pub view: Option<(DVec2, DVec2)>,
}

impl Default for PictureOptions {
    fn default() -> Self {
        Self {
            field: Field::Fluid,
            size: Size::Width(1200),
            range: None,
            view: None,
        }
    }
}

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

/// A field's colours: its range, map and display unit.
#[derive(Clone, Debug, PartialEq)]
pub struct FieldScale {
    /// Low end of the range, SI units.
    pub lo: f64,
    /// High end of the range, SI units.
    pub hi: f64,
    /// The colour map.
    pub map: ColourMap,
    /// Display value = SI value × `factor` (e.g. 1e-3 for kPa).
    pub factor: f64,
    /// The quantity (e.g. "gauge pressure", "density of water").
    pub quantity: String,
    /// The display unit (e.g. "kPa").
    pub unit: &'static str,
    lut: Vec<Rgb>,
}

impl FieldScale {
    fn new(field: Field, lo: f64, hi: f64, density_fluid: &str) -> Self {
        let (mut lo, mut hi) = (lo, hi);
        if !(lo.is_finite() && hi.is_finite()) {
            (lo, hi) = (0.0, 1.0);
        }
        let (map, quantity) = match field {
            Field::Pressure => {
                let m = lo.abs().max(hi.abs()).max(1e-3);
                (lo, hi) = (-m, m);
                (ColourMap::CoolWarm, "gauge pressure".to_string())
            }
            Field::Speed => {
                (lo, hi) = (0.0, hi.max(1e-6));
                (ColourMap::Viridis, "speed".to_string())
            }
            Field::Density | Field::Fluid => {
                if hi - lo < 1e-9 * hi.abs().max(1e-9) {
                    let d = (1e-3 * hi.abs()).max(1e-9);
                    (lo, hi) = (lo - d, hi + d);
                }
                (ColourMap::Viridis, format!("density of {density_fluid}"))
            }
        };
        let big = lo.abs().max(hi.abs());
        let (factor, unit) = match field {
            Field::Pressure if big >= 1e7 => (1e-6, "MPa"),
            Field::Pressure if big >= 1e4 => (1e-3, "kPa"),
            Field::Pressure => (1.0, "Pa"),
            Field::Speed => (1.0, "m/s"),
            Field::Density | Field::Fluid => (1.0, "kg/m³"),
        };
        Self {
            lo,
            hi,
            map,
            factor,
            quantity,
            unit,
            lut: map.samples(256),
        }
    }

    /// The colour of value `v` (SI units).
    #[inline]
    pub fn colour(&self, v: f64) -> Rgb {
        let t = (v - self.lo) / (self.hi - self.lo);
        let i = if t.is_nan() {
            0
        } else {
            (t * 255.0).round().clamp(0.0, 255.0) as usize
        };
        self.lut[i]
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

/// What [`Renderer::prepare`] learns from the sampled snapshots.
#[derive(Default)]
struct Survey {
    fluid_names: Vec<String>,
    boundary_min: DVec2,
    boundary_max: DVec2,
    all_min: DVec2,
    all_max: DVec2,
    fluid_count: usize,
    has_wall: bool,
    bodies: Vec<i32>,
    /// Sum and count of density per fluid index (to find the densest).
    rho_sum: Vec<(f64, usize)>,
    lo: f64,
    hi: f64,
}

/// At most this many snapshots are read to find the view and the colour range.
const SAMPLES: usize = 8;

impl Renderer {
    /// Prepares pictures of the snapshots `frames` (indices into `run.snapshots`): reads up to
    /// eight of them (one at a time, into `snap`) for the view (when `case.toml` gives no domain),
    /// the spacing (when it gives no `dx`), the fluids, walls and bodies present, and the colour
    /// range of a field.
    pub fn prepare(
        run: &RunDir,
        options: &PictureOptions,
        frames: &[usize],
        reader: &mut SnapshotReader,
        snap: &mut Snapshot,
    ) -> Result<Self, PictureError> {
        if frames.is_empty() {
            return Err(no_snapshots(run));
        }
        let mut survey = Survey {
            boundary_min: DVec2::INFINITY,
            boundary_max: DVec2::NEG_INFINITY,
            all_min: DVec2::INFINITY,
            all_max: DVec2::NEG_INFINITY,
            lo: f64::INFINITY,
            hi: f64::NEG_INFINITY,
            ..Survey::default()
        };
        let mut values = Vec::new();
        let mut density_fluid = None;
        for (k, &f) in spread(frames.len(), SAMPLES).iter().enumerate() {
            let entry = snapshot_entry(run, frames[f])?;
            reader.read(&entry.path, entry.time, snap)?;
            survey.look(snap);
            if k == 0 {
                // The densest fluid, by the first sample's mean density.
                density_fluid = survey
                    .rho_sum
                    .iter()
                    .enumerate()
                    .filter(|(_, (_, n))| *n > 0)
                    .max_by(|a, b| (a.1.0 / a.1.1 as f64).total_cmp(&(b.1.0 / b.1.1 as f64)))
                    .map(|(i, _)| i);
            }
            if options.field != Field::Fluid && options.range.is_none() {
                values.clear();
                for i in 0..snap.len() {
                    if let Some(v) = field_value(options.field, density_fluid, snap, i) {
                        values.push(v);
                    }
                }
                if let Some((lo, hi)) = quantiles(&mut values, 0.005, 0.995) {
                    survey.lo = survey.lo.min(lo);
                    survey.hi = survey.hi.max(hi);
                }
            }
        }
        if survey.all_min.x > survey.all_max.x {
            return Err(PictureError::missing(
                &run.dir,
                "the snapshots hold no particle with a finite position",
            ));
        }
        let dx = run.dx.unwrap_or_else(|| {
            let e = (survey.all_max - survey.all_min).max(DVec2::splat(1e-9));
            (e.x * e.y / survey.fluid_count.max(1) as f64).sqrt()
        });
        let (mut view_min, mut view_max) = match run.domain {
            Some((min, max)) => (min, max),
            None => (survey.all_min, survey.all_max),
        };
        if survey.boundary_min.x <= survey.boundary_max.x {
            view_min = view_min.min(survey.boundary_min);
            view_max = view_max.max(survey.boundary_max);
        }
        view_min -= DVec2::splat(dx);
        view_max += DVec2::splat(dx);
        if let Some(view) = options.view {
            (view_min, view_max) = view;
        }

        let names: Vec<String> = if survey.fluid_names.is_empty() {
            run.fluids.iter().map(|f| f.name.clone()).collect()
        } else {
            survey.fluid_names.clone()
        };
        let fluid_count = names.len().max(survey.rho_sum.len());
        let fluid_colours: Vec<Rgb> = (0..fluid_count)
            .map(|i| {
                let name = names.get(i).map(String::as_str).unwrap_or("");
                let rho0 = run
                    .fluids
                    .iter()
                    .find(|f| f.name == name)
                    .map_or(f64::NAN, |f| f.rho0);
                fluid_colour(i, name, rho0)
            })
            .collect();
        let fluid_name = |i: usize| {
            names
                .get(i)
                .cloned()
                .unwrap_or_else(|| format!("fluid {i}"))
        };
        let body_name = |b: i32| {
            run.body_names
                .get(b as usize)
                .cloned()
                .unwrap_or_else(|| format!("body {b}"))
        };

        let mut legend = Vec::new();
        for (i, (_, n)) in survey.rho_sum.iter().enumerate() {
            if *n > 0 {
                legend.push(LegendEntry {
                    colour: fluid_colours[i],
                    label: fluid_name(i),
                });
            }
        }
        if survey.has_wall {
            legend.push(LegendEntry {
                colour: WALL,
                label: "wall".into(),
            });
        }
        survey.bodies.sort_unstable();
        for &b in &survey.bodies {
            legend.push(LegendEntry {
                colour: body_colour(b),
                label: body_name(b),
            });
        }

        let scale = match options.field {
            Field::Fluid => None,
            field => {
                let (lo, hi) = options.range.unwrap_or((survey.lo, survey.hi));
                let name = density_fluid.map_or_else(|| "fluid".to_string(), fluid_name);
                Some(FieldScale::new(field, lo, hi, &name))
            }
        };
        let band = |font: f64| match &scale {
            None => legend_width(&legend, font),
            Some(s) => colour_bar_width(s, font),
        };
        let layout = Layout::new(view_min, view_max, options.size, band);
        let time_decimals = run.snapshot_interval().map_or(3, |dt| {
            ((-dt.log10() - 1e-9).ceil().max(0.0) as usize).min(9)
        });
        let title = match (&run.case_name, options.field) {
            (Some(case), Field::Fluid) => case.clone(),
            (Some(case), f) => format!("{case} · {f}"),
            (None, Field::Fluid) => String::new(),
            (None, f) => f.to_string(),
        };
        Ok(Self {
            field: options.field,
            layout,
            dx,
            scale,
            density_fluid,
            fluid_colours,
            body_names: run.body_names.clone(),
            legend,
            time_decimals,
            title,
        })
    }

    /// The layout of the pictures.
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
        let fallback = colour::OTHER_FLUIDS[0];
        for i in 0..snap.len() {
            if snap.kind[i] != Kind::Fluid {
                continue;
            }
            let f = snap.fluid[i];
            let c = match (
                &self.scale,
                field_value(self.field, self.density_fluid, snap, i),
            ) {
                (Some(s), Some(v)) => s.colour(v),
                _ => self
                    .fluid_colours
                    .get(f.max(0) as usize)
                    .copied()
                    .unwrap_or(fallback),
            };
            let (x, y) = l.to_pixel(snap.pos[i]);
            disc(img, x, y, r, c, clip);
        }
        for i in 0..snap.len() {
            let c = match snap.kind[i] {
                Kind::Fluid => continue,
                Kind::Wall => WALL,
                Kind::Body => body_colour(snap.body[i]),
            };
            let (x, y) = l.to_pixel(snap.pos[i]);
            disc(img, x, y, r, c, clip);
        }
        self.overlay(snap.time, img);
    }

    /// The time, the title, the scale bar and the legend or colour bar.
    fn overlay(&self, time: f64, img: &mut Image) {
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

    /// The body names of the case, by body index.
    pub fn body_names(&self) -> &[String] {
        &self.body_names
    }
}

impl Survey {
    fn look(&mut self, snap: &Snapshot) {
        if self.fluid_names.is_empty() {
            self.fluid_names = snap.fluid_names.clone();
        }
        let mut fluids = 0;
        for i in 0..snap.len() {
            let p = snap.pos[i];
            if !p.is_finite() {
                continue;
            }
            self.all_min = self.all_min.min(p);
            self.all_max = self.all_max.max(p);
            match snap.kind[i] {
                Kind::Fluid => {
                    fluids += 1;
                    let f = snap.fluid[i].max(0) as usize;
                    if self.rho_sum.len() <= f {
                        self.rho_sum.resize(f + 1, (0.0, 0));
                    }
                    if snap.rho[i].is_finite() {
                        self.rho_sum[f].0 += snap.rho[i];
                    }
                    self.rho_sum[f].1 += 1;
                }
                kind => {
                    self.boundary_min = self.boundary_min.min(p);
                    self.boundary_max = self.boundary_max.max(p);
                    if kind == Kind::Wall {
                        self.has_wall = true;
                    } else if !self.bodies.contains(&snap.body[i]) {
                        self.bodies.push(snap.body[i]);
                    }
                }
            }
        }
        self.fluid_count = self.fluid_count.max(fluids);
    }
}

/// The value of `field` at particle `i`, `None` where the particle keeps its fluid colour.
#[inline]
fn field_value(
    field: Field,
    density_fluid: Option<usize>,
    snap: &Snapshot,
    i: usize,
) -> Option<f64> {
    if snap.kind[i] != Kind::Fluid {
        return None;
    }
    let v = match field {
        Field::Fluid => return None,
        Field::Pressure => snap.p[i],
        Field::Speed => snap.vel[i].length(),
        Field::Density => {
            if density_fluid != Some(snap.fluid[i].max(0) as usize) {
                return None;
            }
            snap.rho[i]
        }
    };
    v.is_finite().then_some(v)
}

/// Fills the pixels whose centres lie within `r` of (`cx`, `cy`); a disc smaller than a pixel
/// sets the pixel its centre lies in. Clipped to `clip` (left, top, right, bottom, exclusive).
#[inline]
fn disc(img: &mut Image, cx: f64, cy: f64, r: f64, c: Rgb, clip: [i64; 4]) {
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

/// The `lo` and `hi` quantiles of `values` (reordered), `None` when empty.
fn quantiles(values: &mut [f64], lo: f64, hi: f64) -> Option<(f64, f64)> {
    if values.is_empty() {
        return None;
    }
    let n = values.len();
    let at = |q: f64| ((q * (n - 1) as f64).round() as usize).min(n - 1);
    let (i, j) = (at(lo), at(hi));
    let a = *values.select_nth_unstable_by(i, f64::total_cmp).1;
    let b = *values.select_nth_unstable_by(j, f64::total_cmp).1;
    Some((a, b))
}

/// The largest 1, 2 or 5 × 10^k not above `x` (> 0).
fn nice_below(x: f64) -> f64 {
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
fn format_length(l: f64) -> String {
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

/// Round tick values within \[`lo`, `hi`\], at most about `n` of them.
pub(crate) fn nice_ticks(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    if hi <= lo || !lo.is_finite() || !hi.is_finite() {
        return vec![lo];
    }
    let raw = (hi - lo) / n.max(1) as f64;
    let e = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * e)
        .find(|&s| s >= raw * (1.0 - 1e-9))
        .unwrap_or(10.0 * e);
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    (first..=last)
        .map(|k| {
            let v = k as f64 * step;
            if v.abs() < 1e-12 * step { 0.0 } else { v }
        })
        .collect()
}

/// Decimals that tell the ticks apart.
pub(crate) fn tick_decimals(ticks: &[f64]) -> usize {
    if ticks.len() < 2 {
        return 2;
    }
    let step = (ticks[1] - ticks[0]).abs();
    ((-step.log10() + 1e-9).ceil().max(0.0) as usize).min(9)
}

fn legend_width(legend: &[LegendEntry], font: f64) -> f64 {
    let f = 0.85 * font;
    let text = legend
        .iter()
        .map(|e| Image::text_size(&e.label, f).0)
        .max()
        .unwrap_or(0) as f64;
    (text + 2.5 * f).max(4.0 * font)
}

fn colour_bar_width(s: &FieldScale, font: f64) -> f64 {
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
/// there are any (in the order given, each once), else `count` spread over the run.
pub fn select_frames(snapshots: &[SnapshotEntry], times: &[f64], count: usize) -> Vec<usize> {
    if times.is_empty() {
        return spread(snapshots.len(), count);
    }
    let mut out = Vec::new();
    for &t in times {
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
    out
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_numbers() {
        assert_eq!(nice_below(0.3), 0.2);
        assert_eq!(nice_below(0.5), 0.5);
        assert_eq!(nice_below(7.0), 5.0);
        assert_eq!(format_length(0.2), "20 cm");
        assert_eq!(format_length(2.0), "2 m");
        assert_eq!(format_length(0.005), "5 mm");
        let ticks = nice_ticks(0.0, 1.0, 5);
        assert_eq!(ticks.len(), 6);
        assert!((ticks[3] - 0.6).abs() < 1e-12);
        assert_eq!(nice_ticks(-3.0, 3.0, 4), vec![-2.0, 0.0, 2.0]);
        assert_eq!(tick_decimals(&[0.0, 0.2]), 1);
        assert_eq!(tick_decimals(&[0.0, 5.0]), 0);
        assert_eq!(spread(10, 4), vec![0, 3, 6, 9]);
        assert_eq!(spread(3, 4), vec![0, 1, 2]);
        assert_eq!(spread(5, 1), vec![4]);
        assert_eq!("Speed".parse::<Field>(), Ok(Field::Speed));
        assert!("temperature".parse::<Field>().is_err());
        assert_eq!(Size::parse("640x480"), Ok(Size::Exact(640, 480)));
        assert!(Size::parse("640").is_err());
        assert!(Size::parse("10x480").is_err());
    }

    #[test]
    fn discs_cover_their_pixels() {
        let mut img = Image::new(20, 20, BACKGROUND);
        let c = Rgb(1, 2, 3);
        disc(&mut img, 10.0, 10.0, 3.0, c, [0, 0, 20, 20]);
        assert_eq!(img.get(10, 10), Some(c));
        assert_eq!(img.get(7, 10), Some(c));
        assert_eq!(img.get(6, 10), Some(BACKGROUND));
        assert_eq!(img.get(10, 13), Some(BACKGROUND));
        // Tiny disc: one pixel.
        disc(&mut img, 2.2, 2.7, 0.1, c, [0, 0, 20, 20]);
        assert_eq!(img.get(2, 2), Some(c));
        let set = img.rgb.chunks(3).filter(|p| p == &[1, 2, 3]).count();
        assert_eq!(set, 32 + 1, "a disc of radius 3 covers 32 pixel centres");
        // Clipped at the edges, no panic.
        disc(&mut img, -1.0, 19.5, 4.0, c, [0, 0, 20, 20]);
        disc(&mut img, f64::NAN, 1.0, 4.0, c, [0, 0, 20, 20]);
    }

    fn block() -> (RunDir, Snapshot) {
        let mut s = Snapshot {
            time: 0.25,
            fluid_names: vec!["water".into(), "air".into()],
            ..Snapshot::default()
        };
        let mut push = |x: f64, y: f64, fluid: i32, kind: Kind, body: i32, speed: f64| {
            s.pos.push(DVec2::new(x, y));
            s.vel.push(DVec2::new(speed, 0.0));
            s.rho.push(if fluid == 1 { 1.2 } else { 1000.0 });
            s.p.push(1000.0 * (1.0 - y));
            s.fluid.push(fluid);
            s.kind.push(kind);
            s.body.push(body);
        };
        for j in 0..10 {
            for i in 0..20 {
                let (x, y) = (0.025 + 0.05 * i as f64, 0.025 + 0.05 * j as f64);
                push(x, y, 0, Kind::Fluid, -1, y);
                push(x, y + 0.5, 1, Kind::Fluid, -1, 0.0);
            }
        }
        for i in 0..20 {
            push(0.025 + 0.05 * i as f64, -0.025, -1, Kind::Wall, -1, 0.0);
        }
        push(0.5, 0.8, -1, Kind::Body, 0, 0.0);
        let run = RunDir {
            dx: Some(0.05),
            domain: Some((DVec2::ZERO, DVec2::ONE)),
            case_name: Some("block".into()),
            body_names: vec!["box".into()],
            snapshots: vec![SnapshotEntry {
                index: 0,
                time: 0.25,
                path: PathBuf::from("unused.vtu"),
            }],
            ..RunDir::default()
        };
        (run, s)
    }

    /// A renderer prepared from an in-memory snapshot (what `prepare` does, without a file).
    fn renderer_for(run: &RunDir, snap: &Snapshot, options: &PictureOptions) -> Renderer {
        // One directory per call: the tests run in parallel and each removes its own.
        static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
        let call = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let dir = std::env::temp_dir().join(format!(
            "airwater-render-unit-{}-{call}",
            std::process::id()
        ));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(format!("{}.csv", options.field));
        let mut csv = String::from("x,y,vx,vy,rho,p,fluid\n");
        for i in 0..snap.len() {
            if snap.kind[i] == Kind::Fluid {
                let name = &snap.fluid_names[snap.fluid[i] as usize];
                csv.push_str(&format!(
                    "{},{},{},{},{},{},{name}\n",
                    snap.pos[i].x,
                    snap.pos[i].y,
                    snap.vel[i].x,
                    snap.vel[i].y,
                    snap.rho[i],
                    snap.p[i]
                ));
            }
        }
        std::fs::write(&path, csv).unwrap();
        let mut run = run.clone();
        run.snapshots[0].path = path;
        let r = Renderer::prepare(
            &run,
            options,
            &[0],
            &mut SnapshotReader::new(),
            &mut Snapshot::default(),
        )
        .unwrap();
        let _ = std::fs::remove_dir_all(&dir);
        r
    }

    #[test]
    fn fluid_picture_has_fluid_colours_where_particles_are() {
        let (run, snap) = block();
        let options = PictureOptions {
            size: Size::Exact(400, 300),
            ..PictureOptions::default()
        };
        let r = renderer_for(&run, &snap, &options);
        let mut img = Image::new(1, 1, BACKGROUND);
        r.draw(&snap, &mut img);
        assert_eq!((img.width, img.height), (400, 300));
        let at = |p: DVec2| {
            let (x, y) = r.layout().to_pixel(p);
            img.get(x as u32, y as u32).unwrap()
        };
        assert_eq!(at(DVec2::new(0.525, 0.225)), colour::WATER);
        assert_eq!(at(DVec2::new(0.525, 0.725)), colour::AIR);
        assert_eq!(at(DVec2::new(0.525, -0.025)), WALL);
        assert_eq!(at(DVec2::new(0.5, 0.8)), body_colour(0));
        // Outside the domain, beyond the particles: background.
        assert_eq!(at(DVec2::new(1.04, 0.5)), BACKGROUND);
        let labels: Vec<&str> = r.legend().iter().map(|e| e.label.as_str()).collect();
        assert_eq!(
            labels,
            ["water", "air"],
            "the CSV snapshot holds no boundary"
        );
    }

    /// `view` frames a part of the world: the layout takes its corners, particles inside keep
    /// their colour at the zoom, and no particle is drawn beside, above or below the plot.
    #[test]
    fn a_view_frames_part_of_the_world() {
        let (run, snap) = block();
        let (lo, hi) = (DVec2::new(0.3, 0.1), DVec2::new(0.7, 0.4));
        let options = PictureOptions {
            size: Size::Exact(400, 300),
            view: Some((lo, hi)),
            ..PictureOptions::default()
        };
        let r = renderer_for(&run, &snap, &options);
        assert_eq!((r.layout().view_min, r.layout().view_max), (lo, hi));
        let mut img = Image::new(1, 1, BACKGROUND);
        r.draw(&snap, &mut img);
        let (x, y) = r.layout().to_pixel(DVec2::new(0.525, 0.225));
        assert_eq!(img.get(x as u32, y as u32).unwrap(), colour::WATER);
        // A water disc of 0.05 m at this zoom spans many pixels: its neighbour's centre too.
        let (x2, _) = r.layout().to_pixel(DVec2::new(0.575, 0.225));
        assert!(x2 - x > 20.0, "{x} {x2}");
        let plot = r.layout().plot;
        // (Right of the plot is the legend, with its fluid swatches.)
        for px in 0..plot[2].floor() as u32 {
            for py in 0..img.height {
                let inside = (px as f64) >= plot[0].floor()
                    && (px as f64) < plot[2].ceil()
                    && (py as f64) >= plot[1].floor()
                    && (py as f64) < plot[3].ceil();
                let c = img.get(px, py).unwrap();
                if !inside {
                    assert!(
                        c != colour::WATER && c != colour::AIR,
                        "fluid at ({px}, {py})"
                    );
                }
            }
        }
    }

    #[test]
    fn field_pictures_use_the_colour_map() {
        let (run, snap) = block();
        for field in [Field::Pressure, Field::Speed, Field::Density] {
            let options = PictureOptions {
                field,
                size: Size::Width(300),
                range: None,
                view: None,
            };
            let r = renderer_for(&run, &snap, &options);
            let s = r.scale().unwrap();
            let mut img = Image::new(1, 1, BACKGROUND);
            r.draw(&snap, &mut img);
            assert_eq!(img.width, 300);
            let p = DVec2::new(0.525, 0.225);
            let i = snap
                .pos
                .iter()
                .position(|q| (*q - p).length() < 1e-9)
                .unwrap();
            let want = match field {
                Field::Pressure => s.colour(snap.p[i]),
                Field::Speed => s.colour(snap.vel[i].length()),
                _ => s.colour(snap.rho[i]),
            };
            let (x, y) = r.layout().to_pixel(p);
            assert_eq!(img.get(x as u32, y as u32), Some(want), "{field}");
            match field {
                Field::Pressure => {
                    assert_eq!(s.unit, "Pa");
                    assert!(s.lo < 0.0 && (s.lo + s.hi).abs() < 1e-9);
                }
                Field::Speed => assert_eq!((s.lo, s.unit), (0.0, "m/s")),
                _ => {
                    assert_eq!(s.quantity, "density of water");
                    // Air keeps its fluid colour.
                    let (x, y) = r.layout().to_pixel(DVec2::new(0.525, 0.725));
                    assert_eq!(img.get(x as u32, y as u32), Some(AIR));
                }
            }
        }
    }
}
