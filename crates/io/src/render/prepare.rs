//! [`Renderer::prepare`]: the survey of sampled snapshots that fixes a run's view, spacing,
//! fluid colours, legend and colour range.

use super::annotate::{colour_bar_width, legend_width};
use super::scale::{field_value, quantiles};
use super::{
    Field, FieldScale, Layout, LegendEntry, PictureOptions, Renderer, no_snapshots, snapshot_entry,
    spread,
};
use crate::colour::{Rgb, WALL, body_colour, fluid_colour};
use crate::error::PictureError;
use crate::projection::{Axis, Projection, Section};
use crate::run_dir::RunDir;
use crate::snapshot_read::{Kind, Snapshot, SnapshotReader};
use glam::DVec2;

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
    /// range of a field. Sets `reader`'s projection to the section asked for (the pictures are
    /// then read through the same reader).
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
        let projection = projection(run, options.section)?;
        reader.projection = projection;
        let (mut survey, density_fluid) = Survey::sample(run, options, frames, reader, snap)?;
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
        let (view_min, view_max) = survey.view(run, options, projection, dx)?;

        let names: Vec<String> = if survey.fluid_names.is_empty() {
            run.fluids.iter().map(|f| f.name.clone()).collect()
        } else {
            survey.fluid_names.clone()
        };
        let fluid_colours = fluid_colours(run, &names, survey.rho_sum.len());
        let fluid_name = |i: usize| {
            names
                .get(i)
                .cloned()
                .unwrap_or_else(|| format!("fluid {i}"))
        };
        let legend = survey.legend(run, &fluid_colours, &fluid_name);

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
            title: title(run, options.field, projection),
        })
    }
}

/// The colour of each fluid index: by name and reference density where the case lists the fluid.
fn fluid_colours(run: &RunDir, names: &[String], present: usize) -> Vec<Rgb> {
    let fluid_count = names.len().max(present);
    (0..fluid_count)
        .map(|i| {
            let name = names.get(i).map(String::as_str).unwrap_or("");
            let rho0 = run
                .fluids
                .iter()
                .find(|f| f.name == name)
                .map_or(f64::NAN, |f| f.rho0);
            fluid_colour(i, name, rho0)
        })
        .collect()
}

/// The title at the top right: the case, the field (none for fluid pictures) and the slice or
/// view of a 3D run.
fn title(run: &RunDir, field: Field, projection: Projection) -> String {
    let field = (field != Field::Fluid).then(|| field.to_string());
    [run.case_name.clone(), field, projection.describe()]
        .into_iter()
        .flatten()
        .collect::<Vec<_>>()
        .join(" · ")
}

/// The projection of `section` for this run: the plane in 2D; in 3D a slice of half width `dx`
/// (the domain's middle normal to y by default) or a view. Refuses a section of a 2D run and a
/// slice outside the domain.
pub(super) fn projection(run: &RunDir, section: Section) -> Result<Projection, PictureError> {
    if run.dimension != 3 {
        return match section {
            Section::Default => Ok(Projection::Plane),
            _ => Err(PictureError::missing(
                &run.dir,
                "a 2D run has no third axis to slice or look along (--slice and --along are for \
                 3D runs)",
            )),
        };
    }
    let (Some(dx), Some((min, max))) = (run.dx, run.domain) else {
        return Err(PictureError::missing(
            &run.dir,
            "a 3D picture needs the case's resolution.dx and domain (case.toml)",
        ));
    };
    Ok(match section {
        Section::Default => Projection::Slice {
            axis: Axis::Y,
            at: 0.5 * (min.y + max.y),
            half_width: dx,
        },
        Section::Slice { axis, at } => {
            let (lo, hi) = (min[axis.index()], max[axis.index()]);
            if !(lo..=hi).contains(&at) {
                return Err(PictureError::missing(
                    &run.dir,
                    format!(
                        "the slice {axis} = {at} lies outside the domain ({axis} from {lo} to {hi} m)"
                    ),
                ));
            }
            Projection::Slice {
                axis,
                at,
                half_width: dx,
            }
        }
        Section::Along(axis) => Projection::Along(axis),
    })
}

impl Survey {
    /// Reads up to [`SAMPLES`] of `frames` (one at a time, into `snap`) and surveys them; also
    /// returns the fluid coloured by density (the densest by the first sample's mean density).
    fn sample(
        run: &RunDir,
        options: &PictureOptions,
        frames: &[usize],
        reader: &mut SnapshotReader,
        snap: &mut Snapshot,
    ) -> Result<(Self, Option<usize>), PictureError> {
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
        Ok((survey, density_fluid))
    }

    /// The view: the case's domain (else every particle seen) and every boundary particle, with
    /// a margin of `dx`; `options.view` where given, refused when it misses that world entirely.
    fn view(
        &self,
        run: &RunDir,
        options: &PictureOptions,
        projection: Projection,
        dx: f64,
    ) -> Result<(DVec2, DVec2), PictureError> {
        let (mut view_min, mut view_max) = match run.domain {
            Some((min, max)) => (projection.flat(min), projection.flat(max)),
            None => (self.all_min, self.all_max),
        };
        if self.boundary_min.x <= self.boundary_max.x {
            view_min = view_min.min(self.boundary_min);
            view_max = view_max.max(self.boundary_max);
        }
        view_min -= DVec2::splat(dx);
        view_max += DVec2::splat(dx);
        if let Some((lo, hi)) = options.view {
            if lo.x >= view_max.x || lo.y >= view_max.y || hi.x <= view_min.x || hi.y <= view_min.y
            {
                return Err(PictureError::missing(
                    &run.dir,
                    format!(
                        "the view {},{},{},{} lies outside the run's world (x from {:.4} to \
                         {:.4} m, y from {:.4} to {:.4} m)",
                        lo.x, lo.y, hi.x, hi.y, view_min.x, view_max.x, view_min.y, view_max.y
                    ),
                ));
            }
            return Ok((lo, hi));
        }
        Ok((view_min, view_max))
    }

    /// The legend: the fluids present, the wall, the bodies (sorted by index).
    fn legend(
        &mut self,
        run: &RunDir,
        fluid_colours: &[Rgb],
        fluid_name: &dyn Fn(usize) -> String,
    ) -> Vec<LegendEntry> {
        let body_name = |b: i32| {
            run.body_names
                .get(b as usize)
                .cloned()
                .unwrap_or_else(|| format!("body {b}"))
        };
        let mut legend = Vec::new();
        for (i, (_, n)) in self.rho_sum.iter().enumerate() {
            if *n > 0 {
                legend.push(LegendEntry {
                    colour: fluid_colours[i],
                    label: fluid_name(i),
                });
            }
        }
        if self.has_wall {
            legend.push(LegendEntry {
                colour: WALL,
                label: "wall".into(),
            });
        }
        self.bodies.sort_unstable();
        for &b in &self.bodies {
            legend.push(LegendEntry {
                colour: body_colour(b),
                label: body_name(b),
            });
        }
        legend
    }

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
