//! Tests of the pictures: layout, scaling, ticks, discs and whole pictures of small runs.

use super::annotate::{format_length, nice_below};
use super::raster::disc;
use super::scale::{nice_ticks, tick_decimals};
use super::*;
use crate::colour::body_colour;
use crate::snapshot_read::Kind;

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
        domain: Some((glam::DVec3::ZERO, glam::DVec3::new(1.0, 1.0, 0.0))),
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
                snap.pos[i].x, snap.pos[i].y, snap.vel[i].x, snap.vel[i].y, snap.rho[i], snap.p[i]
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
            ..PictureOptions::default()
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
