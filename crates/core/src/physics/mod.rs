//! The force and density terms, each stated once in its own file, and the passes that evaluate
//! them.
//!
//! Terms (the equation, its source and the default in each file's docs):
//! - [`continuity`]: `dρ/dt` with density diffusion (paper eq. 2.1).
//! - [`momentum`]: the pressure and interface terms and the reference pressure (paper eq. 2.2).
//! - [`viscosity`]: artificial viscosity `Π_ab`.
//! - [`boundary_force`]: the boundary force, its hard core and the wall band's pressure term, one
//!   pair term for the fluid and the bodies; the boundary particles' volume, mass and strengths.
//! - [`body_force`]: gravity and the optional central force.
//! - [`void_closure`]: the reference pressure's push given back beside voids in the air.
//!
//! The kernel's shape comes from [`crate::kernel::WendlandC2`]. A term the fluid pair loops call
//! has a two-lane form (`_x2`, two neighbours per step in an SSE2 register, [`lanes`]) beside its
//! scalar form, held to it by a unit test.
//!
//! Passes ([`passes`]), in the order of an evaluation: [`equation_of_state`], [`mirror_pass`] (the
//! band's interpolated images), [`continuity_pass`], [`momentum_pass`], [`body_reaction_pass`]
//! (loads on the bodies). The integrator needs `dρ/dt` at the new positions before it can evaluate the pressure
//! there, so continuity and momentum are separate passes. All are gather loops: each particle sums
//! over its neighbours in the fixed cell order and writes only its own entry, so the result does
//! not depend on the number of threads. Options are resolved by a `match` into const-generic
//! instances before the loop, never per pair. Per pair: the volume `V_b = m_b/ρ_b` is computed once
//! per particle, the momentum bracket is summed as `ρ_a m_b ×` itself and divided by `ρ_a` once per
//! particle, and the kernel's constant factor (`WendlandC2::grad_scale`) is applied once per
//! particle to the sum of `grad_shape` terms: a fluid pair costs one square root and (in the
//! momentum pass) one division. A particle's own entry in the sums is exactly zero (`r_aa = 0`).

pub mod body_force;
pub mod boundary_force;
pub mod continuity;
pub mod fluid_constants;
pub mod lanes;
pub mod momentum;
pub mod params;
pub mod passes;
pub mod viscosity;
pub mod void_closure;

pub use fluid_constants::FluidConstants;
pub use momentum::pressure_offset;
pub use params::{MirrorFields, PassInput, PhysicsParams};
pub use passes::continuity::{continuity_pass, first_crossing};
pub use passes::mirror::mirror_pass;
pub use passes::momentum::momentum_pass;
pub use passes::reaction::{Reacting, body_reaction_pass};
pub use passes::shifting::shifting_pass;
pub use passes::state::{advance_density_and_state, equation_of_state};
