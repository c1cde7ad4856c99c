//! The per-particle pass: the equation of state ([`crate::fluid`]) of every particle, optionally
//! after its density step.

use crate::math::{Real, Vector};
use crate::particles::FluidParticles;
use crate::physics::fluid_constants::FluidConstants;
use rayon::prelude::*;

/// Updates the absolute pressure `p` and writes the sound speed `c` and the volume `m/ρ` of every
/// particle.
pub fn equation_of_state<V: Vector>(
    fluids: &[FluidConstants<V>],
    fp: &mut FluidParticles<V>,
    c: &mut [Real],
    volume: &mut [Real],
) {
    let (rho, mass, fluid) = (&fp.rho, &fp.mass, &fp.fluid);
    fp.p.par_iter_mut()
        .zip(c.par_iter_mut())
        .zip(volume.par_iter_mut())
        .enumerate()
        .for_each(|(a, ((p, c), vol))| {
            (*p, *c, *vol) = state(&fluids[fluid[a] as usize], rho[a], mass[a]);
        });
}

/// One particle's absolute pressure, sound speed and volume `m/ρ` at density `rho`.
#[inline]
fn state<V: Vector>(consts: &FluidConstants<V>, rho: Real, mass: Real) -> (Real, Real, Real) {
    let (p, c) = consts.eos.pressure_and_sound_speed(rho);
    (p, c, mass / rho)
}

/// `ρ += dt · Dρ` held at `floor[fluid]` ([`crate::integrator::advanced_density`]), then the
/// [`equation_of_state`], in one pass over the particles (one fork–join and one read of the fields
/// less than two passes). Reports whether every density stays finite and positive.
pub fn advance_density_and_state<V: Vector>(
    fluids: &[FluidConstants<V>],
    fp: &mut FluidParticles<V>,
    c: &mut [Real],
    volume: &mut [Real],
    floor: &[Real],
    dt: Real,
) -> bool {
    let (drho, mass, fluid) = (&fp.drho, &fp.mass, &fp.fluid);
    fp.rho
        .par_iter_mut()
        .zip(fp.p.par_iter_mut())
        .zip(c.par_iter_mut())
        .zip(volume.par_iter_mut())
        .enumerate()
        .map(|(a, (((rho, p), c), vol))| {
            let f = fluid[a] as usize;
            *rho = crate::integrator::advanced_density(*rho, drho[a], floor[f], dt);
            (*p, *c, *vol) = state(&fluids[f], *rho, mass[a]);
            rho.is_finite() && *rho > 0.0
        })
        .reduce(|| true, |x, y| x && y)
}
