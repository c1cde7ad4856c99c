//! Line plots as PNG: a title, axis labels with units, a legend, several series — solid lines for
//! what was measured, dashed lines for theory, markers for scattered points — drawn with plotters
//! and the embedded font. Used by `airwater plot` (see [`crate::run_plots`]) and meant for
//! `airwater validate` ("measured vs theory on the same axes"):
//!
//! ```no_run
//! use airwater_io::plot::{LinePlot, Series};
//! let t: Vec<f64> = (0..100).map(|i| i as f64 * 0.01).collect();
//! let measured: Vec<(f64, f64)> = t.iter().map(|&t| (t, 1.0 + 0.2 * t + 0.01 * (40.0 * t).sin())).collect();
//! let theory: Vec<(f64, f64)> = t.iter().map(|&t| (t, 1.0 + 0.2 * t)).collect();
//! LinePlot::new("Elliptical drop", "time [s]", "semi-axis a [m]")
//!     .with(Series::line("SPH", measured))
//!     .with(Series::dashed("theory", theory))
//!     .write_png(std::path::Path::new("drop.png"), 900, 560)
//!     .unwrap();
//! ```
//!
//! Several plots over one another, sharing the width of the picture: [`write_panels`]. Points with
//! a non-finite coordinate break a line (they are not drawn). Axis ranges fit the data (5 % of
//! room in y) unless set.

use crate::colour::{BACKGROUND, INK, LINES, Rgb};
use crate::error::PictureError;
use crate::image::{FONT, Image, register_fonts};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind,
};
use std::path::Path;

/// How a series is drawn.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LineStyle {
    /// A solid line (measured values).
    #[default]
    Solid,
    /// A dashed line (theory, a reference).
    Dashed,
    /// A small filled circle at each point, no line.
    Markers,
}

/// One series of a plot: `(x, y)` points in the units of the axes.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// The legend's text (empty: not in the legend).
    pub label: String,
    /// The points, drawn in order.
    pub points: Vec<(f64, f64)>,
    /// Line, dashed line or markers.
    pub style: LineStyle,
    /// The colour; `None`: the plot's next line colour ([`LINES`], in series order).
    pub colour: Option<Rgb>,
}

impl Series {
    /// A solid line.
    pub fn line(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            label: label.into(),
            points,
            style: LineStyle::Solid,
            colour: None,
        }
    }

    /// A dashed line.
    pub fn dashed(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            style: LineStyle::Dashed,
            ..Self::line(label, points)
        }
    }

    /// Markers at the points.
    pub fn markers(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            style: LineStyle::Markers,
            ..Self::line(label, points)
        }
    }

    /// The same series in colour `c`.
    pub fn with_colour(mut self, c: Rgb) -> Self {
        self.colour = Some(c);
        self
    }
}

/// Where the legend goes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LegendPosition {
    /// The corner where it covers the fewest points; when every corner covers some, the upper
    /// right with the y range raised to make room.
    #[default]
    Auto,
    /// Upper right corner of the plot area.
    UpperRight,
    /// Upper left corner.
    UpperLeft,
    /// Lower right corner.
    LowerRight,
    /// Lower left corner.
    LowerLeft,
    /// No legend.
    None,
}

/// A plot of lines against one pair of axes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LinePlot {
    /// Title above the plot (may be empty).
    pub title: String,
    /// The x axis label, with its unit (e.g. `time [s]`).
    pub x_label: String,
    /// The y axis label, with its unit (e.g. `force [N/m]`).
    pub y_label: String,
    /// The series, drawn in order (later ones on top).
    pub series: Vec<Series>,
    /// Fixed x range; `None`: the data's.
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range; `None`: the data's, with 5 % of room.
    pub y_range: Option<(f64, f64)>,
    /// Where the legend goes.
    pub legend: LegendPosition,
}

impl LinePlot {
    /// An empty plot with a title and axis labels (units in the labels).
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            ..Self::default()
        }
    }

    /// The plot with one more series.
    pub fn with(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }

    /// Adds a series.
    pub fn push(&mut self, s: Series) {
        self.series.push(s);
    }

    /// The plot as a `width × height` picture.
    pub fn render(&self, width: u32, height: u32) -> Result<Image, String> {
        render_panels(std::slice::from_ref(self), width, height)
    }

    /// Writes the plot to `path` as a `width × height` PNG, atomically.
    pub fn write_png(&self, path: &Path, width: u32, height: u32) -> Result<(), PictureError> {
        write_panels(path, std::slice::from_ref(self), width, height)
    }

    /// The x and y ranges drawn.
    fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let finite = || {
            self.series
                .iter()
                .flat_map(|s| s.points.iter())
                .filter(|(x, y)| x.is_finite() && y.is_finite())
        };
        let span = |it: &mut dyn Iterator<Item = f64>| {
            it.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            })
        };
        let x = self.x_range.unwrap_or_else(|| {
            let (lo, hi) = span(&mut finite().map(|p| p.0));
            widen(lo, hi, 0.0)
        });
        let y = self.y_range.unwrap_or_else(|| {
            let (lo, hi) = span(&mut finite().filter(|p| p.0 >= x.0 && p.0 <= x.1).map(|p| p.1));
            widen(lo, hi, 0.05)
        });
        (x, y)
    }

    /// The font size, the ranges (y's top raised for the legend where it needs room) and the
    /// legend's place of this plot on `area`.
    fn layout(&self, area: &DrawingArea<Canvas<'_>, Shift>) -> (f64, Ranges, LegendPosition) {
        let (w, h) = area.dim_in_pixel();
        let font = (h as f64 / 26.0)
            .clamp(11.0, 18.0)
            .min(w as f64 / 40.0)
            .max(10.0);
        let ((x0, x1), (y0, mut y1)) = self.ranges();
        let legend = self.place_legend(w, h, font, (x0, x1), (y0, &mut y1));
        (font, ((x0, x1), (y0, y1)), legend)
    }

    /// The width of this plot's y axis on `area` ([`y_axis_width`]).
    fn axis_width(&self, area: &DrawingArea<Canvas<'_>, Shift>) -> i32 {
        let (font, (_, (y0, y1)), _) = self.layout(area);
        y_axis_width(area, font, y0, y1)
    }

    /// Draws the plot on `area` with a y axis at least `axis` pixels wide (so the panels of one
    /// figure line up).
    fn draw_on(&self, area: &DrawingArea<Canvas<'_>, Shift>, axis: i32) -> Result<(), String> {
        let (w, h) = area.dim_in_pixel();
        let (font, ((x0, x1), (y0, y1)), legend) = self.layout(area);
        let err = |e: &dyn std::fmt::Display| e.to_string();
        let mut builder = ChartBuilder::on(area);
        builder
            .margin((0.8 * font) as i32)
            .margin_right((2.2 * font) as i32)
            .x_label_area_size((2.6 * font) as i32)
            .y_label_area_size(y_axis_width(area, font, y0, y1).max(axis));
        if !self.title.is_empty() {
            builder.caption(
                &self.title,
                (FONT, 1.2 * font).into_font().color(&INK.to_plotters()),
            );
        }
        let mut chart = builder
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| err(&e))?;
        let x_fmt = |v: &f64| format_axis(*v, x0, x1);
        let y_fmt = |v: &f64| format_axis(*v, y0, y1);
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .x_labels(((w as f64) / (7.0 * font)).clamp(3.0, 10.0) as usize)
            .y_labels(((h as f64) / (3.0 * font)).clamp(3.0, 10.0) as usize)
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&y_fmt)
            .label_style((FONT, 0.9 * font).into_font().color(&INK.to_plotters()))
            .axis_desc_style((FONT, font).into_font().color(&INK.to_plotters()))
            .light_line_style(RGBColor(235, 235, 235))
            .bold_line_style(RGBColor(215, 215, 215))
            .axis_style(INK.to_plotters())
            .draw()
            .map_err(|e| err(&e))?;
        let mut labelled = false;
        for (i, s) in self.series.iter().enumerate() {
            let colour = s.colour.unwrap_or(LINES[i % LINES.len()]).to_plotters();
            let stroke = ShapeStyle::from(colour).stroke_width(2);
            let segments = finite_runs(&s.points);
            let mut first = true;
            for seg in segments {
                let drawn = match (s.style, seg.len()) {
                    (LineStyle::Markers, _) | (_, 1) => chart
                        .draw_series(
                            seg.iter()
                                .map(|&p| Circle::new(p, 3, ShapeStyle::from(colour).filled())),
                        )
                        .map_err(|e| err(&e))?,
                    (LineStyle::Solid, _) => chart
                        .draw_series(LineSeries::new(seg.iter().copied(), stroke))
                        .map_err(|e| err(&e))?,
                    (LineStyle::Dashed, _) => chart
                        .draw_series(DashedLineSeries::new(seg.iter().copied(), 9, 6, stroke))
                        .map_err(|e| err(&e))?,
                };
                if first && !s.label.is_empty() {
                    let style = s.style;
                    drawn.label(&s.label).legend(move |(x, y)| match style {
                        LineStyle::Markers => {
                            Circle::new((x + 10, y), 3, colour.filled()).into_dyn()
                        }
                        LineStyle::Solid => {
                            PathElement::new(vec![(x, y), (x + 20, y)], stroke).into_dyn()
                        }
                        LineStyle::Dashed => PathElement::new(
                            vec![(x, y), (x + 8, y), (x + 8, y), (x + 12, y)],
                            stroke,
                        )
                        .into_dyn(),
                    });
                    labelled = true;
                }
                first = false;
            }
        }
        let position = match legend {
            LegendPosition::UpperRight | LegendPosition::Auto => {
                Some(SeriesLabelPosition::UpperRight)
            }
            LegendPosition::UpperLeft => Some(SeriesLabelPosition::UpperLeft),
            LegendPosition::LowerRight => Some(SeriesLabelPosition::LowerRight),
            LegendPosition::LowerLeft => Some(SeriesLabelPosition::LowerLeft),
            LegendPosition::None => None,
        };
        if let (true, Some(position)) = (labelled, position) {
            chart
                .configure_series_labels()
                .position(position)
                .background_style(BACKGROUND.to_plotters().mix(0.85))
                .border_style(RGBColor(160, 160, 160))
                .label_font((FONT, 0.9 * font).into_font().color(&INK.to_plotters()))
                .draw()
                .map_err(|e| err(&e))?;
        }
        Ok(())
    }
}

impl LinePlot {
    /// Where the legend goes in a `w × h` pixel panel with text `font` pixels high; for
    /// [`LegendPosition::Auto`] with no free corner, raises `y.1` so the legend fits above the data.
    fn place_legend(
        &self,
        w: u32,
        h: u32,
        font: f64,
        x: (f64, f64),
        y: (f64, &mut f64),
    ) -> LegendPosition {
        let labels: Vec<&str> = self
            .series
            .iter()
            .filter(|s| !s.label.is_empty())
            .map(|s| s.label.as_str())
            .collect();
        if self.legend != LegendPosition::Auto || labels.is_empty() {
            return self.legend;
        }
        // The legend box as a fraction of the plot area (plotters' layout, approximately).
        let caption = if self.title.is_empty() {
            0.0
        } else {
            1.6 * font
        };
        let plot_w = (w as f64 - 6.2 * font).max(1.0);
        let plot_h = (h as f64 - 4.2 * font - caption).max(1.0);
        let text_w = labels
            .iter()
            .map(|l| crate::text::measure(l, 0.9 * font, false).0)
            .max()
            .unwrap_or(0) as f64;
        let fw = ((text_w + 45.0) / plot_w).min(1.0);
        let fh = ((labels.len() as f64 * 1.25 * 0.9 * font + 16.0) / plot_h).min(1.0);
        let (y0, y1) = (y.0, *y.1);
        let covered = |right: bool, upper: bool| {
            self.series
                .iter()
                .flat_map(|s| s.points.iter())
                .filter(|(px, py)| {
                    let nx = (px - x.0) / (x.1 - x.0);
                    let ny = (py - y0) / (y1 - y0);
                    let in_x = if right { nx >= 1.0 - fw } else { nx <= fw };
                    let in_y = if upper { ny >= 1.0 - fh } else { ny <= fh };
                    in_x && in_y && nx.is_finite() && ny.is_finite()
                })
                .count()
        };
        let corners = [
            (LegendPosition::UpperRight, covered(true, true)),
            (LegendPosition::UpperLeft, covered(false, true)),
            (LegendPosition::LowerRight, covered(true, false)),
            (LegendPosition::LowerLeft, covered(false, false)),
        ];
        let (best, count) = corners
            .into_iter()
            .min_by_key(|c| c.1)
            .expect("four corners");
        if count == 0 || fh >= 0.5 {
            return best;
        }
        // No free corner: room above the data.
        *y.1 = y1 + (y1 - y0) * fh / (1.0 - fh);
        LegendPosition::UpperRight
    }
}

/// The maximal runs of finite points of `points`.
fn finite_runs(points: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut run = Vec::new();
    for &(x, y) in points {
        if x.is_finite() && y.is_finite() {
            run.push((x, y));
        } else if !run.is_empty() {
            out.push(std::mem::take(&mut run));
        }
    }
    if !run.is_empty() {
        out.push(run);
    }
    out
}

/// `lo..hi` with `pad` of its span added each side; a usable range when empty or a single value.
fn widen(lo: f64, hi: f64, pad: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    if hi - lo <= 1e-12 * lo.abs().max(hi.abs()) {
        let d = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        return (lo - d, hi + d);
    }
    let d = pad * (hi - lo);
    (lo - d, hi + d)
}

/// An x range and a y range.
type Ranges = ((f64, f64), (f64, f64));

/// The width \[px\] of the y axis's label area: the widest tick label (of those the range can
/// give), a gap, and the axis title's line, at least 4.6 font sizes.
fn y_axis_width(area: &DrawingArea<Canvas<'_>, Shift>, font: f64, y0: f64, y1: f64) -> i32 {
    let style: TextStyle = (FONT, 0.9 * font).into_font().into();
    let widest = (0..=20)
        .map(|k| format_axis(y0 + (y1 - y0) * k as f64 / 20.0, y0, y1))
        .filter_map(|label| area.estimate_text_size(&label, &style).ok())
        .map(|(w, _)| w)
        .max()
        .unwrap_or(0);
    (widest as f64 + 2.6 * font).max(4.6 * font).ceil() as i32
}

/// An axis label: enough decimals for the axis's span, or scientific for very large or small
/// values.
fn format_axis(v: f64, lo: f64, hi: f64) -> String {
    let span = (hi - lo).abs();
    let big = lo.abs().max(hi.abs());
    if v.abs() < 1e-12 * big.max(1e-300) {
        return "0".into();
    }
    if !(1e-3..1e6).contains(&big) || span < 1e-4 * big {
        return format!("{v:.2e}");
    }
    let decimals = ((-(span / 5.0).log10()).ceil().max(0.0) as usize).min(6);
    format!("{v:.decimals$}")
}

fn render_panels(panels: &[LinePlot], width: u32, height: u32) -> Result<Image, String> {
    register_fonts();
    if panels.is_empty() {
        return Err("no plots to draw".into());
    }
    let mut img = Image::new(width, height, BACKGROUND);
    {
        let area =
            Canvas(BitMapBackend::with_buffer(&mut img.rgb, (width, height))).into_drawing_area();
        let parts = area.split_evenly((panels.len(), 1));
        let axis = panels
            .iter()
            .zip(&parts)
            .map(|(panel, part)| panel.axis_width(part))
            .max()
            .unwrap_or(0);
        for (panel, part) in panels.iter().zip(&parts) {
            panel.draw_on(part, axis)?;
        }
        area.present().map_err(|e| e.to_string())?;
    }
    Ok(img)
}

/// Plotters' bitmap backend with the text of [`crate::text`] (glyphs at their bearings).
struct Canvas<'a>(BitMapBackend<'a>);

type CanvasError<'a> = DrawingErrorKind<<BitMapBackend<'a> as DrawingBackend>::ErrorType>;

impl<'a> DrawingBackend for Canvas<'a> {
    type ErrorType = <BitMapBackend<'a> as DrawingBackend>::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.0.get_size()
    }

    fn ensure_prepared(&mut self) -> Result<(), CanvasError<'a>> {
        self.0.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), CanvasError<'a>> {
        self.0.present()
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), CanvasError<'a>> {
        self.0.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), CanvasError<'a>> {
        self.0.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), CanvasError<'a>> {
        self.0.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), CanvasError<'a>> {
        self.0.draw_path(path, style)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), CanvasError<'a>> {
        self.0.draw_circle(center, radius, style, fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), CanvasError<'a>> {
        self.0.fill_polygon(vert, style)
    }

    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        size: (u32, u32),
        src: &[u8],
    ) -> Result<(), CanvasError<'a>> {
        self.0.blit_bitmap(pos, size, src)
    }

    fn draw_text<T: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &T,
        pos: BackendCoord,
    ) -> Result<(), CanvasError<'a>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let bold = matches!(style.style(), plotters_backend::FontStyle::Bold);
        let (w, h) = crate::text::measure(text, style.size(), bold);
        let anchor = style.anchor();
        let dx = match anchor.h_pos {
            HPos::Left => 0,
            HPos::Right => -w,
            HPos::Center => -w / 2,
        };
        let dy = match anchor.v_pos {
            VPos::Top => 0,
            VPos::Center => -h / 2,
            VPos::Bottom => -h,
        };
        let transform = style.transform();
        let (width, height) = self.get_size();
        let mut result = Ok(());
        crate::text::rasterise(text, style.size(), bold, |x, y, coverage| {
            let (x, y) = transform.transform(x + dx, y + dy);
            let (x, y) = (x + pos.0, y + pos.1);
            if result.is_ok() && x >= 0 && y >= 0 && (x as u32) < width && (y as u32) < height {
                result = self.0.draw_pixel(
                    (x, y),
                    BackendColor {
                        alpha: color.alpha * coverage as f64,
                        rgb: color.rgb,
                    },
                );
            }
        });
        result
    }

    fn estimate_text_size<T: BackendTextStyle>(
        &self,
        text: &str,
        style: &T,
    ) -> Result<(u32, u32), CanvasError<'a>> {
        let bold = matches!(style.style(), plotters_backend::FontStyle::Bold);
        let (w, h) = crate::text::measure(text, style.size(), bold);
        let (w, h) = style.transform().transform(w, h);
        Ok((w.unsigned_abs(), h.unsigned_abs()))
    }
}

/// Writes `panels` one over another into one `width × height` PNG at `path`, atomically.
pub fn write_panels(
    path: &Path,
    panels: &[LinePlot],
    width: u32,
    height: u32,
) -> Result<(), PictureError> {
    let img = render_panels(panels, width, height).map_err(|e| PictureError::draw(path, e))?;
    img.write_png(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plot_with_theory_draws_its_lines() {
        let measured: Vec<(f64, f64)> = (0..50)
            .map(|i| (i as f64, (i as f64 * 0.2).sin()))
            .collect();
        let theory: Vec<(f64, f64)> = (0..50)
            .map(|i| (i as f64, 0.9 * (i as f64 * 0.2).sin()))
            .collect();
        let plot = LinePlot::new("A test", "time [s]", "value [m]")
            .with(Series::line("measured", measured).with_colour(Rgb(200, 0, 0)))
            .with(Series::dashed("theory", theory).with_colour(Rgb(0, 0, 200)))
            .with(Series::markers("", vec![(10.0, 0.5), (f64::NAN, 1.0)]));
        let img = plot.render(600, 400).unwrap();
        assert_eq!((img.width, img.height), (600, 400));
        let count = |c: [u8; 3]| img.rgb.chunks(3).filter(|p| *p == c).count();
        assert!(count([200, 0, 0]) > 200, "the solid line");
        assert!(count([0, 0, 200]) > 100, "the dashed line");
        assert!(count([200, 0, 0]) > count([0, 0, 200]), "dashes leave gaps");
        let ink = img
            .rgb
            .chunks(3)
            .filter(|p| p[0] < 80 && p[1] < 80 && p[2] < 80)
            .count();
        assert!(ink > 500, "axes and text");
    }

    #[test]
    fn the_y_axis_title_clears_wide_tick_labels() {
        // The title's pixels (where the plot differs from one without it) lie left of every tick
        // label's pixel, with a gap.
        for (lo, hi) in [(-999_999.0, 999_999.0), (-1000.0, -999.9), (-10.0, -9.999)] {
            let draw = |title: &str| {
                LinePlot::new("wide", "time [s]", title)
                    .with(Series::line("e", vec![(0.0, lo), (1.0, hi)]))
                    .render(500, 400)
                    .unwrap()
            };
            let (with, without) = (draw("total energy [J]"), draw(""));
            let px = |img: &Image, x: usize, y: usize| {
                let i = 3 * (y * img.width as usize + x);
                [img.rgb[i], img.rgb[i + 1], img.rgb[i + 2]]
            };
            let left = 0..img_axis(&without);
            let rows = 0..without.height as usize;
            let columns = |hit: &dyn Fn(usize, usize) -> bool| -> Vec<usize> {
                left.clone()
                    .filter(|&x| rows.clone().any(|y| hit(x, y)))
                    .collect()
            };
            let title = columns(&|x, y| px(&with, x, y) != px(&without, x, y));
            let labels = columns(&|x, y| px(&without, x, y).iter().all(|&c| c < 160));
            let (Some(t), Some(l)) = (title.last(), labels.first()) else {
                panic!("{lo}..{hi}: no title or no labels drawn");
            };
            assert!(
                t + 2 <= *l,
                "{lo}..{hi}: title to column {t}, labels from {l}"
            );
        }
    }

    #[test]
    fn the_panels_of_one_figure_share_their_y_axis_column() {
        let panel = |hi: f64| {
            LinePlot::new("", "time [s]", "value")
                .with(Series::line("v", vec![(0.0, 0.0), (1.0, hi)]))
        };
        let img = render_panels(&[panel(1.0), panel(-999_999.0)], 500, 800).unwrap();
        let half = |top: bool| {
            let (w, h) = (img.width as usize, img.height as usize / 2);
            let rows = if top { 0..h } else { h..2 * h };
            let mut part = Image::new(w as u32, h as u32, BACKGROUND);
            for (k, y) in rows.enumerate() {
                part.rgb[3 * k * w..3 * (k + 1) * w]
                    .copy_from_slice(&img.rgb[3 * y * w..3 * (y + 1) * w]);
            }
            img_axis(&part)
        };
        assert_eq!(half(true), half(false));
    }

    /// The column of the y axis: the first drawn down the whole middle third.
    fn img_axis(img: &Image) -> usize {
        let h = img.height as usize;
        (0..img.width as usize)
            .find(|&x| (h / 3..2 * h / 3).all(|y| img.rgb[3 * (y * img.width as usize + x)] < 120))
            .expect("a y axis")
    }

    #[test]
    fn ranges_and_labels() {
        assert_eq!(widen(f64::INFINITY, f64::NEG_INFINITY, 0.05), (0.0, 1.0));
        assert_eq!(widen(2.0, 2.0, 0.05), (1.8, 2.2));
        assert_eq!(format_axis(0.4, 0.0, 1.0), "0.4");
        assert_eq!(format_axis(0.012, 0.0, 0.04), "0.012");
        assert_eq!(format_axis(1500.0, 0.0, 5000.0), "1500");
        assert_eq!(format_axis(2e-5, 0.0, 1e-4), "2.00e-5");
        assert_eq!(
            finite_runs(&[(0.0, 1.0), (1.0, f64::NAN), (2.0, 1.0), (3.0, 1.0)]).len(),
            2
        );
        // An empty plot still draws its axes.
        let img = LinePlot::new("", "x [m]", "y [m]")
            .render(300, 200)
            .unwrap();
        assert_eq!(img.width, 300);
    }
}
