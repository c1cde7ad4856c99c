//! Pictures, animations and plots of a run: `run` draws the last snapshot and the plots;
//! `render` writes PNGs of the asked size with water where water particles are and background
//! where there is nothing; `render --animate` writes a GIF of more than one frame; `plot` writes
//! decodable PNGs; a 3D run is drawn as a slice or a view; a missing directory exits 2. And the speed: drawing a snapshot of 100,000
//! particles takes well under a second.

use airwater_io::colour::{BACKGROUND, Rgb, WATER};
use airwater_io::projection::{Axis, Projection, Section};
use airwater_io::render::{Layout, PictureOptions, Renderer, Size, write_pictures};
use airwater_io::run_dir::RunDir;
use airwater_io::snapshot_read::{Kind, Snapshot, SnapshotReader};
use std::path::{Path, PathBuf};
use std::process::Output;
use std::time::Instant;

mod common;

use common::{airwater, ok, run_quiet, scratch, set_args};

/// Decodes a PNG: (width, height, RGB bytes).
fn decode_png(path: &Path) -> (u32, u32, Vec<u8>) {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb, "{}", path.display());
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

fn pixel(rgb: &[u8], width: u32, (x, y): (f64, f64)) -> Rgb {
    let i = 3 * (y as usize * width as usize + x as usize);
    Rgb(rgb[i], rgb[i + 1], rgb[i + 2])
}

/// The fluid particle of `snap` nearest to `centre` on the picture's axes.
fn nearest_fluid(snap: &Snapshot, centre: glam::DVec2) -> usize {
    (0..snap.len())
        .filter(|&i| snap.kind[i] == Kind::Fluid)
        .min_by(|&a, &b| {
            (snap.pos[a] - centre)
                .length()
                .total_cmp(&(snap.pos[b] - centre).length())
        })
        .expect("a fluid particle")
}

/// `render DIR` with the further arguments `args`.
fn render(dir: &Path, args: &[&str]) -> Output {
    airwater()
        .arg("render")
        .arg(dir)
        .args(args)
        .output()
        .unwrap()
}

/// A short `still-tank-water` run (water only, free surface at 0.6 m in a 1 m box).
fn small_run(name: &str) -> PathBuf {
    let dir = scratch(name);
    let sets = set_args(&[
        "run.settle_time=0",
        "run.end_time=0.02",
        "run.output_interval=0.005",
        "resolution.dx=0.05",
    ]);
    ok(&run_quiet("still-tank-water", &dir, &sets));
    dir
}

#[test]
fn run_draws_the_last_snapshot_and_the_plots() {
    let dir = small_run("run");
    let run = RunDir::open(&dir).unwrap();
    let last = run.snapshots.last().unwrap().index;
    let picture = dir.join(format!("pictures/fluid_{last:06}.png"));
    let (w, h, _) = decode_png(&picture);
    assert_eq!(w, 1200);
    assert!(h > 500, "height {h} follows the square domain");
    for plot in ["probes.png", "diagnostics.png"] {
        let (w, h, _) = decode_png(&dir.join("plots").join(plot));
        assert!(w >= 800 && h >= 300, "{plot}: {w} x {h}");
    }
    // --no-pictures makes none.
    let quiet = scratch("no-pictures");
    let mut args = set_args(&[
        "run.settle_time=0",
        "run.end_time=1e-4",
        "resolution.dx=0.05",
    ]);
    args.push("--no-pictures".into());
    ok(&run_quiet("still-tank-water", &quiet, &args));
    assert!(!quiet.join("pictures").exists() && !quiet.join("plots").exists());
    let _ = std::fs::remove_dir_all(&quiet);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn render_writes_pictures_of_the_asked_size_with_water_where_water_is() {
    let dir = small_run("render");
    ok(&render(&dir, &["--size", "640x480", "--quiet"]));
    let run = RunDir::open(&dir).unwrap();
    assert_eq!(run.snapshots.len(), 5);
    // Four pictures spread over five snapshots: 0, 1, 3, 4 (first and last included).
    let names: Vec<String> = [0, 1, 3, 4]
        .iter()
        .map(|i| format!("fluid_{i:06}.png"))
        .collect();
    let mut found: Vec<String> = std::fs::read_dir(dir.join("pictures"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".png"))
        .collect();
    found.sort();
    assert_eq!(found, names);

    // The same layout as the command's, to find the pixel of a particle.
    let options = PictureOptions {
        size: Size::Exact(640, 480),
        ..PictureOptions::default()
    };
    let mut reader = SnapshotReader::new();
    let mut snap = Snapshot::default();
    let renderer =
        Renderer::prepare(&run, &options, &[0, 1, 3, 4], &mut reader, &mut snap).unwrap();
    let layout: &Layout = renderer.layout();
    let entry = &run.snapshots[4];
    reader.read(&entry.path, entry.time, &mut snap).unwrap();
    let (w, h, rgb) = decode_png(&dir.join("pictures/fluid_000004.png"));
    assert_eq!((w, h), (640, 480));
    // A water particle in the middle of the tank, whose neighbours are all water.
    let i = nearest_fluid(&snap, glam::DVec2::new(0.5, 0.3));
    assert_eq!(snap.fluid_names[snap.fluid[i] as usize], "water");
    assert_eq!(pixel(&rgb, w, layout.to_pixel(snap.pos[i])), WATER);
    // Above the free surface (0.6 m) and below the lid: nothing.
    let empty = glam::DVec2::new(0.5, 0.82);
    assert!(snap.pos.iter().all(|p| (*p - empty).length() > 0.1));
    assert_eq!(pixel(&rgb, w, layout.to_pixel(empty)), BACKGROUND);

    // A field picture at chosen times.
    ok(&render(
        &dir,
        &[
            "--field", "pressure", "--times", "0,0.01", "--size", "320x240", "--quiet",
        ],
    ));
    for i in [0, 2] {
        let (w, h, _) = decode_png(&dir.join(format!("pictures/pressure_{i:06}.png")));
        assert_eq!((w, h), (320, 240));
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn animation_and_plots_decode() {
    let dir = small_run("animate");
    ok(&render(
        &dir,
        &["--animate", "--field", "speed", "--fps", "20", "--quiet"],
    ));
    let file = std::fs::File::open(dir.join("pictures/speed.gif")).unwrap();
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options.read_info(file).unwrap();
    assert_eq!(decoder.width(), 640);
    let mut frames = 0;
    while let Some(frame) = decoder.read_next_frame().unwrap() {
        assert_eq!(frame.delay, 5, "20 frames per second");
        frames += 1;
    }
    assert_eq!(frames, 5, "one frame per snapshot");

    std::fs::remove_dir_all(dir.join("plots")).unwrap();
    let out = airwater()
        .arg("plot")
        .arg(&dir)
        .arg("--quiet")
        .output()
        .unwrap();
    ok(&out);
    for plot in ["probes.png", "diagnostics.png"] {
        let (w, h, _) = decode_png(&dir.join("plots").join(plot));
        assert!(w > 0 && h > 0);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn missing_or_empty_directories_exit_2() {
    let missing = std::env::temp_dir().join("airwater-pictures-no-such-dir");
    for command in ["render", "plot"] {
        let out = airwater().arg(command).arg(&missing).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{command}: {err}");
        assert!(
            err.contains("airwater-pictures-no-such-dir"),
            "{command}: {err}"
        );
        assert!(!err.contains("panicked"), "{err}");
    }
    let empty = scratch("empty");
    let out = render(&empty, &[]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("times.csv"), "{err}");
    // A broken snapshot names its file.
    std::fs::create_dir_all(empty.join("particles")).unwrap();
    std::fs::write(
        empty.join("particles/times.csv"),
        "index,time,file\n0,0,particles_000000.vtu\n",
    )
    .unwrap();
    std::fs::write(
        empty.join("particles/particles_000000.vtu"),
        "<VTKFile type=\"UnstructuredGrid\"><Piece NumberOfPoints=\"3\">",
    )
    .unwrap();
    let out = render(&empty, &[]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("particles_000000.vtu") && err.contains("Points"),
        "{err}"
    );
    let out = render(&empty, &["--size", "big"]);
    assert_eq!(out.status.code(), Some(2));
    let _ = std::fs::remove_dir_all(&empty);
}

/// A 3D run is drawn as a slice: exactly the particles within dx of the plane, water where water
/// is; a view along an axis and the run's own picture are written; a slice of a 2D run, or outside
/// the domain, exits 2 naming why.
#[test]
fn a_3d_run_is_drawn_as_a_slice_or_a_view() {
    let dir = scratch("render-3d");
    let sets = set_args(&[
        "run.settle_time=0",
        "run.end_time=0.004",
        "run.output_interval=0.002",
        "resolution.dx=0.04",
        "resolution.relax=none",
    ]);
    ok(&run_quiet("still-tank-3d", &dir, &sets));
    assert!(dir.join("pictures/fluid_000002.png").is_file());
    ok(&render(
        &dir,
        &["--slice", "y=0.15", "--size", "400x480", "--quiet"],
    ));
    let run = RunDir::open(&dir).unwrap();
    assert_eq!(run.dimension, 3);
    let slice = PictureOptions {
        size: Size::Exact(400, 480),
        section: Section::Slice {
            axis: Axis::Y,
            at: 0.15,
        },
        ..PictureOptions::default()
    };
    let (mut reader, mut snap) = (SnapshotReader::new(), Snapshot::default());
    let renderer = Renderer::prepare(&run, &slice, &[2], &mut reader, &mut snap).unwrap();
    let entry = &run.snapshots[2];
    reader.read(&entry.path, entry.time, &mut snap).unwrap();
    // The same snapshot seen along x: its picture's first axis is y.
    let mut all = Snapshot::default();
    reader.projection = Projection::Along(Axis::X);
    reader.read(&entry.path, entry.time, &mut all).unwrap();
    let near = |s: &Snapshot, i: usize| (s.pos[i].x - 0.15).abs() <= 0.04;
    let fluid = |s: &Snapshot, i: usize| s.kind[i] == Kind::Fluid;
    let in_slab = (0..all.len())
        .filter(|&i| fluid(&all, i) && near(&all, i))
        .count();
    let sliced = (0..snap.len()).filter(|&i| fluid(&snap, i)).count();
    assert!(in_slab > 0 && sliced == in_slab, "{sliced} vs {in_slab}");
    let (w, _, rgb) = decode_png(&dir.join("pictures/fluid_000002.png"));
    let i = nearest_fluid(&snap, glam::DVec2::new(0.15, 0.1));
    assert_eq!(snap.fluid_names[snap.fluid[i] as usize], "water");
    assert_eq!(
        pixel(&rgb, w, renderer.layout().to_pixel(snap.pos[i])),
        WATER
    );
    ok(&render(
        &dir,
        &[
            "--along",
            "z",
            "--out",
            dir.join("top").to_str().unwrap(),
            "--quiet",
        ],
    ));
    assert!(dir.join("top/fluid_000002.png").is_file());
    let refused = |dir: &Path, args: &[&str], why: &str| {
        let out = render(dir, args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.contains(why) && !err.contains("panicked"), "{err}");
    };
    refused(&dir, &["--slice", "z=2"], "outside the domain");
    refused(&dir, &["--slice", "w=0.1"], "expected x, y or z");
    let flat = small_run("render-3d-flat");
    refused(&flat, &["--along", "y"], "2D run");
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&flat);
}

/// One 100,000-particle snapshot (the dam break at dx = 4.5 mm: 98,568 fluid and 9,363 wall
/// particles), listed `frames` times in `times.csv`.
fn big_run(name: &str, frames: usize) -> PathBuf {
    let dir = scratch(name);
    let mut args = set_args(&[
        "resolution.dx=0.0045",
        "run.settle_time=0",
        "run.end_time=1e-6",
        "run.output_interval=1",
    ]);
    args.push("--no-pictures".into());
    ok(&run_quiet("dam-break", &dir, &args));
    let mut times = String::from("index,time,file\n");
    for i in 0..frames {
        times.push_str(&format!("{i},{},particles_000000.vtu\n", i as f64 * 0.01));
    }
    std::fs::write(dir.join("particles/times.csv"), times).unwrap();
    dir
}

fn time_pictures(dir: &Path, frames: usize) -> f64 {
    let run = RunDir::open(dir).unwrap();
    assert_eq!(run.snapshots.len(), frames);
    let all: Vec<usize> = (0..frames).collect();
    let started = Instant::now();
    let written = write_pictures(
        &run,
        &PictureOptions::default(),
        &all,
        &dir.join("pictures"),
    )
    .unwrap();
    let seconds = started.elapsed().as_secs_f64();
    assert_eq!(written.len(), frames);
    let (w, _, _) = decode_png(&written[0]);
    assert_eq!(w, 1200);
    seconds / frames as f64
}

#[test]
fn a_100k_particle_picture_takes_well_under_a_second() {
    let dir = big_run("big", 5);
    let per_frame = time_pictures(&dir, 5);
    eprintln!(
        "1200-px picture of 107,931 particles: {:.0} ms a frame",
        1e3 * per_frame
    );
    assert!(per_frame < 1.0, "{per_frame} s a frame");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The measurement of the issue: 100 snapshots of 100,000 particles, read, drawn and written one at
/// a time, with the stages timed apart. `cargo test --release -p airwater --test pictures -- --ignored --nocapture`
#[test]
#[ignore = "a measurement: 100 pictures of 100,000 particles (1.4 GB read)"]
fn measure_100_pictures_of_100k_particles() {
    let dir = big_run("measure", 100);
    let run = RunDir::open(&dir).unwrap();
    let entry = run.snapshots[0].clone();
    let mut reader = SnapshotReader::new();
    let mut snap = Snapshot::default();
    let n = 20;
    let started = Instant::now();
    for _ in 0..n {
        reader.read(&entry.path, entry.time, &mut snap).unwrap();
    }
    let read = started.elapsed().as_secs_f64() / n as f64;
    let renderer = Renderer::prepare(
        &run,
        &PictureOptions::default(),
        &[0],
        &mut reader,
        &mut snap,
    )
    .unwrap();
    let mut img = airwater_io::image::Image::new(1, 1, BACKGROUND);
    let started = Instant::now();
    for _ in 0..n {
        renderer.draw(&snap, &mut img);
    }
    let draw = started.elapsed().as_secs_f64() / n as f64;
    let started = Instant::now();
    let mut bytes = 0;
    for _ in 0..n {
        let mut png = Vec::new();
        img.encode_png(&mut png).unwrap();
        bytes = png.len();
    }
    let encode = started.elapsed().as_secs_f64() / n as f64;
    let whole = time_pictures(&dir, 100);
    eprintln!(
        "{} particles, {}x{} px: read {:.1} ms, draw {:.1} ms, PNG {:.1} ms ({} kB); \
         100 pictures: {:.1} ms a frame, {:.2} s in all",
        snap.len(),
        img.width,
        img.height,
        1e3 * read,
        1e3 * draw,
        1e3 * encode,
        bytes / 1000,
        1e3 * whole,
        100.0 * whole
    );
    let started = Instant::now();
    ok(&render(&dir, &["--animate", "--quiet"]));
    eprintln!(
        "animation of 100 frames (640 px): {:.2} s",
        started.elapsed().as_secs_f64()
    );
    let _ = std::fs::remove_dir_all(&dir);
}
