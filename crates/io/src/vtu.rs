//! One snapshot of a simulation as a VTK XML UnstructuredGrid (`.vtu`) file that ParaView opens.
//!
//! Points are the fluid particles in id order followed by the boundary particles (`z = 0`), one
//! `VTK_VERTEX` cell each. Point data:
//!
//! | array      | type       | meaning |
//! | ---------- | ---------- | ------- |
//! | `velocity` | Float64 ×3 | velocity [m/s], `z = 0`; boundary particles: their velocity |
//! | `density`  | Float64    | density [kg/m³]; boundary particles: the largest fluid `ρ0` |
//! | `pressure` | Float64    | gauge pressure `P − P_bg` \[Pa\]; boundary particles: 0 |
//! | `mass`     | Float64    | mass [kg/m] (so `mass/density` is the particle's volume [m²/m]); boundary particles: the mass their pressure term uses |
//! | `fluid`    | Int32      | fluid index; boundary particles: −1 |
//! | `kind`     | Int32      | 0 fluid, 1 wall, 2 body |
//! | `body`     | Int32      | index of the owning body, else −1 |
//! | `id`       | Int32      | particle id (fluid), boundary index `k` (boundary) |
//!
//! Field data holds `TimeValue` (the simulated time \[s\], which ParaView shows) and the fluid names
//! (`fluid_names`, a VTK String array); an XML comment repeats both for human readers.
//!
//! Arrays are written inline as base64 of the raw little-endian bytes preceded by a UInt64 byte
//! count (`format="binary"`, `header_type="UInt64"`, uncompressed). One byte buffer sized for the
//! largest array is filled per array and streamed through the base64 encoder, so the cost is a few
//! passes over the particles and no per-particle allocation. The file is written to a temporary
//! sibling and renamed into place.

use crate::error::IoError;
use crate::fsutil::{write_atomically, xml_escape};
use airwater_core::particles::WALL;
use airwater_core::{Simulation, Vector};
use base64::engine::general_purpose::STANDARD;
use base64::write::EncoderWriter;
use std::io::{self, Write};
use std::iter::repeat_n;
use std::path::Path;

/// `VTK_VERTEX`.
const VTK_VERTEX: u8 = 1;

/// Writes the snapshot of `sim` to `path` (a `.vtu` file), atomically.
pub fn write_vtu<V: Vector>(path: &Path, sim: &Simulation<V>) -> Result<(), IoError> {
    write_atomically(path, |w| write_vtu_to(w, sim))
}

/// Writes the `.vtu` document of `sim` to `w`.
pub fn write_vtu_to<W: Write, V: Vector>(w: &mut W, sim: &Simulation<V>) -> io::Result<()> {
    let order = sim.id_order();
    // The case's boundary particles (their halo copies across periodic boundaries left out).
    let nb = sim.boundary_len();
    let n = order.len() + nb;
    write_header(w, sim, n)?;
    // One buffer, sized for the largest array (three f64 per point), reused for every array.
    let mut buf = Vec::with_capacity(8 + 24 * n);
    write_point_data(w, &mut buf, sim, &order)?;
    write_points_and_cells(
        w,
        &mut buf,
        &order,
        &sim.particles.pos,
        &sim.boundary.pos[..nb],
    )?;
    writeln!(w, "    </Piece>")?;
    writeln!(w, "  </UnstructuredGrid>")?;
    writeln!(w, "</VTKFile>")?;
    Ok(())
}

/// The XML declaration, the comment, the field data (time and fluid names) and the opening
/// `<Piece>` of `n` points.
fn write_header<W: Write, V: Vector>(w: &mut W, sim: &Simulation<V>, n: usize) -> io::Result<()> {
    let nb = sim.boundary_len();
    let nf = n - nb;
    writeln!(w, "<?xml version=\"1.0\"?>")?;
    let names: Vec<&str> = sim.fluids.iter().map(|f| f.name.as_str()).collect();
    // "--" may not appear inside an XML comment.
    let listed = names.join(", ").replace("--", "- -");
    writeln!(
        w,
        "<!-- airwater snapshot: time = {} s, step {}, {nf} fluid particles ({listed}), {} boundary particles -->",
        sim.time, sim.step_count, nb
    )?;
    writeln!(
        w,
        "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">"
    )?;
    writeln!(w, "  <UnstructuredGrid>")?;
    writeln!(w, "    <FieldData>")?;
    writeln!(
        w,
        "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">{}</DataArray>",
        sim.time
    )?;
    // VTK's ASCII String arrays: each string as its byte values, each followed by a 0.
    write!(
        w,
        "      <Array type=\"String\" Name=\"fluid_names\" NumberOfTuples=\"{}\" format=\"ascii\">",
        names.len()
    )?;
    let mut first = true;
    for name in &names {
        for b in name.bytes().chain(std::iter::once(0)) {
            if !first {
                w.write_all(b" ")?;
            }
            first = false;
            write!(w, "{b}")?;
        }
    }
    writeln!(w, "</Array>")?;
    writeln!(w, "    </FieldData>")?;
    writeln!(
        w,
        "    <Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">"
    )?;
    Ok(())
}

/// The `<PointData>`: fluid particles in `order`, then the boundary particles.
fn write_point_data<W: Write, V: Vector>(
    w: &mut W,
    buf: &mut Vec<u8>,
    sim: &Simulation<V>,
    order: &[u32],
) -> io::Result<()> {
    let fp = &sim.particles;
    let bp = &sim.boundary;
    let nf = order.len();
    let rho_boundary = sim.fluids.iter().map(|f| f.rho0).fold(0.0, f64::max);
    writeln!(
        w,
        "      <PointData Scalars=\"density\" Vectors=\"velocity\">"
    )?;
    let nb = sim.boundary_len();
    vector_array(w, buf, "velocity", order, &fp.vel, &bp.vel[..nb])?;
    let fluid = order.iter().map(|&i| i as usize);
    let density = fluid.clone().map(|i| fp.rho[i]);
    scalar_array(
        w,
        buf,
        F64,
        "density",
        density.chain(repeat_n(rho_boundary, nb)),
    )?;
    let pressure = fluid.clone().map(|i| sim.gauge_pressure(i));
    scalar_array(w, buf, F64, "pressure", pressure.chain(repeat_n(0.0, nb)))?;
    let mass = fluid.clone().map(|i| fp.mass[i]);
    scalar_array(
        w,
        buf,
        F64,
        "mass",
        mass.chain(repeat_n(sim.params.boundary_mass, nb)),
    )?;
    let fluid_index = fluid.clone().map(|i| i32::from(fp.fluid[i]));
    scalar_array(w, buf, I32, "fluid", fluid_index.chain(repeat_n(-1, nb)))?;
    let kind = bp.owner[..nb]
        .iter()
        .map(|&o| if o == WALL { 1 } else { 2 });
    scalar_array(w, buf, I32, "kind", repeat_n(0, nf).chain(kind))?;
    let body = bp.owner[..nb]
        .iter()
        .map(|&o| if o == WALL { -1 } else { o as i32 });
    scalar_array(w, buf, I32, "body", repeat_n(-1, nf).chain(body))?;
    let id = fluid.map(|i| fp.id[i] as i32);
    scalar_array(w, buf, I32, "id", id.chain(0..nb as i32))?;
    writeln!(w, "      </PointData>")?;
    Ok(())
}

/// The `<Points>` (the fluid particles at `fluid` in `order`, then the boundary particles at
/// `boundary`) and the `<Cells>`, one `VTK_VERTEX` per point.
fn write_points_and_cells<W: Write, V: Vector>(
    w: &mut W,
    buf: &mut Vec<u8>,
    order: &[u32],
    fluid: &[V],
    boundary: &[V],
) -> io::Result<()> {
    let n = order.len() + boundary.len();
    writeln!(w, "      <Points>")?;
    vector_array(w, buf, "Points", order, fluid, boundary)?;
    writeln!(w, "      </Points>")?;

    writeln!(w, "      <Cells>")?;
    binary_array(w, buf, "Int64", Some("connectivity"), 1, |b| {
        for c in 0..n as i64 {
            b.extend_from_slice(&c.to_le_bytes());
        }
    })?;
    binary_array(w, buf, "Int64", Some("offsets"), 1, |b| {
        for c in 1..=n as i64 {
            b.extend_from_slice(&c.to_le_bytes());
        }
    })?;
    binary_array(w, buf, "UInt8", Some("types"), 1, |b| {
        b.resize(b.len() + n, VTK_VERTEX);
    })?;
    writeln!(w, "      </Cells>")?;
    Ok(())
}

#[inline]
fn put_f64s<const N: usize>(b: &mut Vec<u8>, values: [f64; N]) {
    for v in values {
        b.extend_from_slice(&v.to_le_bytes());
    }
}

#[inline]
fn put_i32(b: &mut Vec<u8>, v: i32) {
    b.extend_from_slice(&v.to_le_bytes());
}

/// A three-component `Float64` array named `name`: `fluid` in `order`, then `boundary` (z = 0 in 2D).
fn vector_array<W: Write, V: Vector>(
    w: &mut W,
    buf: &mut Vec<u8>,
    name: &str,
    order: &[u32],
    fluid: &[V],
    boundary: &[V],
) -> io::Result<()> {
    binary_array(w, buf, "Float64", Some(name), 3, |b| {
        let fluid = order.iter().map(|&i| fluid[i as usize]);
        for v in fluid.chain(boundary.iter().copied()) {
            let z = if V::DIM == 3 { v.axis(2) } else { 0.0 };
            put_f64s(b, [v.axis(0), v.axis(1), z]);
        }
    })
}

/// A one-component array of type `ty` (`Float64`, `Int32`) named `name` of `values`, each
/// appended by `put`.
fn scalar_array<W: Write, T>(
    w: &mut W,
    buf: &mut Vec<u8>,
    (ty, put): (&str, fn(&mut Vec<u8>, T)),
    name: &str,
    values: impl Iterator<Item = T>,
) -> io::Result<()> {
    binary_array(w, buf, ty, Some(name), 1, |b| {
        values.for_each(|v| put(b, v))
    })
}

/// `Float64` values for [`scalar_array`].
const F64: (&str, fn(&mut Vec<u8>, f64)) = ("Float64", |b, v| put_f64s(b, [v]));

/// `Int32` values for [`scalar_array`].
const I32: (&str, fn(&mut Vec<u8>, i32)) = ("Int32", put_i32);

/// Writes one inline binary `DataArray`: `fill` appends the little-endian values to `buf` (emptied
/// first), which goes out base64-encoded behind its UInt64 byte count.
fn binary_array<W: Write>(
    w: &mut W,
    buf: &mut Vec<u8>,
    ty: &str,
    name: Option<&str>,
    components: usize,
    fill: impl FnOnce(&mut Vec<u8>),
) -> io::Result<()> {
    buf.clear();
    buf.extend_from_slice(&[0; 8]);
    fill(buf);
    let bytes = (buf.len() - 8) as u64;
    buf[..8].copy_from_slice(&bytes.to_le_bytes());
    write!(w, "        <DataArray type=\"{ty}\"")?;
    if let Some(name) = name {
        write!(w, " Name=\"{}\"", xml_escape(name))?;
    }
    if components != 1 {
        write!(w, " NumberOfComponents=\"{components}\"")?;
    }
    write!(w, " format=\"binary\">")?;
    {
        let mut enc = EncoderWriter::new(&mut *w, &STANDARD);
        enc.write_all(buf)?;
        enc.finish()?;
    }
    writeln!(w, "</DataArray>")
}
