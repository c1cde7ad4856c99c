//! A 3D body from an STL mesh (`mesh = { file, scale }`): built as the closed-form solid of the
//! same shape is (band, setback, mass properties), its file resolved against the case file's
//! directory, and every bad file or placement refused naming the case file, the key and the STL.

use airwater_case::mesh::Mesh;
use airwater_case::sample::{cuboid, held_3d, icosphere};
use airwater_case::{Built, load, parse};
use glam::DVec3;
use std::path::{Path, PathBuf};

/// A fresh directory for one test's files.
fn scratch(name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("airwater-mesh-body-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Writes the mesh `(v, t)` to `dir/name` as binary STL.
fn write_mesh(dir: &Path, name: &str, (v, t): (Vec<DVec3>, Vec<[u32; 3]>)) {
    Mesh::new(v, t).unwrap().write_stl(&dir.join(name)).unwrap();
}

/// Writes `text` as `dir/case.toml` and loads it.
fn load_in(dir: &Path, text: &str) -> Result<airwater_case::Case, airwater_case::CaseError> {
    let path = dir.join("case.toml");
    std::fs::write(&path, text).unwrap();
    load(path.to_str().unwrap(), &[])
}

/// The body's boundary particles, mass, centre of mass and sorted principal moments.
fn body_of(built: &Built<glam::DVec3>) -> (usize, f64, DVec3, [f64; 3]) {
    let sim = &built.simulation;
    let rigid = &sim.bodies[0].rigid;
    let band = (0..sim.boundary.len())
        .filter(|&a| sim.boundary.owner[a] != airwater_core::particles::WALL)
        .count();
    let mut moments = rigid.inertia.to_array();
    moments.sort_by(f64::total_cmp);
    (band, rigid.mass, rigid.pos, moments)
}

/// A mesh box (its file's origin at one end, so the centre of mass sits off `position`) builds
/// exactly as the closed-form box: the same band (480 points) and fluid (11,040 particles); mass,
/// centre of mass and moments within the single precision of STL (measured: mass −3.0e-8,
/// moments −7.5e-8 relative). A 5,120-face mesh sphere of R = 6 cm builds as the sphere within
/// its faceting: its volume and moments 0.22 % and 0.36 % below the closed forms (as the mesh's
/// polyhedral mass properties are), its band within 1 % and its fluid within 0.5 % (measured: the
/// same 776 band points and 10,608 fluid particles).
#[test]
fn a_mesh_body_builds_as_the_solid_of_the_same_shape() {
    let dir = scratch("same");
    let (lo, hi) = (DVec3::new(0.0, -0.04, -0.03), DVec3::new(0.1, 0.04, 0.03));
    write_mesh(&dir, "box.stl", cuboid(lo, hi));
    write_mesh(&dir, "ball.stl", icosphere(DVec3::ZERO, 0.06, 4));
    let solid_box = "box = { min = [0.0, -0.04, -0.03], max = [0.1, 0.04, 0.03] }";
    let ball = "sphere = { center = [0.0, 0.0, 0.0], radius = 0.06 }";
    for (solid, mesh, (band_tol, fluid_tol, volume, moment)) in [
        (solid_box, "box.stl", (0.0, 0.0, (0.0, 1e-6), (0.0, 1e-6))),
        (
            ball,
            "ball.stl",
            (0.01, 0.005, (-0.0022, 2e-4), (-0.0036, 2e-4)),
        ),
    ] {
        let a = parse(&held_3d(solid), "solid.toml", &[])
            .unwrap()
            .build_3d()
            .unwrap();
        let mesh_text = held_3d(&format!("mesh = {{ file = \"{mesh}\" }}"));
        let b = load_in(&dir, &mesh_text).unwrap().build_3d().unwrap();
        let ((na, ma, ca, ia), (nb, mb, cb, ib)) = (body_of(&a), body_of(&b));
        let (fa, fb) = (a.simulation.len() as f64, b.simulation.len() as f64);
        eprintln!(
            "{mesh}: band {na} solid, {nb} mesh; fluid {fa} against {fb}; mass {:+.3e}, \
             moments {:+.3e}, centre {:.2e} m",
            mb / ma - 1.0,
            ib[0] / ia[0] - 1.0,
            (cb - ca).length()
        );
        assert!(
            (nb as f64 / na as f64 - 1.0).abs() <= band_tol,
            "{mesh}: band"
        );
        assert!((fb / fa - 1.0).abs() <= fluid_tol, "{mesh}: fluid");
        assert!((mb / ma - 1.0 - volume.0).abs() < volume.1, "{mesh}: mass");
        for k in 0..3 {
            assert!(
                (ib[k] / ia[k] - 1.0 - moment.0).abs() < moment.1,
                "{mesh}: I{k}"
            );
        }
        assert!(
            (cb - ca).length() < 1e-6,
            "{mesh}: centre {cb} against {ca}"
        );
    }
    // The box's centre of mass is its middle: the file's origin is the reference point.
    let b = load_in(&dir, &held_3d("mesh = { file = \"box.stl\" }")).unwrap();
    let built = b.build_3d().unwrap();
    let at = DVec3::new(0.12 + 0.05, 0.12, 0.1);
    assert!((built.simulation.bodies[0].rigid.pos - at).length() < 1e-6);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The file is resolved against the case file's directory, the resolved case holds its absolute
/// path and parses back to the same case from anywhere; `scale` turns a file in millimetres into
/// the same body.
#[test]
fn a_relative_mesh_file_is_resolved_against_the_case_file() {
    let dir = scratch("relative");
    std::fs::create_dir_all(dir.join("parts")).unwrap();
    let (lo, hi) = (DVec3::splat(-0.04), DVec3::splat(0.04));
    write_mesh(&dir, "parts/cube.stl", cuboid(lo, hi));
    write_mesh(&dir, "parts/cube-mm.stl", cuboid(1e3 * lo, 1e3 * hi));
    let case_in_m = load_in(&dir, &held_3d("mesh = { file = \"parts/cube.stl\" }")).unwrap();
    let airwater_case::BodyShape::Mesh(m) = &case_in_m.bodies[0].shape else {
        panic!("not a mesh body");
    };
    assert!(Path::new(&m.file).is_absolute() && m.file.ends_with("parts/cube.stl"));
    assert_eq!(m.scale, 1.0);
    let again = parse(&case_in_m.to_toml(), "case.toml", &[]).unwrap();
    assert_eq!(again, case_in_m);
    let mm = held_3d("mesh = { file = \"parts/cube-mm.stl\", scale = 0.001 }");
    let case_in_mm = load_in(&dir, &mm).unwrap();
    let (a, b) = (
        case_in_m.build_3d().unwrap(),
        case_in_mm.build_3d().unwrap(),
    );
    assert_eq!(body_of(&a).0, body_of(&b).0);
    assert!((body_of(&a).1 / body_of(&b).1 - 1.0).abs() < 1e-6);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A missing, unreadable, open, inverted or misplaced mesh, a relative path without a case file,
/// a bad scale and a mesh in a 2D case are refused naming the case file, the key and the STL file.
#[test]
fn bad_mesh_bodies_are_refused_naming_the_file_and_the_key() {
    let dir = scratch("bad");
    let (v, t) = cuboid(DVec3::splat(-0.03), DVec3::splat(0.03));
    write_mesh(&dir, "cube.stl", (v.clone(), t.clone()));
    // Written by hand: `Mesh::new` refuses these.
    let raw = |name: &str, t: &[[u32; 3]]| {
        let tris: Vec<stl_io::Triangle> = t
            .iter()
            .map(|tri| stl_io::Triangle {
                normal: stl_io::Normal::new([0.0, 0.0, 1.0]),
                vertices: tri.map(|i| stl_io::Vertex::new(v[i as usize].as_vec3().to_array())),
            })
            .collect();
        let mut f = std::fs::File::create(dir.join(name)).unwrap();
        stl_io::write_stl(&mut f, tris.iter()).unwrap();
    };
    raw("open.stl", &t[..11]);
    let inverted: Vec<[u32; 3]> = t.iter().map(|&[a, b, c]| [a, c, b]).collect();
    raw("inverted.stl", &inverted);
    std::fs::write(dir.join("junk.stl"), "not a mesh").unwrap();
    let origin = dir.join("case.toml").display().to_string();
    for (body, key, words) in [
        (
            "mesh = { file = \"missing.stl\" }",
            "body[0].mesh.file",
            &["missing.stl", "cannot open"][..],
        ),
        (
            "mesh = { file = \"junk.stl\" }",
            "body[0].mesh.file",
            &["junk.stl", "not an STL"],
        ),
        (
            "mesh = { file = \"open.stl\" }",
            "body[0].mesh.file",
            &["open.stl", "not closed"],
        ),
        (
            "mesh = { file = \"inverted.stl\" }",
            "body[0].mesh.file",
            &["inverted.stl", "inverted"],
        ),
        (
            "mesh = { file = \"cube.stl\", scale = 10.0 }",
            "body[0].mesh.file",
            &["cube.stl", "outside the domain", "scale"],
        ),
        (
            "mesh = { file = \"cube.stl\", scale = -1.0 }",
            "body[0].mesh.scale",
            &["positive"],
        ),
        (
            "mesh = { file = \"cube.stl\", scale = 1.0, units = \"mm\" }",
            "body[0].mesh.units",
            &["unknown field"],
        ),
        (
            "mesh = { file = \"cube.stl\" }\nsphere = { center = [0.0, 0.0, 0.0], radius = 0.1 }",
            "body[0]",
            &["`sphere` and `mesh`"],
        ),
    ] {
        let e = load_in(&dir, &held_3d(body)).unwrap_err().to_string();
        assert!(e.starts_with(&origin), "no case file: {e}");
        assert!(e.contains(&format!("key `{key}`")), "no key `{key}`: {e}");
        for w in words {
            assert!(e.contains(w), "no `{w}`: {e}");
        }
    }
    // Text parsed without a file has no directory for a relative path; an absolute one is read.
    let e = parse(&held_3d("mesh = { file = \"cube.stl\" }"), "text", &[]).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("body[0].mesh.file"));
    assert!(e.message.contains("absolute path"), "{e}");
    let absolute = dir.join("cube.stl").display().to_string();
    let text = held_3d(&format!("mesh = {{ file = \"{absolute}\" }}"));
    assert!(parse(&text, "text", &[]).is_ok());
    // A 2D case refuses the key as a 3D shape (without reading the file).
    let flat = airwater_case::builtin("wedge").unwrap().toml.replace(
        "wedge = { deadrise_deg = 30.0, breadth = 0.5, height = 0.29 }",
        "mesh = { file = \"missing.stl\" }",
    );
    let e = parse(&flat, "flat.toml", &[]).unwrap_err().to_string();
    assert!(e.contains("body[0].mesh") && e.contains("3D"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}
