//! Snapshots read back: the `.vtu` files of [`crate::vtu`] and the `.csv` files of
//! [`crate::csv_snapshot`], into one [`Snapshot`] whose buffers are reused from one file to the
//! next (a [`SnapshotReader`] holds the text and decoding buffers), so drawing a run never holds
//! more than one snapshot.
//!
//! The VTU reader reads exactly what our writer writes, not VTK XML in general: `TimeValue` and
//! `fluid_names` in the field data, then inline `DataArray`s with `format="binary"` (base64 of a
//! UInt64 byte count followed by little-endian values) or `format="ascii"`. It needs `Points`; it
//! reads `velocity`, `density`, `pressure`, `mass`, `fluid`, `kind` and `body` when present (without
//! `kind`, a negative `fluid` marks a wall particle; without `body`, every boundary particle is a
//! wall) and skips every other array without decoding it.
//!
//! A CSV snapshot holds the fluid particles only (`x,y,vx,vy,rho,p,fluid`, fluid by name) and no
//! time: [`SnapshotReader::read`] takes the time from `times.csv`.

use crate::error::{IoError, PictureError};
use crate::projection::Projection;
use base64::Engine as _;
use base64::engine::general_purpose::STANDARD;
use glam::{DVec2, DVec3};
use std::path::Path;

/// What a particle is, as the VTU's `kind` field says.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A fluid particle.
    Fluid,
    /// A wall's boundary particle.
    Wall,
    /// A body's boundary particle.
    Body,
}

/// One snapshot: every particle's state, structure of arrays, in file order.
#[derive(Clone, Debug, Default)]
pub struct Snapshot {
    /// Simulated time \[s\].
    pub time: f64,
    /// The fluid names, by fluid index (`fluid_names` of the VTU, or in order of first appearance
    /// in a CSV snapshot).
    pub fluid_names: Vec<String>,
    /// Position \[m\] on the picture's axes ([`Projection`]; x and y in 2D).
    pub pos: Vec<DVec2>,
    /// Velocity [m/s] on the picture's axes.
    pub vel: Vec<DVec2>,
    /// The velocity along the axis the picture drops [m/s] (z in a 2D or plane reading: 0 in 2D);
    /// may be empty (then 0).
    pub vel_out: Vec<f64>,
    /// Density [kg/m³].
    pub rho: Vec<f64>,
    /// Gauge pressure \[Pa\] (0 on boundary particles).
    pub p: Vec<f64>,
    /// Mass [kg/m]; NaN where the file has none (a CSV snapshot, or a VTU written before `mass`).
    pub mass: Vec<f64>,
    /// Fluid index, −1 for boundary particles.
    pub fluid: Vec<i32>,
    /// Fluid, wall or body.
    pub kind: Vec<Kind>,
    /// The owning body's index, −1 for fluid and wall particles.
    pub body: Vec<i32>,
    /// Whether the particles are in drawing order, far to near (a view along an axis), rather
    /// than fluids first and the boundary on top.
    pub depth_sorted: bool,
}

impl Snapshot {
    /// Number of particles (fluid and boundary).
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// Whether there are no particles.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    fn clear(&mut self) {
        self.time = f64::NAN;
        self.fluid_names.clear();
        self.pos.clear();
        self.vel.clear();
        self.vel_out.clear();
        self.rho.clear();
        self.p.clear();
        self.mass.clear();
        self.fluid.clear();
        self.kind.clear();
        self.body.clear();
        self.depth_sorted = false;
    }

    /// The speed of particle `i` [m/s], the dropped component included.
    pub fn speed(&self, i: usize) -> f64 {
        let w = self.vel_out.get(i).copied().unwrap_or(0.0);
        (self.vel[i].length_squared() + w * w).sqrt()
    }
}

/// Reads snapshots one after the other into a reused [`Snapshot`], through its [`Projection`]
/// (the plane by default).
#[derive(Debug, Default)]
pub struct SnapshotReader {
    /// What part of a 3D snapshot is read, and on which axes.
    pub projection: Projection,
    text: Vec<u8>,
    bytes: Vec<u8>,
    cleaned: Vec<u8>,
    points: Vec<DVec3>,
    velocities: Vec<DVec3>,
    order: Vec<u32>,
}

impl SnapshotReader {
    /// A reader with empty buffers.
    pub fn new() -> Self {
        Self::default()
    }

    /// The positions \[m\] of the last snapshot read, in 3D (z = 0 in 2D) and in file order: the
    /// order of the [`Snapshot`]'s own arrays under [`Projection::Plane`].
    pub fn points(&self) -> &[DVec3] {
        &self.points
    }

    /// Reads `path` (`.vtu` or `.csv`, by extension) into `snap`. `time` \[s\] (from `times.csv`)
    /// is used when the file carries none (CSV).
    pub fn read(
        &mut self,
        path: &Path,
        time: f64,
        snap: &mut Snapshot,
    ) -> Result<(), PictureError> {
        snap.clear();
        self.text.clear();
        self.points.clear();
        self.velocities.clear();
        let mut file = std::fs::File::open(path).map_err(|e| IoError::new("open", path, e))?;
        std::io::Read::read_to_end(&mut file, &mut self.text)
            .map_err(|e| IoError::new("read", path, e))?;
        match path.extension().and_then(|e| e.to_str()) {
            Some("vtu") => self.parse_vtu(path, snap)?,
            Some("csv") => parse_csv(
                &self.text,
                path,
                snap,
                (&mut self.points, &mut self.velocities),
            )?,
            _ => {
                return Err(PictureError::format(
                    path,
                    "not a snapshot (expected a .vtu or .csv file)",
                ));
            }
        }
        if !snap.time.is_finite() {
            snap.time = time;
        }
        self.projection
            .apply(&self.points, &self.velocities, snap, &mut self.order);
        Ok(())
    }

    fn parse_vtu(&mut self, path: &Path, snap: &mut Snapshot) -> Result<(), PictureError> {
        let text = std::mem::take(&mut self.text);
        let result = self.parse_vtu_text(&text, path, snap);
        self.text = text;
        result
    }

    fn parse_vtu_text(
        &mut self,
        text: &[u8],
        path: &Path,
        snap: &mut Snapshot,
    ) -> Result<(), PictureError> {
        let bad = |what: String| PictureError::format(path, what);
        if find(text, b"<VTKFile", 0).is_none() || find(text, b"UnstructuredGrid", 0).is_none() {
            return Err(bad("not a VTK UnstructuredGrid file".into()));
        }
        let piece = find(text, b"<Piece", 0).ok_or_else(|| bad("no <Piece>".into()))?;
        let n = attribute(tag_at(text, piece), b"NumberOfPoints")
            .and_then(|v| std::str::from_utf8(v).ok()?.trim().parse::<usize>().ok())
            .ok_or_else(|| bad("<Piece> without a NumberOfPoints".into()))?;

        read_field_data(text, piece, path, snap)?;

        // Point data and points.
        let mut have_points = false;
        let (mut have_kind, mut have_body) = (false, false);
        let mut at = piece;
        while let Some(start) = find(text, b"<DataArray", at) {
            let tag = tag_at(text, start);
            let content = element_content(text, start, tag)
                .ok_or_else(|| bad("an unterminated <DataArray>".into()))?;
            // Go on after the content: base64 holds no '<', but rescanning it costs time.
            at = start + tag.len() + content.len();
            let Some(name) = attribute(tag, b"Name") else {
                continue;
            };
            let wanted: &[u8] = match name {
                b"Points" | b"velocity" | b"density" | b"pressure" | b"mass" | b"fluid"
                | b"kind" | b"body" => name,
                _ => continue,
            };
            let label = String::from_utf8_lossy(wanted).into_owned();
            let array = Array::decode(tag, content, &mut self.bytes, &mut self.cleaned)
                .map_err(|e| bad(format!("array {label}: {e}")))?;
            let components = match wanted {
                b"Points" | b"velocity" => 3,
                _ => 1,
            };
            if array.len() != n * components {
                return Err(bad(format!(
                    "array {label} holds {} values for {n} points of {components} component(s)",
                    array.len()
                )));
            }
            let triple =
                |i: usize| DVec3::new(array.f64(3 * i), array.f64(3 * i + 1), array.f64(3 * i + 2));
            match wanted {
                b"Points" => {
                    have_points = true;
                    self.points.extend((0..n).map(triple));
                }
                b"velocity" => self.velocities.extend((0..n).map(triple)),
                b"density" => snap.rho.extend((0..n).map(|i| array.f64(i))),
                b"pressure" => snap.p.extend((0..n).map(|i| array.f64(i))),
                b"mass" => snap.mass.extend((0..n).map(|i| array.f64(i))),
                b"fluid" => snap.fluid.extend((0..n).map(|i| array.i64(i) as i32)),
                b"kind" => {
                    have_kind = true;
                    for i in 0..n {
                        snap.kind.push(match array.i64(i) {
                            0 => Kind::Fluid,
                            2 => Kind::Body,
                            _ => Kind::Wall,
                        });
                    }
                }
                b"body" => {
                    have_body = true;
                    snap.body.extend((0..n).map(|i| array.i64(i) as i32));
                }
                _ => unreachable!("filtered above"),
            }
        }
        if !have_points {
            return Err(bad("no Points array".into()));
        }
        fill_missing(snap, n, have_kind, have_body);
        Ok(())
    }
}

/// Reads the field data before the piece (at `piece`): the time and the fluid names.
fn read_field_data(
    text: &[u8],
    piece: usize,
    path: &Path,
    snap: &mut Snapshot,
) -> Result<(), PictureError> {
    let bad = |what: String| PictureError::format(path, what);
    let mut at = 0;
    while let Some(start) = find(&text[..piece], b"<", at) {
        let tag = tag_at(text, start);
        at = start + tag.len().max(1);
        let is_array = tag.starts_with(b"<DataArray") || tag.starts_with(b"<Array");
        if !is_array {
            continue;
        }
        let content = element_content(text, start, tag)
            .ok_or_else(|| bad("an unterminated field data array".into()))?;
        match attribute(tag, b"Name") {
            Some(b"TimeValue") => {
                snap.time = std::str::from_utf8(content)
                    .ok()
                    .and_then(|s| s.split_whitespace().next()?.parse().ok())
                    .ok_or_else(|| bad("TimeValue is not a number".into()))?;
            }
            Some(b"fluid_names") => {
                let mut name = Vec::new();
                for word in content.split(|b| b.is_ascii_whitespace()) {
                    if word.is_empty() {
                        continue;
                    }
                    let b: u8 = std::str::from_utf8(word)
                        .ok()
                        .and_then(|s| s.parse().ok())
                        .ok_or_else(|| bad("fluid_names is not a list of bytes".into()))?;
                    if b == 0 {
                        snap.fluid_names
                            .push(String::from_utf8_lossy(&name).into_owned());
                        name.clear();
                    } else {
                        name.push(b);
                    }
                }
            }
            _ => {}
        }
    }
    Ok(())
}

/// Fills the arrays the file lacks (`n` points): NaN density, pressure and mass, fluid 0, a kind
/// from the fluid index, no body; marks body particles by their body index. (A missing velocity
/// is zero: [`Projection::apply`].)
fn fill_missing(snap: &mut Snapshot, n: usize, have_kind: bool, have_body: bool) {
    if snap.rho.is_empty() {
        snap.rho.resize(n, f64::NAN);
    }
    if snap.p.is_empty() {
        snap.p.resize(n, f64::NAN);
    }
    if snap.mass.is_empty() {
        snap.mass.resize(n, f64::NAN);
    }
    if snap.fluid.is_empty() {
        snap.fluid.resize(n, 0);
    }
    if !have_kind {
        snap.kind.extend(
            snap.fluid
                .iter()
                .map(|&f| if f < 0 { Kind::Wall } else { Kind::Fluid }),
        );
    }
    if !have_body {
        snap.body.resize(n, -1);
    } else {
        // A body index marks a body particle even where `kind` is older than bodies.
        for (k, &b) in snap.kind.iter_mut().zip(&snap.body) {
            if b >= 0 && *k == Kind::Wall {
                *k = Kind::Body;
            }
        }
    }
}

/// Parses a CSV snapshot (`x,y,vx,vy,rho,p,fluid`, or `x,y,z,vx,vy,vz,rho,p,fluid`) into `snap`
/// and the positions and velocities `(points, velocities)`.
fn parse_csv(
    text: &[u8],
    path: &Path,
    snap: &mut Snapshot,
    (points, velocities): (&mut Vec<DVec3>, &mut Vec<DVec3>),
) -> Result<(), PictureError> {
    let bad = |what: String| PictureError::format(path, what);
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_reader(text);
    let headers = reader
        .byte_headers()
        .map_err(|e| bad(format!("header: {e}")))?
        .clone();
    let find = |name: &str| headers.iter().position(|h| h == name.as_bytes());
    let three = find("z").is_some();
    let column = |name: &str| {
        find(name).ok_or_else(|| {
            bad(format!(
                "no column {name:?} (expected x,y,vx,vy,rho,p,fluid or x,y,z,vx,vy,vz,rho,p,fluid)"
            ))
        })
    };
    let mut names = vec!["x", "y", "z", "vx", "vy", "vz", "rho", "p"];
    if !three {
        names.retain(|n| !n.contains('z'));
    }
    let cols = names
        .iter()
        .map(|n| column(n))
        .collect::<Result<Vec<_>, _>>()?;
    let fluid_col = column("fluid")?;
    let mut record = csv::ByteRecord::new();
    let mut line = 1;
    loop {
        match reader.read_byte_record(&mut record) {
            Ok(false) => break,
            Ok(true) => {}
            Err(e) => return Err(bad(format!("line {}: {e}", line + 1))),
        }
        line += 1;
        // x, y, z, vx, vy, vz, rho, p; z and vz 0 in 2D.
        let mut v = [0.0; 8];
        let slots: &[usize] = if three {
            &[0, 1, 2, 3, 4, 5, 6, 7]
        } else {
            &[0, 1, 3, 4, 6, 7]
        };
        for (k, &c) in cols.iter().enumerate() {
            v[slots[k]] = record
                .get(c)
                .and_then(|s| std::str::from_utf8(s).ok()?.trim().parse().ok())
                .ok_or_else(|| bad(format!("line {line}: column {} is not a number", k + 1)))?;
        }
        let name = record.get(fluid_col).unwrap_or(b"");
        let fluid = match snap.fluid_names.iter().position(|n| n.as_bytes() == name) {
            Some(f) => f,
            None => {
                snap.fluid_names
                    .push(String::from_utf8_lossy(name).into_owned());
                snap.fluid_names.len() - 1
            }
        };
        points.push(DVec3::new(v[0], v[1], v[2]));
        velocities.push(DVec3::new(v[3], v[4], v[5]));
        snap.rho.push(v[6]);
        snap.p.push(v[7]);
        snap.mass.push(f64::NAN);
        snap.fluid.push(fluid as i32);
        snap.kind.push(Kind::Fluid);
        snap.body.push(-1);
    }
    Ok(())
}

/// The decoded values of one `DataArray`.
struct Array<'a> {
    ty: Type,
    data: Values<'a>,
}

enum Values<'a> {
    Binary(&'a [u8]),
    Ascii(Vec<f64>),
}

#[derive(Clone, Copy)]
enum Type {
    F64,
    F32,
    I32,
    I64,
    U8,
}

impl Type {
    fn size(self) -> usize {
        match self {
            Type::F64 | Type::I64 => 8,
            Type::F32 | Type::I32 => 4,
            Type::U8 => 1,
        }
    }
}

impl<'a> Array<'a> {
    fn decode(
        tag: &[u8],
        content: &[u8],
        bytes: &'a mut Vec<u8>,
        cleaned: &mut Vec<u8>,
    ) -> Result<Self, String> {
        let ty = match attribute(tag, b"type") {
            Some(b"Float64") => Type::F64,
            Some(b"Float32") => Type::F32,
            Some(b"Int32") => Type::I32,
            Some(b"Int64") => Type::I64,
            Some(b"UInt8") => Type::U8,
            Some(t) => return Err(format!("unsupported type {}", String::from_utf8_lossy(t))),
            None => return Err("no type".into()),
        };
        match attribute(tag, b"format") {
            Some(b"binary") => {
                // Our writer puts no white space inside the base64; strip any other writer's.
                let encoded = if content.iter().any(u8::is_ascii_whitespace) {
                    cleaned.clear();
                    cleaned.extend(content.iter().copied().filter(|b| !b.is_ascii_whitespace()));
                    &cleaned[..]
                } else {
                    content
                };
                bytes.clear();
                STANDARD
                    .decode_vec(encoded, bytes)
                    .map_err(|e| format!("bad base64: {e}"))?;
                if bytes.len() < 8 {
                    return Err("shorter than its byte count".into());
                }
                let count = u64::from_le_bytes(bytes[..8].try_into().expect("8 bytes")) as usize;
                let data = &bytes[8..];
                if count > data.len() || !count.is_multiple_of(ty.size()) {
                    return Err(format!(
                        "byte count {count} does not fit {} bytes of data",
                        data.len()
                    ));
                }
                Ok(Self {
                    ty,
                    data: Values::Binary(&data[..count]),
                })
            }
            Some(b"ascii") => {
                let values = std::str::from_utf8(content)
                    .map_err(|_| "not text".to_string())?
                    .split_whitespace()
                    .map(|w| w.parse::<f64>().map_err(|_| format!("bad number {w:?}")))
                    .collect::<Result<Vec<_>, _>>()?;
                Ok(Self {
                    ty,
                    data: Values::Ascii(values),
                })
            }
            Some(f) => Err(format!(
                "format {} (expected binary or ascii, inline)",
                String::from_utf8_lossy(f)
            )),
            None => Err("no format".into()),
        }
    }

    fn len(&self) -> usize {
        match &self.data {
            Values::Binary(b) => b.len() / self.ty.size(),
            Values::Ascii(v) => v.len(),
        }
    }

    #[inline]
    fn f64(&self, i: usize) -> f64 {
        match &self.data {
            Values::Ascii(v) => v[i],
            Values::Binary(b) => {
                let s = self.ty.size();
                let w = &b[i * s..(i + 1) * s];
                match self.ty {
                    Type::F64 => f64::from_le_bytes(w.try_into().expect("8 bytes")),
                    Type::F32 => f32::from_le_bytes(w.try_into().expect("4 bytes")) as f64,
                    Type::I32 => i32::from_le_bytes(w.try_into().expect("4 bytes")) as f64,
                    Type::I64 => i64::from_le_bytes(w.try_into().expect("8 bytes")) as f64,
                    Type::U8 => w[0] as f64,
                }
            }
        }
    }

    #[inline]
    fn i64(&self, i: usize) -> i64 {
        match (&self.data, self.ty) {
            (Values::Binary(b), Type::I32) => {
                i32::from_le_bytes(b[4 * i..4 * i + 4].try_into().expect("4 bytes")) as i64
            }
            (Values::Binary(b), Type::I64) => {
                i64::from_le_bytes(b[8 * i..8 * i + 8].try_into().expect("8 bytes"))
            }
            _ => self.f64(i) as i64,
        }
    }
}

/// The first position of `needle` in `hay` at or after `from`.
fn find(hay: &[u8], needle: &[u8], from: usize) -> Option<usize> {
    if from >= hay.len() {
        return None;
    }
    memchr::memmem::find(&hay[from..], needle).map(|i| from + i)
}

/// The tag starting at `start` (`<` … `>` inclusive), or the rest of the text if unterminated.
fn tag_at(text: &[u8], start: usize) -> &[u8] {
    match text[start..].iter().position(|&b| b == b'>') {
        Some(end) => &text[start..start + end + 1],
        None => &text[start..],
    }
}

/// The text between the element's opening `tag` at `start` and its closing tag.
fn element_content<'t>(text: &'t [u8], start: usize, tag: &[u8]) -> Option<&'t [u8]> {
    if tag.ends_with(b"/>") {
        return Some(&[]);
    }
    let name_end = tag
        .iter()
        .position(|b| b.is_ascii_whitespace() || *b == b'>')?;
    let mut close = b"</".to_vec();
    close.extend_from_slice(&tag[1..name_end]);
    let from = start + tag.len();
    let end = find(text, &close, from)?;
    Some(&text[from..end])
}

/// The value of attribute `name` in `tag` (`name="value"`).
fn attribute<'t>(tag: &'t [u8], name: &[u8]) -> Option<&'t [u8]> {
    let mut at = 0;
    while let Some(i) = find(tag, name, at) {
        let before_ok = i > 0 && tag[i - 1].is_ascii_whitespace();
        let rest = &tag[i + name.len()..];
        if before_ok && rest.first() == Some(&b'=') {
            let quote = *rest.get(1)?;
            if quote == b'"' || quote == b'\'' {
                let value = &rest[2..];
                let end = value.iter().position(|&b| b == quote)?;
                return Some(&value[..end]);
            }
        }
        at = i + 1;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn attributes_and_elements() {
        let tag = b"<DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"binary\">";
        assert_eq!(attribute(tag, b"Name"), Some(&b"velocity"[..]));
        assert_eq!(attribute(tag, b"type"), Some(&b"Float64"[..]));
        assert_eq!(attribute(tag, b"Components"), None);
        let text = b"<a><DataArray x=\"1\">12 3</DataArray></a>";
        let start = find(text, b"<DataArray", 0).unwrap();
        let tag = tag_at(text, start);
        assert_eq!(element_content(text, start, tag), Some(&b"12 3"[..]));
    }

    /// Parses a CSV snapshot and reads it on the plane, as the reader does.
    fn csv(text: &[u8], snap: &mut Snapshot) -> Result<(), PictureError> {
        let (mut points, mut vels) = (Vec::new(), Vec::new());
        parse_csv(text, Path::new("s.csv"), snap, (&mut points, &mut vels))?;
        Projection::Plane.apply(&points, &vels, snap, &mut Vec::new());
        Ok(())
    }

    #[test]
    fn csv_snapshot_names_fluids_in_order() {
        let text = b"x,y,vx,vy,rho,p,fluid\n0,0,1,0,1000,5,water\n1,0,0,2,1.2,0,air\n2,0,0,0,1000,1,water\n";
        let mut snap = Snapshot::default();
        csv(text, &mut snap).unwrap();
        assert_eq!(snap.len(), 3);
        assert_eq!(snap.fluid_names, vec!["water", "air"]);
        assert_eq!(snap.fluid, vec![0, 1, 0]);
        assert_eq!(snap.vel[1], DVec2::new(0.0, 2.0));
        let e = csv(b"x,y\n0,0\n", &mut Snapshot::default()).unwrap_err();
        assert!(
            e.to_string().contains("s.csv") && e.to_string().contains("vx"),
            "{e}"
        );
        let e = csv(
            b"x,y,vx,vy,rho,p,fluid\n0,zero,1,0,1000,5,water\n",
            &mut Snapshot::default(),
        )
        .unwrap_err();
        assert!(e.to_string().contains("line 2"), "{e}");
    }

    /// A 3D CSV snapshot reads its z and vz: on the plane vz is the dropped component.
    #[test]
    fn csv_snapshot_in_3d_keeps_z() {
        let text = b"x,y,z,vx,vy,vz,rho,p,fluid\n0,1,2,3,4,5,1000,5,water\n";
        let mut snap = Snapshot::default();
        csv(text, &mut snap).unwrap();
        assert_eq!(snap.pos[0], DVec2::new(0.0, 1.0));
        assert_eq!((snap.vel[0], snap.vel_out[0]), (DVec2::new(3.0, 4.0), 5.0));
        assert_eq!(snap.speed(0), 50f64.sqrt());
        let e = csv(b"x,y,z,vx,vy,rho,p,fluid\n", &mut Snapshot::default()).unwrap_err();
        assert!(e.to_string().contains("vz"), "{e}");
    }
}
