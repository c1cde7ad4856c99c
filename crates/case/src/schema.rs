//! The case file's schema, version 1 (documented in README.md and `docs/`): serde structs with
//! `deny_unknown_fields` everywhere. The table and key names are a public interface.
//!
//! A few defaults depend on other keys, so they are `Option`s that [`Case::resolved`] fills in:
//! `physics.background_pressure` (`"auto"`: [`airwater_core::math::P_ATM`] when any fluid is adiabatic, else 0),
//! `fluid[i].gamma` (7 for Tait, 1.4 for adiabatic), `fluid[i].reference_pressure` (adiabatic: [`airwater_core::math::P_ATM`]),
//! `fluid[i].wall_strength` ([`Case::default_wall_strength`]), `physics.density_diffusion`
//! ([`Physics::density_diffusion`]) and `run.settle_time` / `run.settle_damping` ([`crate::balance::default_settling`]).
//! A parsed [`Case`] always has them filled, so [`Case::to_toml`] writes every value the run used
//! (the defaults: `defaults.rs`).
//!
//! Bodies (`[[body]]`): [`BodySpec`], in `body.rs`.

use crate::body::BodySpec;
pub use crate::coords::Coords;
use airwater_core::Real;
use airwater_core::physics::viscosity::ViscosityPairs as CorePairs;
use serde::{Deserialize, Serialize};

/// The schema version this crate reads and writes.
pub const VERSION: i64 = 1;

/// A case: everything a run needs, SI units throughout.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// Schema version, must be 1.
    pub version: i64,
    /// Short name (`out/<name>` by default).
    pub name: String,
    /// One line, shown by `airwater cases`.
    #[serde(default)]
    pub description: String,
    /// The box everything must lie in.
    pub domain: Domain,
    /// Lattice spacing and kernel.
    pub resolution: Resolution,
    /// Time span and stepping.
    pub run: Run,
    /// What the run writes.
    #[serde(default)]
    pub output: Output,
    /// Body forces and force-term options.
    #[serde(default)]
    pub physics: Physics,
    /// The fluids (`[[fluid]]`).
    #[serde(rename = "fluid", default)]
    pub fluids: Vec<FluidSpec>,
    /// Regions filled with fluid (`[[region]]`); later regions override earlier ones.
    #[serde(rename = "region", default)]
    pub regions: Vec<Region>,
    /// Walls of boundary force particles (`[[wall]]`).
    #[serde(rename = "wall", default, skip_serializing_if = "Vec::is_empty")]
    pub walls: Vec<Wall>,
    /// Rigid bodies (`[[body]]`).
    #[serde(rename = "body", default, skip_serializing_if = "Vec::is_empty")]
    pub bodies: Vec<BodySpec>,
    /// Pressure probes (`[[probe]]`).
    #[serde(rename = "probe", default, skip_serializing_if = "Vec::is_empty")]
    pub probes: Vec<Probe>,
}

/// `[domain]`: the axis-aligned box everything must stay in \[m\], and the axes along which it
/// repeats.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Domain {
    /// Lower corner \[m\].
    pub min: Coords,
    /// Upper corner \[m\].
    pub max: Coords,
    /// The axes along which the domain is periodic: what leaves through one face comes in
    /// through the other, and particles near a face see those near the other
    /// (`airwater_core::simulation`'s halos). Walls, regions and bodies may span the seam.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub periodic: Vec<Axis>,
}

/// An axis of the domain.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Axis {
    /// x.
    X,
    /// y.
    Y,
    /// z (3D only).
    Z,
}

impl Axis {
    /// The axis's index (x 0, y 1, z 2).
    pub fn index(self) -> usize {
        self as usize
    }
}

impl Domain {
    /// The domain's box.
    pub fn rect(&self) -> Rect {
        Rect {
            min: self.min,
            max: self.max,
        }
    }

    /// The box walls and bodies must lie in: the domain, one period wider on each side of every
    /// periodic axis (a wall or a body may be drawn across the seam; what lies beyond a periodic
    /// face is left out of the build).
    pub fn outer(&self) -> (Coords, Coords) {
        let (mut lo, mut hi) = (self.min, self.max);
        for a in &self.periodic {
            let i = a.index();
            let span = self.max[i] - self.min[i];
            lo = lo.with(i, self.min[i] - span);
            hi = hi.with(i, self.max[i] + span);
        }
        (lo, hi)
    }

    /// Whether each axis (x, y, z) is periodic.
    pub fn periodic_axes(&self) -> [bool; 3] {
        let mut axes = [false; 3];
        for a in &self.periodic {
            axes[a.index()] = true;
        }
        axes
    }
}

/// `[resolution]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Resolution {
    /// Fluid lattice spacing dx \[m\].
    pub dx: Real,
    /// Smoothing length over spacing, h/dx.
    #[serde(default = "default_h_over_dx")]
    pub h_over_dx: Real,
    /// β: fluid spacing over boundary-particle spacing (≥ 1).
    #[serde(default = "default_boundary_ratio")]
    pub boundary_ratio: Real,
    /// Which fluids start relaxed off the square lattice ([`airwater_core::relax`]).
    #[serde(default)]
    pub relax: Relax,
}

/// `resolution.relax`: whose particles start relaxed off the square lattice
/// (`airwater_core::relax`: the interior of each such fluid, away from other fluids and free
/// surfaces; with the wall band only, `physics.wall_pressure`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Relax {
    /// Every fluid stays on the lattice.
    #[serde(rename = "none")]
    Nothing,
    /// The gases (adiabatic fluids); the liquids stay on the lattice.
    #[default]
    Gas,
}

/// `[run]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Run {
    /// Simulated time to reach \[s\].
    pub end_time: Real,
    /// Interval of snapshots and series \[s\].
    pub output_interval: Real,
    /// Courant number.
    #[serde(default = "default_cfl")]
    pub cfl: Real,
    /// Damped settling before t = 0 \[s\]; `None` until resolved by
    /// [`crate::balance::default_settling`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settle_time: Option<Real>,
    /// Velocity damping rate while settling [1/s]; `None` until resolved by
    /// [`crate::balance::default_settling`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settle_damping: Option<Real>,
    /// A time step below this fraction of the first one stops the run.
    #[serde(default = "default_dt_floor_fraction")]
    pub dt_floor_fraction: Real,
    /// Simulated time between checkpoints (`DIR/checkpoint.bin`) \[s\]; 0 (the default): one at
    /// every output time. There is always one at the end, on an interrupt and on a failure.
    #[serde(default)]
    pub checkpoint_interval: Real,
    /// A fluid particle crossing a boundary line stops the run (status `failed`); `false` only
    /// counts the crossings (`diagnostics.csv`).
    #[serde(default = "default_true")]
    pub stop_on_crossing: bool,
}

/// `[output]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Output {
    /// Snapshot format.
    #[serde(default)]
    pub snapshots: Snapshots,
    /// Interval of `bodies.csv` rows \[s\] (`None`: the output interval).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub body_interval: Option<Real>,
}

impl Default for Output {
    fn default() -> Self {
        Self {
            snapshots: Snapshots::Vtu,
            body_interval: None,
        }
    }
}

/// `output.snapshots`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Snapshots {
    /// VTU files and a PVD collection (ParaView).
    #[default]
    Vtu,
    /// CSV files `x,y,vx,vy,rho,p,fluid`.
    Csv,
    /// No snapshots.
    None,
}

/// `[physics]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Physics {
    /// Gravity [m/s²] (default `[0, −9.81]` in 2D, `[0, 0, −9.81]` in 3D).
    #[serde(default = "default_gravity")]
    pub gravity: Coords,
    /// Background pressure P_bg added to every fluid \[Pa\]; `None` is `"auto"`.
    #[serde(default, with = "auto_or_number")]
    pub background_pressure: Option<Real>,
    /// Artificial viscosity α.
    #[serde(default = "default_viscosity_alpha")]
    pub viscosity_alpha: Real,
    /// Which pairs the artificial viscosity acts on.
    #[serde(default)]
    pub viscosity_pairs: ViscosityPairs,
    /// Interface coefficient ε, default 0.04: from 0.03 on the rising bubble stays
    /// one cap, and 0.04 is the largest value the still tank with air allows (see airwater-core's
    /// `physics::momentum`).
    #[serde(default = "default_interface_epsilon")]
    pub interface_epsilon: Real,
    /// Optional central force `−Ω² (r − center)` per unit mass.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub central_force: Option<CentralForce>,
    /// Boundary particles also enter the pressure term (ours; see airwater-core's boundary_force).
    #[serde(default = "default_true")]
    pub wall_pressure: bool,
    /// The uniform pressure the pressure term subtracts: `"background-gas-difference"` (the
    /// background, a gas particle below it taking the difference form `P_b − P_a`; default),
    /// `"background-or-gas-minimum"` (the background, or the least pressure of the air where that
    /// is lower: no air in tension), `"below-background"` (the constant `(1 − tension_margin) P_bg`
    /// where a gas is present), `"background-or-gas-mean"` (the background or the air's mean
    /// pressure), `"background"` (gauge pressures), `"minimum"` (the least pressure of all
    /// particles), `"background-or-minimum"` (the lower of the background and that) or
    /// `"absolute"` (none) (only with `wall_pressure`; see airwater-core's `physics::momentum`).
    #[serde(default)]
    pub pressure_reference: airwater_core::physics::momentum::PressureReference,
    /// The tension margin `m` of `pressure_reference = "below-background"` (unused otherwise), from
    /// 0 to 1: the reference is `(1 − m) P_bg`, and a gas is in tension only below it; default 0.1.
    #[serde(default = "default_tension_margin")]
    pub tension_margin: Real,
    /// The wall band's mirror images carry the fluid's pressure and velocity interpolated at their
    /// mirror points, not the seeing particle's own (ours; only with `wall_pressure`; see
    /// airwater-core's `physics::mirror_pass`).
    #[serde(default)]
    pub wall_interpolation: bool,
    /// The band's images in a liquid's continuity carry the liquid particle's own velocity
    /// continued to their mirror points by its velocity gradient, not the plain mirror (ours; only
    /// with `wall_pressure`; a gas keeps the mirror; see airwater-core's
    /// `physics::continuity::continued_image_velocity`).
    #[serde(default)]
    pub wall_velocity_gradient: bool,
    /// Density diffusion δ (Molteni & Colagrossi 2009 with the hydrostatic correction of Fourtakas
    /// et al. 2019; same-fluid pairs; 0 for none; see airwater-core's `physics::continuity`);
    /// `None` is the default of [`Physics::density_diffusion`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density_diffusion: Option<Real>,
    /// The gas's shifting coefficient `A` (particle shifting after δ⁺-SPH; default 16, 0 for
    /// none; see airwater-core's `physics::shifting_pass`).
    #[serde(default = "default_shifting")]
    pub shifting: Real,
    /// The void closure's coefficient `C`: the reference pressure's push given back to a particle
    /// beside the air whose support is not full (ours; 0 for none, 1 the default; see
    /// airwater-core's `physics::void_closure`).
    #[serde(default = "default_void_closure")]
    pub void_closure: Real,
    /// The artificial viscosity `α_w` of the wall band's pairs with a liquid's particles: the
    /// viscous term of a fluid pair between the particle and its mirror image, which damps the
    /// sound the liquid's first layer beside a wall or body sends out (ours; default 0, none; see
    /// airwater-core's `physics::boundary_force`).
    #[serde(default = "default_wall_viscosity")]
    pub wall_viscosity: Real,
}

impl Physics {
    /// δ of the density diffusion: as given, else 0.2, or 0 on `pressure_reference = "minimum"`
    /// (the diffusion slowly compacts the particles, and `P − P_min` does not resist a uniform
    /// compression: the still tank's air compressed by 3 % in 1.6 s; see airwater-core's
    /// `physics::continuity`).
    pub fn density_diffusion(&self) -> Real {
        use airwater_core::physics::momentum::PressureReference;
        self.density_diffusion
            .unwrap_or(match self.pressure_reference {
                PressureReference::Minimum => 0.0,
                _ => 0.2,
            })
    }
}

fn default_shifting() -> Real {
    16.0
}

fn default_void_closure() -> Real {
    1.0
}

fn default_wall_viscosity() -> Real {
    0.0
}

fn default_tension_margin() -> Real {
    0.1
}

fn default_true() -> bool {
    true
}

impl Default for Physics {
    fn default() -> Self {
        Self {
            gravity: default_gravity(),
            background_pressure: None,
            viscosity_alpha: default_viscosity_alpha(),
            viscosity_pairs: ViscosityPairs::All,
            interface_epsilon: default_interface_epsilon(),
            central_force: None,
            wall_pressure: true,
            pressure_reference: Default::default(),
            tension_margin: default_tension_margin(),
            wall_interpolation: false,
            wall_velocity_gradient: false,
            density_diffusion: None,
            shifting: default_shifting(),
            void_closure: default_void_closure(),
            wall_viscosity: default_wall_viscosity(),
        }
    }
}

/// `physics.viscosity_pairs`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ViscosityPairs {
    /// Every fluid pair.
    #[default]
    All,
    /// Only pairs of the same fluid.
    SameFluid,
}

impl From<ViscosityPairs> for CorePairs {
    fn from(p: ViscosityPairs) -> Self {
        match p {
            ViscosityPairs::All => CorePairs::All,
            ViscosityPairs::SameFluid => CorePairs::SameFluid,
        }
    }
}

/// `physics.central_force`: acceleration `−Ω² (r − center)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CentralForce {
    /// Centre \[m\].
    pub center: [Real; 2],
    /// Ω [1/s].
    pub omega: Real,
}

/// `[[fluid]]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FluidSpec {
    /// Unique name ("water").
    pub name: String,
    /// Equation of state.
    pub eos: EosKind,
    /// Reference density ρ0 [kg/m³].
    pub rho0: Real,
    /// Reference sound speed c0 [m/s] (Tait only, required there).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sound_speed: Option<Real>,
    /// EOS exponent γ (default 7 for Tait, 1.4 for adiabatic).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gamma: Option<Real>,
    /// Absolute pressure at ρ0 \[Pa\] (adiabatic only, default 101325).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference_pressure: Option<Real>,
    /// Boundary-force strength K [m²/s²] (default: [`Case::default_wall_strength`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall_strength: Option<Real>,
    /// Strength of the boundary force's hard core K_core [m²/s²] (default 10 c0²).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall_core_strength: Option<Real>,
}

/// `fluid[i].eos`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum EosKind {
    /// Tait: `P = P_bg + B((ρ/ρ0)^γ − 1)`, `B = ρ0 c0²/γ`.
    Tait,
    /// Adiabatic ideal gas: `P = P_bg + p_ref((ρ/ρ0)^γ − 1)`.
    Adiabatic,
}

/// `[[region]]`: a shape filled with one fluid.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Region {
    /// Name of the fluid.
    pub fluid: String,
    /// A rectangle.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rectangle: Option<Rect>,
    /// A circle.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub circle: Option<Circle>,
    /// A box (3D) \[m\].
    #[serde(default, rename = "box", skip_serializing_if = "Option::is_none")]
    pub r#box: Option<Rect>,
    /// A sphere (3D) \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sphere: Option<Sphere>,
    /// A cylinder (3D) \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cylinder: Option<Cylinder>,
    /// A cone (3D) \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cone: Option<Cone>,
    /// A polygon (vertices \[m\]; even-odd rule).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub polygon: Option<Vec<[Real; 2]>>,
    /// Initial velocity [m/s].
    #[serde(default = "zero_velocity")]
    pub velocity: Coords,
    /// Velocity gradient G [1/s]: `v = velocity + G·x`, rows `[dvx/dx, dvx/dy]`, `[dvy/dx, dvy/dy]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity_gradient: Option<[[Real; 2]; 2]>,
    /// Gauge pressure added to the region's hydrostatic start \[Pa\] (a pressurised pocket).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub pressure: Real,
    /// Initial gauge pressure `peak (1 − r²/R²)` instead of the hydrostatic one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pressure_paraboloid: Option<Paraboloid>,
}

/// An axis-aligned rectangle or box \[m\] (a region's, a wall's box, the domain).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rect {
    /// Lower corner \[m\].
    pub min: Coords,
    /// Upper corner \[m\].
    pub max: Coords,
}

/// A sphere \[m\] (3D).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sphere {
    /// Centre \[m\].
    pub center: [Real; 3],
    /// Radius \[m\].
    pub radius: Real,
}

/// A solid circular cylinder \[m\] (3D): the disc at `base` swept `length` along `axis`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Cylinder {
    /// Centre of one end \[m\].
    pub base: [Real; 3],
    /// Direction from that end to the other (any length).
    pub axis: [Real; 3],
    /// Length \[m\].
    pub length: Real,
    /// Radius \[m\].
    pub radius: Real,
}

/// A solid circular cone \[m\] (3D): apex, axis from the apex to the base, height and base radius.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Cone {
    /// The apex \[m\].
    pub apex: [Real; 3],
    /// Direction from the apex to the base (any length).
    pub axis: [Real; 3],
    /// Height \[m\].
    pub height: Real,
    /// Radius of the base \[m\].
    pub base_radius: Real,
}

/// A circle \[m\].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Circle {
    /// Centre \[m\].
    pub center: [Real; 2],
    /// Radius \[m\].
    pub radius: Real,
}

/// `region.pressure_paraboloid`: gauge pressure `peak (1 − |x − center|²/radius²)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Paraboloid {
    /// Centre \[m\].
    pub center: [Real; 2],
    /// Radius R \[m\].
    pub radius: Real,
    /// Gauge pressure at the centre \[Pa\].
    pub peak: Real,
}

/// `[[wall]]`: a polyline (`points`, closed when the last point equals the first) or a closed `box`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Wall {
    /// Polyline vertices \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub points: Option<Vec<[Real; 2]>>,
    /// A closed rectangle \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub r#box: Option<Rect>,
}

impl Wall {
    /// The wall as a polyline (a box as a closed counter-clockwise loop) \[m\].
    pub fn polyline(&self) -> Vec<[Real; 2]> {
        match (&self.points, &self.r#box) {
            (Some(p), _) => p.clone(),
            (None, Some(b)) => {
                let (lo, hi) = (b.min, b.max);
                vec![lo.xy(), [hi[0], lo[1]], hi.xy(), [lo[0], hi[1]], lo.xy()]
            }
            (None, None) => Vec::new(),
        }
    }
}

/// `[[probe]]`: a gauge-pressure probe.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Probe {
    /// Column name in `probes.csv`.
    pub name: String,
    /// Position \[m\].
    pub position: Coords,
}

fn is_zero(v: &Real) -> bool {
    *v == 0.0
}
fn default_h_over_dx() -> Real {
    1.6
}
fn default_boundary_ratio() -> Real {
    2.0
}
fn default_cfl() -> Real {
    0.25
}
fn default_dt_floor_fraction() -> Real {
    1e-3
}
fn default_gravity() -> Coords {
    [0.0, -airwater_core::math::G].into()
}
pub(crate) fn zero_velocity() -> Coords {
    [0.0, 0.0].into()
}
fn default_interface_epsilon() -> Real {
    0.04
}
fn default_viscosity_alpha() -> Real {
    0.05
}

/// `"auto"` or a number, for `physics.background_pressure`.
mod auto_or_number {
    use airwater_core::Real;
    use serde::de::{self, Visitor};
    use serde::{Deserializer, Serializer};
    use std::fmt;

    pub fn serialize<S: Serializer>(v: &Option<Real>, s: S) -> Result<S::Ok, S::Error> {
        match v {
            Some(x) => s.serialize_f64(*x),
            None => s.serialize_str("auto"),
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Real>, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = Option<Real>;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("\"auto\" or a pressure in Pa")
            }
            fn visit_str<E: de::Error>(self, s: &str) -> Result<Self::Value, E> {
                if s == "auto" {
                    Ok(None)
                } else {
                    Err(E::invalid_value(de::Unexpected::Str(s), &self))
                }
            }
            fn visit_f64<E: de::Error>(self, x: f64) -> Result<Self::Value, E> {
                Ok(Some(x))
            }
            fn visit_i64<E: de::Error>(self, x: i64) -> Result<Self::Value, E> {
                Ok(Some(x as Real))
            }
            fn visit_u64<E: de::Error>(self, x: u64) -> Result<Self::Value, E> {
                Ok(Some(x as Real))
            }
        }
        d.deserialize_any(V)
    }
}
