//! End-to-end tests of the outputs on a tiny simulation: a 5×5 block of water, two air particles,
//! two wall particles and one body particle in a 1 m × 1 m box.

use airwater_core::math::P_ATM;
use airwater_core::particles::{BoundaryParticles, FluidParticles};
use airwater_core::{Diagnostics, Settings, Simulation, Vec2, sample};
use airwater_io::*;
use std::fs;
use std::path::{Path, PathBuf};
use vtkio::model::{Attribute, DataSet, IOBuffer, Piece, VertexNumbers};

const NF: usize = 27;
const NB: usize = 3;

/// A fresh, empty directory under the system's temporary directory.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("airwater-io-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

/// A scratch directory `name` and the tiny simulation.
fn tiny_sim_in(name: &str) -> (PathBuf, Simulation) {
    (scratch(name), tiny_sim())
}

fn tiny_sim() -> Simulation {
    let dx = 0.1;
    let water = sample::water(20.0, P_ATM, 400.0, 400.0);
    let air = sample::air(P_ATM, P_ATM);
    let mut fp = FluidParticles::default();
    for j in 0..5 {
        for i in 0..5 {
            let x = Vec2::new(0.3 + dx * i as f64, 0.2 + dx * j as f64);
            fp.push(
                x,
                Vec2::new(0.01 * i as f64, -0.02 * j as f64),
                1000.0 + j as f64,
                1000.0 * dx * dx,
                0,
            );
        }
    }
    fp.push(Vec2::new(0.45, 0.85), Vec2::ZERO, 1.2, 1.2 * dx * dx, 1);
    fp.push(Vec2::new(0.55, 0.85), Vec2::ZERO, 1.2, 1.2 * dx * dx, 1);
    let mut bp = BoundaryParticles::default();
    bp.push_wall(Vec2::new(0.05, 0.05), Vec2::Y, true);
    bp.push_wall(Vec2::new(0.95, 0.05), Vec2::Y, true);
    // A body particle (owner 0), as the body code will add them.
    bp.push_body(0, Vec2::new(0.9, 0.9), Vec2::ZERO, Vec2::ZERO, false);
    bp.vel[2] = Vec2::new(0.5, -0.25);
    let params = sample::params(dx);
    let settings = Settings {
        h_over_dx: 1.3,
        cfl: 0.2,
        ..sample::settings(dx, Vec2::ZERO, Vec2::ONE)
    };
    let mut sim = Simulation::new(vec![water, air], fp, bp, params, settings).unwrap();
    sim.step().unwrap();
    sim.step().unwrap();
    sim
}

fn point_array<'a>(
    piece: &'a vtkio::model::UnstructuredGridPiece,
    name: &str,
) -> (&'a IOBuffer, u32) {
    for a in &piece.data.point {
        if let Attribute::DataArray(d) = a
            && d.name == name
        {
            return (&d.data, d.elem.num_comp());
        }
    }
    panic!("no point array {name:?}");
}

/// The point array `name` of `piece`, of `comps` components per point.
fn array<'a>(
    piece: &'a vtkio::model::UnstructuredGridPiece,
    name: &str,
    comps: u32,
) -> &'a IOBuffer {
    let (buf, c) = point_array(piece, name);
    assert_eq!(c, comps, "{name} components");
    assert_eq!(
        buf.len(),
        piece.num_points() * comps as usize,
        "{name} values"
    );
    buf
}

/// The `Float64` point array `name` of `piece`, of `comps` components per point.
fn f64_array<'a>(
    piece: &'a vtkio::model::UnstructuredGridPiece,
    name: &str,
    comps: u32,
) -> &'a [f64] {
    match array(piece, name, comps) {
        IOBuffer::F64(v) => v,
        _ => panic!("{name} not f64"),
    }
}

/// The `Int32` point array `name` of `piece`, one value per point.
fn i32_array<'a>(piece: &'a vtkio::model::UnstructuredGridPiece, name: &str) -> &'a [i32] {
    match array(piece, name, 1) {
        IOBuffer::I32(v) => v,
        _ => panic!("{name} not i32"),
    }
}

#[test]
fn vtu_reads_back_with_vtkio() {
    let (dir, sim) = tiny_sim_in("vtu");
    assert_eq!(sim.len(), NF);
    let path = dir.join("snap.vtu");
    write_vtu(&path, &sim).unwrap();
    // No temporary file is left behind.
    assert_eq!(fs::read_dir(&dir).unwrap().count(), 1);
    let text = fs::read_to_string(&path).unwrap();
    assert!(text.contains("water, air"), "fluid names in the comment");
    assert!(text.contains("Name=\"TimeValue\""));

    let vtk = vtkio::Vtk::import(&path).unwrap();
    let DataSet::UnstructuredGrid { pieces, .. } = vtk.data else {
        panic!("not an unstructured grid")
    };
    assert_eq!(pieces.len(), 1);
    let Piece::Inline(piece) = &pieces[0] else {
        panic!("piece not inline")
    };
    let n = NF + NB;
    assert_eq!(piece.num_points(), n);
    assert_eq!(piece.cells.types.len(), n);
    assert!(
        piece
            .cells
            .types
            .iter()
            .all(|t| *t == vtkio::model::CellType::Vertex)
    );
    match &piece.cells.cell_verts {
        VertexNumbers::XML {
            connectivity,
            offsets,
        } => {
            assert_eq!(connectivity, &(0..n as u64).collect::<Vec<_>>());
            assert_eq!(offsets, &(1..=n as u64).collect::<Vec<_>>());
        }
        other => panic!("unexpected cells {other:?}"),
    }
    let IOBuffer::F64(points) = &piece.points else {
        panic!("points not f64")
    };

    let order = sim.id_order();
    let fp = &sim.particles;
    // Fluid points in id order, then boundary points, z = 0.
    for (j, &i) in order.iter().enumerate() {
        let x = fp.pos[i as usize];
        assert_eq!(&points[3 * j..3 * j + 3], &[x.x, x.y, 0.0]);
    }
    assert_eq!(&points[3 * NF..3 * NF + 3], &[0.05, 0.05, 0.0]);
    assert_eq!(&points[3 * (n - 1)..], &[0.9, 0.9, 0.0]);

    let (vel, rho, p, mass) = (
        f64_array(piece, "velocity", 3),
        f64_array(piece, "density", 1),
        f64_array(piece, "pressure", 1),
        f64_array(piece, "mass", 1),
    );
    let (fluid, kind, body, id) = (
        i32_array(piece, "fluid"),
        i32_array(piece, "kind"),
        i32_array(piece, "body"),
        i32_array(piece, "id"),
    );

    for (j, &i) in order.iter().enumerate() {
        let i = i as usize;
        assert_eq!(&vel[3 * j..3 * j + 3], &[fp.vel[i].x, fp.vel[i].y, 0.0]);
        assert_eq!(rho[j], fp.rho[i]);
        assert_eq!(p[j], sim.gauge_pressure(i));
        assert_eq!(mass[j], fp.mass[i]);
        assert_eq!(fluid[j], fp.fluid[i] as i32);
    }
    let expected_ids: Vec<i32> = (0..NF as i32).chain(0..NB as i32).collect();
    assert_eq!(id, &expected_ids);
    assert_eq!(&fluid[NF - 2..], &[1, 1, -1, -1, -1]);
    assert_eq!(&kind[NF - 1..], &[0, 1, 1, 2]);
    assert_eq!(&body[NF - 1..], &[-1, -1, -1, 0]);
    assert_eq!(&rho[NF..], &[1000.0; NB]);
    assert_eq!(&p[NF..], &[0.0; NB]);
    assert_eq!(&vel[3 * (n - 1)..], &[0.5, -0.25, 0.0]);
    // The particles did move: the gauge pressure of the water is not all zero.
    assert!(p[..NF].iter().any(|&v| v != 0.0));
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn csv_snapshot_header_and_rows() {
    let (dir, sim) = tiny_sim_in("csv");
    let path = dir.join("snap.csv");
    write_csv_snapshot(&path, &sim).unwrap();
    let text = fs::read_to_string(&path).unwrap();
    assert_eq!(text.lines().next().unwrap(), "x,y,vx,vy,rho,p,fluid");
    // Read back by column name.
    let mut snap = snapshot_read::Snapshot::default();
    snapshot_read::SnapshotReader::new()
        .read(&path, 0.0, &mut snap)
        .unwrap();
    assert_eq!(snap.len(), NF);
    let order = sim.id_order();
    for j in 0..NF {
        let i = order[j] as usize;
        assert_eq!(snap.pos[j], sim.particles.pos[i]);
        assert_eq!(snap.vel[j].y, sim.particles.vel[i].y);
        assert_eq!(snap.rho[j], sim.particles.rho[i]);
        assert_eq!(snap.p[j], sim.gauge_pressure(i));
    }
    let fluid = |j: usize| snap.fluid_names[snap.fluid[j] as usize].as_str();
    assert_eq!((fluid(0), fluid(NF - 1)), ("water", "air"));
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn snapshot_writer_vtu_times_and_pvd() {
    let dir = scratch("snapshots");
    let mut sim = tiny_sim();
    let mut w = SnapshotWriter::new(&dir, SnapshotFormat::Vtu).unwrap();
    let first = w.write(&sim).unwrap().unwrap();
    let t0 = sim.time;
    sim.step().unwrap();
    let second = w.write(&sim).unwrap().unwrap();
    assert_eq!(first, dir.join("particles/particles_000000.vtu"));
    assert_eq!(second, dir.join("particles/particles_000001.vtu"));
    assert_eq!(w.count(), 2);
    assert!(vtkio::Vtk::import(&second).is_ok());

    let times = fs::read_to_string(dir.join("particles/times.csv")).unwrap();
    let lines: Vec<&str> = times.lines().collect();
    assert_eq!(lines[0], "index,time,file");
    assert_eq!(lines[1], format!("0,{t0},particles_000000.vtu"));
    assert_eq!(lines[2], format!("1,{},particles_000001.vtu", sim.time));
    assert_eq!(lines.len(), 3);

    let pvd = fs::read_to_string(dir.join("particles.pvd")).unwrap();
    assert!(pvd.contains("type=\"Collection\""));
    assert!(pvd.contains(&format!(
        "timestep=\"{t0}\" group=\"\" part=\"0\" file=\"particles/particles_000000.vtu\""
    )));
    assert!(pvd.contains(&format!(
        "timestep=\"{}\" group=\"\" part=\"0\" file=\"particles/particles_000001.vtu\"",
        sim.time
    )));
    assert_eq!(pvd.matches("<DataSet ").count(), 2);
    // Only the two snapshots and times.csv: no temporary files.
    assert_eq!(fs::read_dir(dir.join("particles")).unwrap().count(), 3);
    assert_eq!(fs::read_dir(&dir).unwrap().count(), 2);
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn snapshot_writer_csv_and_none() {
    let (dir, sim) = tiny_sim_in("snapshots-csv");
    let mut w = SnapshotWriter::new(&dir, SnapshotFormat::Csv).unwrap();
    assert_eq!(
        w.write(&sim).unwrap().unwrap(),
        dir.join("particles/particles_000000.csv")
    );
    assert!(!dir.join("particles.pvd").exists());
    let times = fs::read_to_string(dir.join("particles/times.csv")).unwrap();
    assert_eq!(
        times,
        format!("index,time,file\n0,{},particles_000000.csv\n", sim.time)
    );

    let none_dir = dir.join("none");
    let mut w = SnapshotWriter::new(&none_dir, SnapshotFormat::None).unwrap();
    assert_eq!(w.write(&sim).unwrap(), None);
    assert!(!none_dir.exists());
    assert_eq!(
        "VTU".parse::<SnapshotFormat>().unwrap(),
        SnapshotFormat::Vtu
    );
    assert!("xml".parse::<SnapshotFormat>().is_err());
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn pvd_content() {
    let dir = scratch("pvd");
    let path = dir.join("c.pvd");
    write_pvd(
        &path,
        &[(0.0, "a/x_0.vtu".into()), (0.25, "a/x&1.vtu".into())],
    )
    .unwrap();
    let text = fs::read_to_string(&path).unwrap();
    let expected = "<?xml version=\"1.0\"?>\n\
        <VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n    \
        <DataSet timestep=\"0\" group=\"\" part=\"0\" file=\"a/x_0.vtu\"/>\n    \
        <DataSet timestep=\"0.25\" group=\"\" part=\"0\" file=\"a/x&amp;1.vtu\"/>\n  </Collection>\n</VTKFile>\n";
    assert_eq!(text, expected);
    // Rewritten whole.
    write_pvd(&path, &[]).unwrap();
    assert!(!fs::read_to_string(&path).unwrap().contains("DataSet"));
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn diagnostics_round_trip() {
    let (dir, sim) = tiny_sim_in("diagnostics");
    let d = Diagnostics::of(&sim);
    let mut w = DiagnosticsWriter::new(&dir, sim.fluids.iter().map(|f| &f.name)).unwrap();
    w.row(&d).unwrap();
    // Flushed: readable while the writer is still open.
    let text = fs::read_to_string(dir.join("diagnostics.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "time,step,dt,kinetic_energy,potential_energy,internal_energy,max_speed,momentum_x,momentum_y,\
         angular_momentum,crossings,mass_water,rho_min_water,rho_max_water,count_water,\
         mass_air,rho_min_air,rho_max_air,count_air,peak_speed"
    );
    assert!(lines.next().is_some() && lines.next().is_none());
    let back = read_diagnostics(&dir).unwrap();
    assert_eq!(back.fluids, ["water", "air"]);
    let f = &d.fluids;
    let fluid = |k: usize| FluidColumns {
        mass: f[k].mass,
        rho_min: f[k].rho_min,
        rho_max: f[k].rho_max,
        count: f[k].count as u64,
    };
    let expected = DiagnosticsRow {
        time: d.time,
        step: d.step,
        dt: d.dt,
        kinetic_energy: d.kinetic_energy,
        potential_energy: d.potential_energy,
        internal_energy: d.internal_energy,
        max_speed: d.max_speed,
        momentum_x: d.momentum.x,
        momentum_y: d.momentum.y,
        angular_momentum: d.angular_momentum,
        crossings: d.crossings,
        peak_speed: Some(d.peak_speed),
        fluids: vec![fluid(0), fluid(1)],
    };
    assert_eq!(back.rows, [expected]);
    assert_eq!(back.rows[0].step, 2);
    assert_eq!(back.rows[0].fluids[0].count, 25);
    assert!(d.kinetic_energy > 0.0);

    // A row for another number of fluids is refused, naming the file.
    let mut short = d.clone();
    short.fluids.pop();
    let e = w.row(&short).unwrap_err();
    assert!(e.to_string().contains("diagnostics.csv"), "{e}");
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn probes_and_bodies() {
    let dir = scratch("series");
    let mut p = ProbesWriter::new(&dir, ["p1", "wall,left"]).unwrap();
    p.row(0.5, &[Some(12.25), None]).unwrap();
    p.row(1.0, &[None, Some(-3.0)]).unwrap();
    assert!(p.row(1.5, &[None]).is_err());
    let text = fs::read_to_string(dir.join("probes.csv")).unwrap();
    assert_eq!(text, "time,p1,\"wall,left\"\n0.5,12.25,\n1,,-3\n");
    let probes = read_probes(&dir).unwrap();
    assert_eq!(probes.time, [0.5, 1.0]);
    assert_eq!(probes.of("wall,left"), Some(&[None, Some(-3.0)][..]));

    let mut b = BodiesWriter::new(&dir).unwrap();
    let v = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.0 / 3.0];
    b.row(0.25, "box", &v).unwrap();
    let text = fs::read_to_string(dir.join("bodies.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "time,body,x,y,theta,vx,vy,omega,ax,ay,fx,fy,torque"
    );
    assert!(lines.next().is_some() && lines.next().is_none());
    let rows = read_bodies(&dir).unwrap();
    let r = &rows[0];
    assert_eq!((rows.len(), r.time, r.body.as_str()), (1, 0.25, "box"));
    let back = [
        r.x, r.y, r.theta, r.vx, r.vy, r.omega, r.ax, r.ay, r.fx, r.fy, r.torque,
    ];
    assert_eq!(back, v);
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn summary_json() {
    let dir = scratch("summary");
    let mut results = serde_json::Map::new();
    results.insert("max_pressure".into(), serde_json::json!(1234.5));
    let s = Summary {
        case: "dam-break".into(),
        status: Status::Completed,
        reason: None,
        failure: None,
        particles: 27,
        boundary_particles: 3,
        steps: 100,
        simulated_time: 0.5,
        wall_seconds: 2.0,
        particle_steps_per_second: 1350.0,
        results,
    };
    let path = s.write(&dir).unwrap();
    assert_eq!(path, dir.join("summary.json"));
    let text = fs::read_to_string(&path).unwrap();
    assert!(text.contains("\n  \"status\": \"completed\""), "{text}");
    assert!(!text.contains("reason"));
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["results"]["max_pressure"], 1234.5);
    assert_eq!(v["particles"], 27);
    assert_eq!(read_summary(&dir).unwrap(), s);

    let failed = Summary {
        status: Status::Failed,
        reason: Some("a particle left".into()),
        ..s
    };
    failed.write(&dir).unwrap();
    let v: serde_json::Value = serde_json::from_str(&fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(v["status"], "failed");
    assert_eq!(v["reason"], "a particle left");
    assert_eq!(fs::read_dir(&dir).unwrap().count(), 1);
    fs::remove_dir_all(&dir).unwrap();
}

fn assert_names(e: &IoError, path: &Path) {
    let msg = e.to_string();
    assert!(msg.starts_with("cannot "), "{msg}");
    assert!(
        msg.contains(&path.display().to_string()),
        "{msg} does not name {}",
        path.display()
    );
}

#[test]
fn errors_name_the_path() {
    let dir = scratch("errors");
    let missing = dir.join("no/such/dir");
    let sim = tiny_sim();

    let target = missing.join("snap.vtu");
    let e = write_vtu(&target, &sim).unwrap_err();
    assert_names(&e, &target);
    assert_eq!(e.kind(), std::io::ErrorKind::NotFound);
    let target = missing.join("snap.csv");
    assert_names(&write_csv_snapshot(&target, &sim).unwrap_err(), &target);
    let target = missing.join("p.pvd");
    assert_names(&write_pvd(&target, &[]).unwrap_err(), &target);
    assert_names(
        &DiagnosticsWriter::new(&missing, ["water"]).unwrap_err(),
        &missing.join("diagnostics.csv"),
    );
    assert_names(
        &ProbesWriter::new(&missing, ["a"]).unwrap_err(),
        &missing.join("probes.csv"),
    );
    assert_names(
        &BodiesWriter::new(&missing).unwrap_err(),
        &missing.join("bodies.csv"),
    );

    // A directory that cannot be created, even by root: its parent is a file.
    let blocker = dir.join("blocker");
    fs::write(&blocker, "x").unwrap();
    let e = SnapshotWriter::new(&blocker, SnapshotFormat::Vtu).unwrap_err();
    assert_names(&e, &blocker.join("particles"));
    assert!(e.to_string().starts_with("cannot create directory "), "{e}");
    let s = Summary {
        case: "c".into(),
        status: Status::Interrupted,
        reason: None,
        failure: None,
        particles: 0,
        boundary_particles: 0,
        steps: 0,
        simulated_time: 0.0,
        wall_seconds: 0.0,
        particle_steps_per_second: 0.0,
        results: Default::default(),
    };
    assert_names(
        &s.write(&blocker).unwrap_err(),
        &blocker.join("summary.json"),
    );
    fs::remove_dir_all(&dir).unwrap();
}

/// The pictures' reader reads what the writers write — both fluids, the wall and the
/// body particle, velocities, densities, pressures, masses (VTU only) and the time — from VTU and
/// from CSV.
#[test]
fn snapshots_read_back_for_pictures() {
    use airwater_io::snapshot_read::{Kind, Snapshot, SnapshotReader};
    let (dir, sim) = tiny_sim_in("read-back");
    let vtu = dir.join("snap.vtu");
    let csv = dir.join("snap.csv");
    write_vtu(&vtu, &sim).unwrap();
    write_csv_snapshot(&csv, &sim).unwrap();
    let mut reader = SnapshotReader::new();
    let mut snap = Snapshot::default();
    reader.read(&vtu, f64::NAN, &mut snap).unwrap();
    assert_eq!(snap.len(), NF + NB);
    assert_eq!(snap.time, sim.time);
    assert_eq!(snap.fluid_names, vec!["water", "air"]);
    let kinds = |s: &Snapshot, k: Kind| s.kind.iter().filter(|&&x| x == k).count();
    assert_eq!(
        (
            kinds(&snap, Kind::Fluid),
            kinds(&snap, Kind::Wall),
            kinds(&snap, Kind::Body)
        ),
        (NF, 2, 1)
    );
    let body = snap.kind.iter().position(|&k| k == Kind::Body).unwrap();
    assert_eq!(snap.body[body], 0);
    assert_eq!(snap.vel[body], Vec2::new(0.5, -0.25));
    for (n, &i) in sim.id_order().iter().enumerate() {
        let i = i as usize;
        assert_eq!(snap.pos[n], sim.particles.pos[i]);
        assert_eq!(snap.vel[n], sim.particles.vel[i]);
        assert_eq!(snap.rho[n], sim.particles.rho[i]);
        assert_eq!(snap.p[n], sim.gauge_pressure(i));
        assert_eq!(snap.mass[n], sim.particles.mass[i]);
        assert_eq!(snap.fluid[n], i32::from(sim.particles.fluid[i]));
    }
    assert_eq!(snap.mass[body], sim.params.boundary_mass);
    // The same reader, reused, on the CSV snapshot: fluid particles only, the time given, no mass.
    reader.read(&csv, 0.125, &mut snap).unwrap();
    assert_eq!(snap.len(), NF);
    assert!(snap.mass.iter().all(|m| m.is_nan()));
    assert_eq!(snap.time, 0.125);
    assert_eq!(kinds(&snap, Kind::Fluid), NF);
    let order = sim.id_order();
    assert_eq!(snap.pos[3], sim.particles.pos[order[3] as usize]);
    let _ = fs::remove_dir_all(&dir);
}

/// A resumed run cuts each series back to its length at the checkpoint and appends: the
/// file ends up byte for byte as if the run had never stopped.
#[test]
fn series_and_snapshots_resume_at_a_byte_length() {
    let dir = scratch("resume");
    let mut sim = tiny_sim();
    let mut d = DiagnosticsWriter::new(&dir, ["water", "air"]).unwrap();
    let mut p = ProbesWriter::new(&dir, ["a"]).unwrap();
    let mut s = SnapshotWriter::new(&dir, SnapshotFormat::Vtu).unwrap();
    let rows = |d: &mut DiagnosticsWriter,
                p: &mut ProbesWriter,
                s: &mut SnapshotWriter,
                sim: &Simulation| {
        d.row(&Diagnostics::of(sim)).unwrap();
        p.row(sim.time, &[Some(sim.time * 2.0)]).unwrap();
        s.write(sim).unwrap();
    };
    rows(&mut d, &mut p, &mut s, &sim);
    let marks = (d.len(), p.len(), s.times_len(), s.entries().to_vec());
    assert_eq!(d.len(), fs::metadata(d.path()).unwrap().len());
    assert_eq!(
        s.times_len(),
        fs::metadata(dir.join("particles/times.csv")).unwrap().len()
    );
    // The uninterrupted run goes on for two more outputs ...
    let mut later = sim.clone();
    for _ in 0..2 {
        later.step().unwrap();
        rows(&mut d, &mut p, &mut s, &later);
    }
    drop((d, p, s));
    let whole: Vec<Vec<u8>> = [
        "diagnostics.csv",
        "probes.csv",
        "particles/times.csv",
        "particles.pvd",
    ]
    .iter()
    .map(|f| fs::read(dir.join(f)).unwrap())
    .collect();
    // ... and a resumed one, from the first mark, does the same.
    let mut d = DiagnosticsWriter::resume(&dir, ["water", "air"], marks.0).unwrap();
    let mut p = ProbesWriter::resume(&dir, ["a"], marks.1).unwrap();
    let mut s =
        SnapshotWriter::resume(&dir, SnapshotFormat::Vtu, marks.3.clone(), marks.2).unwrap();
    assert!(
        !dir.join("particles/particles_000001.vtu").exists(),
        "a later snapshot is left"
    );
    assert_eq!(s.count(), 1);
    for _ in 0..2 {
        sim.step().unwrap();
        rows(&mut d, &mut p, &mut s, &sim);
    }
    drop((d, p, s));
    for (f, want) in [
        "diagnostics.csv",
        "probes.csv",
        "particles/times.csv",
        "particles.pvd",
    ]
    .iter()
    .zip(&whole)
    {
        assert!(&fs::read(dir.join(f)).unwrap() == want, "{f} differs");
    }
    // What cannot be continued exactly is refused, naming the file.
    let e = DiagnosticsWriter::resume(&dir, ["water"], marks.0).unwrap_err();
    assert!(e.to_string().contains("header"), "{e}");
    let e = ProbesWriter::resume(&dir, ["a"], 1 << 20).unwrap_err();
    assert!(
        e.to_string().contains("probes.csv") && e.to_string().contains("fewer"),
        "{e}"
    );
    let e = BodiesWriter::resume(&dir, 10).unwrap_err();
    assert_names(&e, &dir.join("bodies.csv"));
    let e = SnapshotWriter::resume(&dir, SnapshotFormat::Vtu, Vec::new(), marks.2).unwrap_err();
    assert!(e.to_string().contains("times.csv"), "{e}");
    // A temporary file a killed process left behind goes; others stay.
    fs::write(dir.join(".summary.json.4242.tmp"), "half").unwrap();
    fs::write(dir.join(".keep.tmp"), "mine").unwrap();
    assert_eq!(remove_stale_temporaries(&dir), 1);
    assert!(dir.join(".keep.tmp").exists());
    fs::remove_dir_all(&dir).unwrap();
}

/// The checkpoint file round-trips through the directory and names itself when it is missing.
#[test]
fn checkpoint_file_round_trips() {
    let (dir, sim) = tiny_sim_in("checkpoint");
    let c = Checkpoint {
        writer: "test".into(),
        case_toml: "version = 1\n".into(),
        sim: sim.state(),
        run: RunState {
            output_index: 2,
            ..Default::default()
        },
    };
    let e = read_checkpoint::<airwater_core::Vec2>(&dir).unwrap_err();
    assert_names(&e, &dir.join(CHECKPOINT_FILE));
    write_checkpoint(&dir, &c).unwrap();
    assert_eq!(read_checkpoint(&dir).unwrap(), c);
    assert_eq!(
        fs::read_dir(&dir).unwrap().count(),
        1,
        "a temporary file is left"
    );
    fs::remove_dir_all(&dir).unwrap();
}

/// Stops a run after `after` steps, as SIGINT would.
struct StopAfter {
    after: u64,
    seen: u64,
}

impl driver::Monitor for StopAfter {
    fn progress(&mut self, _: &Simulation, steps: u64) {
        self.seen = steps;
    }

    fn stop(&mut self) -> Option<i32> {
        (self.seen >= self.after).then_some(2)
    }
}

/// Runs `sim` (fresh, or resumed from `dir`'s checkpoint) with the standard outputs into `dir`.
fn drive(dir: &Path, mut sim: Simulation, monitor: &mut dyn driver::Monitor) -> driver::Report {
    let resume = read_checkpoint(dir).ok().map(|c| {
        sim.restore(c.sim).unwrap();
        c.run
    });
    let probes = vec![("p".to_string(), Vec2::new(0.5, 0.3))];
    let setup = driver::Setup {
        dir,
        sim: &sim,
        case_name: "tiny",
        case_toml: "version = 1\n",
        probes: &probes,
        snapshots: SnapshotFormat::Csv,
        resume: resume.as_ref(),
    };
    let outputs = driver::open(&setup, &driver::outputs::standard()).unwrap();
    let plan = driver::Plan {
        end_time: 0.01,
        output_interval: 0.003,
        body_interval: 0.003,
        checkpoint_interval: 0.0,
        max_steps: None,
    };
    let mut d = driver::Driver::new(plan, outputs, resume.as_ref());
    d.start().unwrap();
    d.run(&mut sim, monitor)
}

#[test]
fn the_driver_writes_on_its_clocks_and_an_interrupted_run_resumes_exactly() {
    let whole = scratch("driver-whole");
    let r = drive(&whole, tiny_sim(), &mut driver::Unmonitored);
    assert!(
        matches!(r.end, driver::End::Completed) && r.errors.is_empty(),
        "{r:?}"
    );
    let rows = fs::read_to_string(whole.join("diagnostics.csv")).unwrap();
    let times: Vec<f64> = rows
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(
        times.len(),
        5,
        "0, 0.003, 0.006, 0.009 and the end: {times:?}"
    );
    assert!(times[4] >= 0.01 && times[3] < 0.01, "{times:?}");
    for f in ["probes.csv", "summary.json", "checkpoint.bin", "case.toml"] {
        assert!(whole.join(f).exists(), "no {f}");
    }
    // Stopped after 7 steps, then resumed: the same files.
    let parts = scratch("driver-parts");
    let r = drive(&parts, tiny_sim(), &mut StopAfter { after: 7, seen: 0 });
    assert!(matches!(r.end, driver::End::Interrupted(2)), "{r:?}");
    let summary = fs::read_to_string(parts.join("summary.json")).unwrap();
    assert!(
        summary.contains("interrupted") && summary.contains("SIGINT"),
        "{summary}"
    );
    let r = drive(&parts, tiny_sim(), &mut driver::Unmonitored);
    assert!(matches!(r.end, driver::End::Completed), "{r:?}");
    for f in ["diagnostics.csv", "probes.csv", "particles/times.csv"] {
        assert!(
            fs::read(whole.join(f)).unwrap() == fs::read(parts.join(f)).unwrap(),
            "{f} differs"
        );
    }
    let _ = fs::remove_dir_all(&whole);
    let _ = fs::remove_dir_all(&parts);
}
