//! `[[body]]`: a rigid body's shape in its body frame ([`BodyShape`]), its pose, mass properties
//! and a motion per degree of freedom. In the file the shape is one key of the body's table
//! (`wedge = { ... }`); exactly one must be given. A 3D body is a `box`, `sphere`, `cylinder` or
//! `cone`, given in the body frame as a 3D region is in the world, or a `mesh`: a closed triangle
//! mesh from an STL file, whose coordinates (times `scale`) are the body frame, so that the file's
//! origin is the reference point placed at `position` (as a solid's body-frame origin is; not the
//! mesh's centroid). A relative `mesh.file` is resolved against the case file's directory when the
//! case is read, and the resolved case holds the absolute path; a case not read from a file (a
//! built-in case, or text parsed directly) needs an absolute path.

use crate::coords::Coords;
use crate::error::CaseError;
use crate::mesh::Mesh;
use crate::mesh_solid::MeshSolid;
use crate::schema::{Case, Cone, Cylinder, Rect, Sphere};
use airwater_core::Real;
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::sync::Arc;

/// The shape keys of a `[[body]]` table, in the order they are written.
const SHAPE_KEYS: [&str; 11] = [
    "polygon",
    "circle",
    "rectangle",
    "wedge",
    "catamaran",
    "box",
    "sphere",
    "cylinder",
    "cone",
    "mesh",
    "extrude",
];

/// `[[body]]`: a rigid body of boundary particles moved by the fluids. Exactly one shape key; the
/// shape is given in the body frame, whose origin (the reference point) is placed at `position` and
/// turned by `angle_deg`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "BodyTable", into = "BodyTable")]
pub struct BodySpec {
    /// Name, in `bodies.csv` and messages.
    pub name: String,
    /// The shape, in the body frame.
    pub shape: BodyShape,
    /// Where the reference point starts \[m\] (2 or 3 numbers).
    pub position: Coords,
    /// Initial angle, counter-clockwise \[degrees\].
    pub angle_deg: Real,
    /// Mass per metre [kg/m] (or give `density`).
    pub mass: Option<Real>,
    /// Density [kg/m³]: mass = density × area (or give `mass`).
    pub density: Option<Real>,
    /// Centre of mass in the body frame \[m\] (default: the shape's centroid; 2D only).
    pub center_of_mass: Option<[Real; 2]>,
    /// Moment of inertia about the centre of mass [kg m²/m] (default: uniform density).
    pub inertia: Option<Real>,
    /// Initial velocity of the centre of mass on free degrees of freedom [m/s] (2 or 3 numbers).
    pub velocity: Coords,
    /// Initial angular velocity when the rotation is free [rad/s].
    pub angular_velocity: Real,
    /// Motion of each degree of freedom.
    pub motion: MotionSpec,
}

/// A body's shape in its body frame: the key of the `[[body]]` table that gives it.
#[derive(Clone, Debug, PartialEq)]
pub enum BodyShape {
    /// `polygon`: a closed polygon, vertices in the body frame \[m\] (the last may repeat the first).
    Polygon(Vec<[Real; 2]>),
    /// `circle`: a circle centred on the reference point.
    Circle(BodyCircle),
    /// `rectangle`: a rectangle centred on the reference point.
    Rectangle(BodyRectangle),
    /// `wedge`: a symmetric wedge, keel on the reference point, pointing down.
    Wedge(WedgeSpec),
    /// `catamaran`: a catamaran section, the reference point midway between the keels at keel level.
    Catamaran(CatamaranSpec),
    /// `box` (3D): corners in the body frame.
    Box(Rect),
    /// `sphere` (3D): centre in the body frame.
    Sphere(Sphere),
    /// `cylinder` (3D): base and axis in the body frame.
    Cylinder(Cylinder),
    /// `cone` (3D): apex and axis in the body frame.
    Cone(Cone),
    /// `mesh` (3D): a closed triangle mesh from an STL file, its coordinates the body frame.
    Mesh(MeshSpec),
    /// `extrude` (3D): a 2D shape swept along y ([`ExtrudeSpec`]).
    Extrude(ExtrudeSpec),
}

impl BodySpec {
    /// A 3D body's solid in its body frame (`None` for a 2D shape, or sizes validation refuses).
    pub fn solid(&self) -> Option<crate::solids::Solid> {
        crate::validate::body_solid(&self.shape)?.ok()
    }

    /// A 3D body's mass \[kg\]: `mass`, else `density` × its solid's volume (`None` for a 2D shape).
    pub fn mass_3d(&self) -> Option<Real> {
        let volume = self.solid()?.mass_properties().volume;
        Some(self.mass.unwrap_or(self.density.unwrap_or(0.0) * volume))
    }
}

impl BodyShape {
    /// The key that gives the shape (`"wedge"`).
    pub fn key(&self) -> &'static str {
        let i = match self {
            BodyShape::Polygon(_) => 0,
            BodyShape::Circle(_) => 1,
            BodyShape::Rectangle(_) => 2,
            BodyShape::Wedge(_) => 3,
            BodyShape::Catamaran(_) => 4,
            BodyShape::Box(_) => 5,
            BodyShape::Sphere(_) => 6,
            BodyShape::Cylinder(_) => 7,
            BodyShape::Cone(_) => 8,
            BodyShape::Mesh(_) => 9,
            BodyShape::Extrude(_) => 10,
        };
        SHAPE_KEYS[i]
    }
}

/// A `[[body]]` table as written: the shape one of five optional keys.
#[derive(Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct BodyTable {
    name: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    polygon: Option<Vec<[Real; 2]>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    circle: Option<BodyCircle>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    rectangle: Option<BodyRectangle>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    wedge: Option<WedgeSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    catamaran: Option<CatamaranSpec>,
    #[serde(default, rename = "box", skip_serializing_if = "Option::is_none")]
    r#box: Option<Rect>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    sphere: Option<Sphere>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    cylinder: Option<Cylinder>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    cone: Option<Cone>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    mesh: Option<MeshSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    extrude: Option<ExtrudeSpec>,
    position: Coords,
    #[serde(default)]
    angle_deg: Real,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    mass: Option<Real>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    density: Option<Real>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    center_of_mass: Option<[Real; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    inertia: Option<Real>,
    #[serde(default = "crate::schema::zero_velocity")]
    velocity: Coords,
    #[serde(default)]
    angular_velocity: Real,
    #[serde(default)]
    motion: MotionSpec,
}

impl TryFrom<BodyTable> for BodySpec {
    type Error = String;

    fn try_from(t: BodyTable) -> Result<Self, String> {
        let mut shapes: Vec<BodyShape> = [
            t.polygon.map(BodyShape::Polygon),
            t.circle.map(BodyShape::Circle),
            t.rectangle.map(BodyShape::Rectangle),
            t.wedge.map(BodyShape::Wedge),
            t.catamaran.map(BodyShape::Catamaran),
            t.r#box.map(BodyShape::Box),
            t.sphere.map(BodyShape::Sphere),
            t.cylinder.map(BodyShape::Cylinder),
            t.cone.map(BodyShape::Cone),
            t.mesh.map(BodyShape::Mesh),
            t.extrude.map(BodyShape::Extrude),
        ]
        .into_iter()
        .flatten()
        .collect();
        let keys: Vec<String> = shapes.iter().map(|s| format!("`{}`", s.key())).collect();
        let one_of = "give exactly one shape: `polygon`, `circle`, `rectangle`, `wedge` or \
                      `catamaran` (2D); `box`, `sphere`, `cylinder`, `cone`, `mesh` or `extrude` (3D)";
        let shape = match shapes.len() {
            0 => return Err(format!("{one_of}; the body has none")),
            1 => shapes.remove(0),
            _ => return Err(format!("{one_of}; the body has {}", keys.join(" and "))),
        };
        Ok(BodySpec {
            name: t.name,
            shape,
            position: t.position,
            angle_deg: t.angle_deg,
            mass: t.mass,
            density: t.density,
            center_of_mass: t.center_of_mass,
            inertia: t.inertia,
            velocity: t.velocity,
            angular_velocity: t.angular_velocity,
            motion: t.motion,
        })
    }
}

impl From<BodySpec> for BodyTable {
    fn from(b: BodySpec) -> Self {
        let mut t = BodyTable {
            name: b.name,
            polygon: None,
            circle: None,
            rectangle: None,
            wedge: None,
            catamaran: None,
            r#box: None,
            sphere: None,
            cylinder: None,
            cone: None,
            mesh: None,
            extrude: None,
            position: b.position,
            angle_deg: b.angle_deg,
            mass: b.mass,
            density: b.density,
            center_of_mass: b.center_of_mass,
            inertia: b.inertia,
            velocity: b.velocity,
            angular_velocity: b.angular_velocity,
            motion: b.motion,
        };
        match b.shape {
            BodyShape::Polygon(p) => t.polygon = Some(p),
            BodyShape::Circle(c) => t.circle = Some(c),
            BodyShape::Rectangle(r) => t.rectangle = Some(r),
            BodyShape::Wedge(w) => t.wedge = Some(w),
            BodyShape::Catamaran(c) => t.catamaran = Some(c),
            BodyShape::Box(b) => t.r#box = Some(b),
            BodyShape::Sphere(b) => t.sphere = Some(b),
            BodyShape::Cylinder(b) => t.cylinder = Some(b),
            BodyShape::Cone(b) => t.cone = Some(b),
            BodyShape::Mesh(m) => t.mesh = Some(m),
            BodyShape::Extrude(e) => t.extrude = Some(e),
        }
        t
    }
}

/// `body.mesh` (3D): `{ file = "hull.stl", scale = 1.0 }`, a closed, outward triangle mesh (ASCII or
/// binary STL) whose coordinates times `scale` are the body frame \[m\] (see the module doc).
#[derive(Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshSpec {
    /// The STL file; a relative path is resolved against the case file's directory.
    pub file: String,
    /// Metres per unit of the file's coordinates (0.001 for a file in millimetres).
    #[serde(default = "unit_scale")]
    pub scale: Real,
    /// The mesh read from `file` and scaled, once the case is read.
    #[serde(skip)]
    solid: Option<Arc<MeshSolid>>,
}

fn unit_scale() -> Real {
    1.0
}

impl MeshSpec {
    /// The solid read from the file, in the body frame (an error before the case is read).
    pub fn solid(&self) -> Result<Arc<MeshSolid>, String> {
        self.solid
            .clone()
            .ok_or_else(|| format!("the mesh {} has not been read", self.file))
    }

    /// Resolves `file` against `dir` (the case file's directory), reads, checks and scales the
    /// mesh; an error names the key under `mesh` it is at.
    fn read(&mut self, dir: Option<&Path>) -> Result<(), (&'static str, String)> {
        if !(self.scale > 0.0 && self.scale.is_finite()) {
            return Err((
                "scale",
                format!("must be a positive, finite number, got {}", self.scale),
            ));
        }
        let path = Path::new(&self.file);
        let path = match dir {
            _ if path.is_absolute() => path.to_path_buf(),
            Some(dir) => std::path::absolute(dir.join(path))
                .map_err(|e| ("file", format!("cannot resolve {}: {e}", self.file)))?,
            None => {
                return Err((
                    "file",
                    format!(
                        "`{}` is a relative path, resolved against the case file's directory,                          but this case was not read from a file: give an absolute path",
                        self.file
                    ),
                ));
            }
        };
        self.file = path.to_string_lossy().into_owned();
        let mut mesh = Mesh::read(&path).map_err(|e| ("file", e))?;
        for v in &mut mesh.vertices {
            *v *= self.scale;
        }
        self.solid = Some(Arc::new(MeshSolid::new(mesh)));
        Ok(())
    }
}

impl PartialEq for MeshSpec {
    fn eq(&self, other: &Self) -> bool {
        (&self.file, self.scale) == (&other.file, other.scale)
    }
}

impl std::fmt::Debug for MeshSpec {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MeshSpec")
            .field("file", &self.file)
            .field("scale", &self.scale)
            .finish()
    }
}

/// Reads the STL file of each `mesh` body of a 3D case, a relative path against `dir` (the case
/// file's directory, `None` for a case not read from a file); an error names `origin` and the key.
pub(crate) fn read_meshes(
    case: &mut Case,
    origin: &str,
    dir: Option<&Path>,
) -> Result<(), CaseError> {
    if case.dimension() != 3 {
        // A 2D case's `mesh` is refused as a 3D shape by validation.
        return Ok(());
    }
    for (i, b) in case.bodies.iter_mut().enumerate() {
        if let BodyShape::Mesh(m) = &mut b.shape {
            m.read(dir)
                .map_err(|(key, e)| CaseError::at(origin, format!("body[{i}].mesh.{key}"), e))?;
        }
    }
    Ok(())
}

/// `body.circle`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyCircle {
    /// Radius \[m\].
    pub radius: Real,
}

/// `body.rectangle`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyRectangle {
    /// Width \[m\].
    pub width: Real,
    /// Height \[m\].
    pub height: Real,
}

/// `body.wedge`: faces rising at the deadrise angle from the keel to the chines at `±breadth/2`,
/// vertical sides above them up to `height`, a flat top.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WedgeSpec {
    /// Deadrise angle β, the faces' angle to the horizontal \[degrees\].
    pub deadrise_deg: Real,
    /// Breadth between the chines \[m\].
    pub breadth: Real,
    /// Height from the keel to the top \[m\].
    pub height: Real,
}

/// `body.catamaran`: two side hulls (V bottoms with a keel each) joined by a wet deck (flat, or a
/// shallow V), a deck structure above it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CatamaranSpec {
    /// Overall breadth \[m\].
    pub beam: Real,
    /// Depth of the side hulls below the wet deck: keel to wet deck \[m\].
    pub hull_depth: Real,
    /// Width of each side hull \[m\].
    pub hull_width: Real,
    /// Height of the structure above the wet deck \[m\].
    pub deck_height: Real,
    /// Deadrise of the side hulls' bottoms \[degrees\].
    #[serde(default = "default_hull_deadrise")]
    pub hull_deadrise_deg: Real,
    /// Deadrise of the wet deck (0: flat; a shallow V peaks at the centre) \[degrees\].
    #[serde(default)]
    pub deck_deadrise_deg: Real,
}

fn default_hull_deadrise() -> Real {
    30.0
}

/// `body.motion`: `"free"`, `"fixed"`, or a prescribed velocity table for each of `x`, `y` and
/// `rotation`: `{ velocity = v }`, `{ sine = { amplitude, omega, phase } }` (`A sin(ωt + φ)`), or
/// `{ table = [[t, v], ...] }` (linear in between, constant beyond); rad/s for the rotation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotionSpec {
    /// Horizontal motion of the centre of mass.
    #[serde(default)]
    pub x: DofMotion,
    /// Motion of the centre of mass along y (vertical in 2D).
    #[serde(default)]
    pub y: DofMotion,
    /// Motion along z (3D only; free when not given).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub z: Option<DofMotion>,
    /// Rotation about the centre of mass.
    #[serde(default)]
    pub rotation: DofMotion,
}

impl Default for MotionSpec {
    fn default() -> Self {
        Self {
            x: DofMotion::Mode(DofMode::Free),
            y: DofMotion::Mode(DofMode::Free),
            z: None,
            rotation: DofMotion::Mode(DofMode::Free),
        }
    }
}

/// One degree of freedom's motion.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum DofMotion {
    /// `"free"` or `"fixed"`.
    Mode(DofMode),
    /// A prescribed velocity.
    Prescribed(Prescribed),
}

impl Default for DofMotion {
    fn default() -> Self {
        Self::Mode(DofMode::Free)
    }
}

/// `"free"` or `"fixed"`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DofMode {
    /// Moved by the fluids and gravity.
    Free,
    /// Held.
    Fixed,
}

/// A prescribed velocity: exactly one key.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Prescribed {
    /// A constant velocity [m/s or rad/s].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<Real>,
    /// `A sin(ωt + φ)`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sine: Option<Sine>,
    /// `(t, v)` pairs [s, m/s or rad/s].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub table: Option<Vec<[Real; 2]>>,
}

/// `{ amplitude, omega, phase }`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sine {
    /// Amplitude [m/s or rad/s].
    pub amplitude: Real,
    /// Angular frequency [rad/s].
    pub omega: Real,
    /// Phase \[rad\].
    #[serde(default)]
    pub phase: Real,
}

impl<'de> Deserialize<'de> for DofMotion {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = DofMotion;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str(
                    "\"free\", \"fixed\", or a prescribed velocity { velocity = v }, \
                     { sine = { amplitude, omega, phase } } or { table = [[t, v], ...] }",
                )
            }
            fn visit_str<E: serde::de::Error>(self, s: &str) -> Result<DofMotion, E> {
                match s {
                    "free" => Ok(DofMotion::Mode(DofMode::Free)),
                    "fixed" => Ok(DofMotion::Mode(DofMode::Fixed)),
                    other => Err(E::invalid_value(serde::de::Unexpected::Str(other), &self)),
                }
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                map: A,
            ) -> Result<DofMotion, A::Error> {
                Prescribed::deserialize(serde::de::value::MapAccessDeserializer::new(map))
                    .map(DofMotion::Prescribed)
            }
        }
        d.deserialize_any(V)
    }
}

/// `body.extrude` (3D): `{ wedge = { ... }, length = 0.4 }`, one 2D body shape (`polygon`,
/// `circle`, `rectangle`, `wedge` or `catamaran`, as in 2D) whose plane is the x–z plane of the
/// body frame (its up, y in 2D, is z), swept along y over `length` \[m\] centred on the reference
/// point: a hull section as a 3D body ([`crate::extrude::prism`]). In a domain periodic along y a
/// body longer than the span crosses the seam, and what lies beyond the faces is left out.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExtrudeSpec {
    /// A polygon section.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub polygon: Option<Vec<[Real; 2]>>,
    /// A circle section.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub circle: Option<BodyCircle>,
    /// A rectangle section.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rectangle: Option<BodyRectangle>,
    /// A wedge section.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wedge: Option<WedgeSpec>,
    /// A catamaran section.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub catamaran: Option<CatamaranSpec>,
    /// The length along y \[m\].
    pub length: Real,
}

/// Sides of the polygon a circular section is extruded as.
const CIRCLE_SIDES: usize = 128;

impl ExtrudeSpec {
    /// The section as a 2D body shape (exactly one must be given).
    pub fn section(&self) -> Result<BodyShape, String> {
        let mut given: Vec<BodyShape> = [
            self.polygon.clone().map(BodyShape::Polygon),
            self.circle.clone().map(BodyShape::Circle),
            self.rectangle.clone().map(BodyShape::Rectangle),
            self.wedge.clone().map(BodyShape::Wedge),
            self.catamaran.clone().map(BodyShape::Catamaran),
        ]
        .into_iter()
        .flatten()
        .collect();
        if given.len() != 1 {
            return Err(format!(
                "give exactly one section: `polygon`, `circle`, `rectangle`, `wedge` or `catamaran` (and `length`); got {}",
                given.len()
            ));
        }
        Ok(given.remove(0))
    }

    /// The extruded solid in the body frame: the prism of the section's outline (a circle as a
    /// polygon of 128 sides, `CIRCLE_SIDES`).
    pub fn solid(&self) -> Result<crate::solids::Solid, String> {
        if !(self.length > 0.0 && self.length.is_finite()) {
            return Err(format!(
                "`length` must be a positive, finite number, got {}",
                self.length
            ));
        }
        let outline = crate::hulls::Outline::of_shape(&self.section()?);
        let points: Vec<glam::DVec2> = match &outline {
            crate::hulls::Outline::Polygon(p) => p.clone(),
            crate::hulls::Outline::Circle(r) => (0..CIRCLE_SIDES)
                .map(|i| {
                    glam::DVec2::from_angle(
                        std::f64::consts::TAU * i as Real / CIRCLE_SIDES as Real,
                    ) * *r
                })
                .collect(),
        };
        let mesh = crate::extrude::prism(&points, self.length)?;
        Ok(crate::solids::Solid::Mesh(Arc::new(MeshSolid::new(mesh))))
    }
}
