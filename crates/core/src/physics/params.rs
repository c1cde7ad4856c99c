//! What the passes read: the force parameters resolved from the case, and the state of one
//! evaluation ([`PassInput`]).

use super::body_force::BodyForce;
use super::fluid_constants::FluidConstants;
use super::momentum::PressureReference;
use super::viscosity::ViscosityPairs;
use crate::kernel::WendlandC2;
use crate::math::{Real, Vec2, Vector};
use crate::neighbours::{CellGrid, NeighbourLists};
use crate::particles::{BoundaryParticles, FluidParticles};

/// Parameters of the force terms, resolved from the case.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(bound = "")]
pub struct PhysicsParams<V: Vector = Vec2> {
    /// Artificial viscosity α.
    pub alpha: Real,
    /// The pairs α acts on.
    pub viscosity_pairs: ViscosityPairs,
    /// Interface coefficient ε.
    pub epsilon: Real,
    /// Gravity and other body forces.
    pub body_force: BodyForce<V>,
    /// β: fluid spacing / boundary particle spacing.
    pub beta: Real,
    /// Volume of a boundary particle \[m²\] ([`super::boundary_force::boundary_volume`]).
    pub boundary_volume: Real,
    /// Mass of a boundary particle, `ρ_max V_k` [kg/m] ([`super::boundary_force::boundary_mass`]).
    pub boundary_mass: Real,
    /// Boundary particles also enter the pressure term (the band, see [`super::boundary_force`]).
    pub wall_pressure: bool,
    /// Smoothing length of the boundary force's hard core \[m\] (its range is twice this); 0 for none
    /// ([`super::boundary_force::core_h`]).
    pub core_h: Real,
    /// The uniform pressure the pressure term (fluid pairs and the band) subtracts (see
    /// [`super::momentum`]); only with `wall_pressure`, which holds fluid in tension beside a wall.
    pub pressure_reference: PressureReference,
    /// The tension margin `m` of `pressure_reference = "below-background"`: the reference is
    /// `(1 − m) P_bg` ([`super::momentum`]).
    pub tension_margin: Real,
    /// The band's mirror images carry the fluid's pressure and velocity interpolated at their
    /// mirror points ([`super::mirror_pass`]), not those of the fluid particle that sees them; only
    /// with `wall_pressure`.
    pub wall_interpolation: bool,
    /// The band's images in the continuity of a liquid's particle carry its velocity continued to
    /// their mirror points by its own velocity gradient
    /// ([`super::continuity::continued_image_velocity`]), not the plain mirror `2 v_k − v_a`; only
    /// with `wall_pressure`, and where no interpolated image (`wall_interpolation`) is there. A
    /// gas keeps the mirror: its velocity beside a body is not smooth on the particle scale, and
    /// continued, the piston's air left its tube at 0.106 s.
    #[serde(default)]
    pub wall_velocity_gradient: bool,
    /// Density diffusion δ ([`super::continuity`]); 0 for none.
    pub density_diffusion: Real,
    /// The shifting coefficient `A` of the gas ([`super::shifting_pass`]); 0 for none.
    #[serde(default)]
    pub shifting: Real,
    /// The void closure's coefficient `C` ([`super::void_closure`]); 0 for none.
    #[serde(default)]
    pub void_closure: Real,
    /// The artificial viscosity `α_w` of the band's pairs with a liquid's particles
    /// ([`super::boundary_force`]); 0 for none.
    #[serde(default)]
    pub wall_viscosity: Real,
}

impl<V: Vector> PhysicsParams<V> {
    /// The band's volume per boundary particle in the pressure term: the boundary volume with the
    /// band, 0 without \[m²\].
    pub fn boundary_volume_band(&self) -> Real {
        if self.wall_pressure {
            self.boundary_volume
        } else {
            0.0
        }
    }
}

/// Everything a pass reads.
pub struct PassInput<'a, V: Vector = Vec2> {
    /// The kernel.
    pub kernel: WendlandC2,
    /// Force parameters.
    pub params: &'a PhysicsParams<V>,
    /// Per fluid.
    pub fluids: &'a [FluidConstants<V>],
    /// The cell grid, sorted at positions within half the lists' skin of the current ones (see
    /// [`crate::neighbours`]).
    pub grid: &'a CellGrid<V>,
    /// Fluid particles (sorted by cell).
    pub particles: &'a FluidParticles<V>,
    /// Volume `m/ρ` of every fluid particle at its current density \[m²\].
    pub volume: &'a [Real],
    /// The fluid neighbours of every fluid particle within the support plus the skin at the last
    /// sort: a superset of the current neighbours (the loops give the pairs beyond the support no
    /// term).
    pub neighbours: &'a NeighbourLists,
    /// Boundary particles.
    pub boundary: &'a BoundaryParticles<V>,
    /// The fluid at each boundary particle's mirror image ([`super::mirror_pass`]).
    pub mirror: &'a MirrorFields<V>,
}

/// The fluid's pressure and velocity at the mirror image of every boundary particle (see
/// [`super::mirror_pass`]); `p` is NaN where a particle has none (then the fluid particle's own are
/// used). Empty without `physics.wall_interpolation` (56 bytes a boundary particle saved).
#[derive(Clone, Debug, Default)]
pub struct MirrorFields<V: Vector = Vec2> {
    /// Absolute pressure at the mirror point \[Pa\].
    pub p: Vec<Real>,
    /// The mirror image's velocity: the fluid's at the mirror point, reflected across the line [m/s].
    pub v: Vec<V>,
    /// From the mirror point to the boundary particle \[m\].
    pub r: Vec<V>,
}

impl<V: Vector> MirrorFields<V> {
    /// The interpolated image of boundary particle `k`, `(p, v, r)`, where it has one.
    #[inline(always)]
    pub fn image(&self, k: usize) -> Option<(Real, V, V)> {
        let p = *self.p.get(k)?;
        (!p.is_nan()).then(|| (p, self.v[k], self.r[k]))
    }
}
