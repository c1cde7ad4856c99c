//! `airwater render DIR`: PNG pictures of a run's snapshots (by default four spread over the run,
//! into `DIR/pictures/`), or with `--animate` an animated GIF of the whole run; and the pictures
//! `run` makes at its end ([`after_run`]).

use crate::{EXIT_BAD_INPUT, EXIT_FAILED};
use airwater_core::Vec2 as DVec2;
use airwater_core::{Simulation, Vector};
use airwater_io::animation::{AnimationOptions, write_animation};
use airwater_io::driver::{End, Ending, Output, Schedule};
use airwater_io::projection::{Axis, Section};
use airwater_io::render::{Field, PictureOptions, Size, select_frames, write_pictures};
use airwater_io::run_dir::RunDir;
use airwater_io::run_plots::write_run_plots;
use airwater_io::{IoError, PictureError};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// Arguments of `airwater render`.
#[derive(clap::Args, Debug)]
pub struct RenderArgs {
    /// The output directory of a run (holding `particles/times.csv`).
    pub dir: PathBuf,
    /// What colours the particles: fluid, pressure (gauge), speed or density.
    #[arg(long, default_value = "fluid", value_parser = parse_field)]
    pub field: Field,
    /// Draw the snapshots nearest to these times \[s\] (comma separated) instead of spreading them.
    #[arg(long, value_delimiter = ',', value_name = "T,...")]
    pub times: Vec<f64>,
    /// Number of pictures spread over the run, first and last included (without --times).
    #[arg(long, default_value_t = 4, value_name = "N")]
    pub frames: usize,
    /// Picture size in pixels, e.g. 1280x720 (default: 1200 wide, 640 for --animate, the height
    /// following the domain).
    #[arg(long, value_name = "WxH", value_parser = Size::parse)]
    pub size: Option<Size>,
    /// Write an animated GIF of the whole run (DIR/pictures/FIELD.gif) instead of pictures.
    #[arg(long)]
    pub animate: bool,
    /// Frames per second of the animation.
    #[arg(long, default_value_t = 10.0, value_name = "N")]
    pub fps: f64,
    /// At most this many frames in the animation (snapshots are skipped evenly beyond).
    #[arg(long, default_value_t = 150, value_name = "N")]
    pub max_frames: usize,
    /// Fixed colour range LO,HI of the field in SI units (Pa, m/s, kg/m³).
    #[arg(long, value_name = "LO,HI", value_parser = parse_range, allow_hyphen_values = true)]
    pub range: Option<(f64, f64)>,
    /// Draw only this part of the world, X0,Y0,X1,Y1 in metres on the picture's axes (lower left,
    /// upper right; default: the domain and the walls).
    #[arg(long, value_name = "X0,Y0,X1,Y1", value_parser = parse_view, allow_hyphen_values = true)]
    pub view: Option<(DVec2, DVec2)>,
    /// A 3D run: draw the particles within dx of the plane AXIS=VALUE, e.g. y=0.22 (default: the
    /// middle of the domain normal to y). The picture's axes are the other two (x right, z up
    /// for y).
    #[arg(long, value_name = "AXIS=VALUE", value_parser = parse_slice, conflicts_with = "along")]
    pub slice: Option<(Axis, f64)>,
    /// A 3D run: draw every fluid and body particle seen along this axis (x, y or z), far to near,
    /// the walls left out.
    #[arg(long, value_name = "AXIS", value_parser = parse_axis)]
    pub along: Option<Axis>,
    /// Where the pictures go (default DIR/pictures).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print nothing but errors.
    #[arg(long)]
    pub quiet: bool,
}

fn parse_field(s: &str) -> Result<Field, String> {
    s.parse()
}

fn parse_axis(s: &str) -> Result<Axis, String> {
    s.parse()
}

fn parse_slice(s: &str) -> Result<(Axis, f64), String> {
    let bad = || format!("bad slice {s:?} (expected AXIS=VALUE in metres, e.g. y=0.22)");
    let (axis, at) = s.split_once('=').ok_or_else(bad)?;
    let at: f64 = at.trim().parse().map_err(|_| bad())?;
    if !at.is_finite() {
        return Err(bad());
    }
    Ok((axis.parse()?, at))
}

fn parse_range(s: &str) -> Result<(f64, f64), String> {
    let bad = || format!("bad range {s:?} (expected LO,HI, e.g. -5000,20000)");
    let (lo, hi) = s.split_once(',').ok_or_else(bad)?;
    let lo: f64 = lo.trim().parse().map_err(|_| bad())?;
    let hi: f64 = hi.trim().parse().map_err(|_| bad())?;
    if !(lo.is_finite() && hi.is_finite() && hi > lo) {
        return Err(format!("bad range {s:?}: HI must exceed LO"));
    }
    Ok((lo, hi))
}

fn parse_view(s: &str) -> Result<(DVec2, DVec2), String> {
    let bad = || format!("bad view {s:?} (expected X0,Y0,X1,Y1 in metres, e.g. 0.5,0.8,1.5,1.4)");
    let v: Vec<f64> = s
        .split(',')
        .map(|x| x.trim().parse::<f64>().map_err(|_| bad()))
        .collect::<Result<_, _>>()?;
    match v[..] {
        [x0, y0, x1, y1] if [x0, y0, x1, y1].iter().all(|x| x.is_finite()) => {
            if x1 > x0 && y1 > y0 {
                Ok((DVec2::new(x0, y0), DVec2::new(x1, y1)))
            } else {
                Err(format!(
                    "bad view {s:?}: X1 must exceed X0 and Y1 exceed Y0"
                ))
            }
        }
        _ => Err(bad()),
    }
}

/// The exit code of a picture error: 2 for bad input, 1 otherwise.
pub fn exit_code(e: &PictureError) -> ExitCode {
    ExitCode::from(if e.is_bad_input() {
        EXIT_BAD_INPUT
    } else {
        EXIT_FAILED
    })
}

/// Runs `airwater render`.
pub fn main(args: RenderArgs) -> ExitCode {
    if !(args.fps > 0.0 && args.fps <= 100.0) {
        eprintln!("error: --fps must be above 0 and at most 100");
        return ExitCode::from(EXIT_BAD_INPUT);
    }
    if args.frames == 0 || args.max_frames == 0 {
        eprintln!("error: --frames and --max-frames must be at least 1");
        return ExitCode::from(EXIT_BAD_INPUT);
    }
    if let Some(t) = args.times.iter().find(|t| !t.is_finite()) {
        eprintln!("error: --times: {t} is not a time");
        return ExitCode::from(EXIT_BAD_INPUT);
    }
    match render(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            exit_code(&e)
        }
    }
}

fn render(args: &RenderArgs) -> Result<(), PictureError> {
    let started = Instant::now();
    let run = RunDir::open(&args.dir)?;
    if run.snapshots.is_empty() {
        return Err(PictureError::missing(
            &run.times_path(),
            "no snapshots to draw (is this a run's output directory? a run with \
             output.snapshots = \"none\" has none)",
        ));
    }
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| args.dir.join("pictures"));
    let width = if args.animate { 640 } else { 1200 };
    let picture = PictureOptions {
        field: args.field,
        size: args.size.unwrap_or(Size::Width(width)),
        range: args.range,
        view: args.view,
        section: match (args.slice, args.along) {
            (Some((axis, at)), _) => Section::Slice { axis, at },
            (None, Some(axis)) => Section::Along(axis),
            (None, None) => Section::Default,
        },
    };
    if args.animate {
        std::fs::create_dir_all(&out)
            .map_err(|e| airwater_io::IoError::new("create directory", &out, e))?;
        let path = out.join(format!("{}.gif", args.field));
        let report = write_animation(
            &run,
            &AnimationOptions {
                picture,
                fps: args.fps,
                max_frames: args.max_frames,
            },
            &path,
        )?;
        if !args.quiet {
            eprintln!(
                "airwater: wrote {} ({} frames of {}x{}, {:.2} s apart, {:.1} MB) in {:.1} s",
                path.display(),
                report.frames,
                report.width,
                report.height,
                report.frame_delay,
                report.bytes as f64 / 1e6,
                started.elapsed().as_secs_f64()
            );
        }
        return Ok(());
    }
    let frames = select_frames(&run.snapshots, &args.times, args.frames)
        .map_err(|what| PictureError::missing(&run.times_path(), what))?;
    let written = write_pictures(&run, &picture, &frames, &out)?;
    if !args.quiet {
        eprintln!(
            "airwater: wrote {} picture(s) in {:.1} s to {}:",
            written.len(),
            started.elapsed().as_secs_f64(),
            out.display()
        );
        for p in &written {
            eprintln!("  {}", p.display());
        }
    }
    Ok(())
}

/// The pictures and plots at the end of `run` as an output of the run ([`after_run`]); none after
/// an output error (the directory is in trouble).
pub struct Pictures {
    dir: PathBuf,
    quiet: bool,
}

impl Pictures {
    /// The pictures of the run in `dir`; `quiet`: no line naming them.
    pub fn new(dir: &Path, quiet: bool) -> Self {
        Self {
            dir: dir.to_path_buf(),
            quiet,
        }
    }
}

impl<V: Vector> Output<V> for Pictures {
    fn name(&self) -> &'static str {
        "pictures"
    }

    fn schedule(&self) -> Schedule {
        Schedule::End
    }

    /// Draws after a completed or failed run (not after an output error, nor after a signal,
    /// which asked the run to stop); a signal while drawing exits at once.
    fn finish(&mut self, _: &Simulation<V>, ending: &Ending<'_>) -> Result<(), IoError> {
        if matches!(ending.end, End::Completed | End::Failed(_)) {
            crate::signals::exit_at_once();
            if !self.quiet {
                eprintln!("airwater: drawing the pictures and plots …");
            }
            after_run(&self.dir, self.quiet);
        }
        Ok(())
    }
}

/// At the end of `run`: the picture of the last snapshot (`DIR/pictures/fluid_NNNNNN.png`) and the
/// plots of the series (`DIR/plots/`). A failure is a warning: the run's outcome stands.
pub fn after_run(dir: &Path, quiet: bool) {
    let started = Instant::now();
    let mut made = Vec::new();
    let result = (|| -> Result<(), PictureError> {
        let run = RunDir::open(dir)?;
        if let Some(last) = run.snapshots.len().checked_sub(1) {
            made.extend(write_pictures(
                &run,
                &PictureOptions::default(),
                &[last],
                &dir.join("pictures"),
            )?);
        }
        made.extend(write_run_plots(dir, &dir.join("plots"))?);
        Ok(())
    })();
    if let Err(e) = result {
        eprintln!("warning: pictures and plots not all made: {e}");
    }
    if !quiet && !made.is_empty() {
        let names: Vec<String> = made
            .iter()
            .map(|p| {
                p.strip_prefix(dir)
                    .unwrap_or(p)
                    .to_string_lossy()
                    .into_owned()
            })
            .collect();
        eprintln!(
            "airwater: pictures and plots in {:.1} s: {} (in {}; `airwater render`/`plot` for more)",
            started.elapsed().as_secs_f64(),
            names.join(", "),
            dir.display()
        );
    }
}
