//! The body-reaction pass: the load of the fluid on boundary particles, the reaction of the
//! boundary terms ([`crate::physics::boundary_force`]) the momentum pass gives the fluid.

use crate::math::{Real, Vector};
use crate::physics::boundary_force::{BoundaryTerms, FluidSide};
use crate::physics::params::PassInput;
use rayon::prelude::*;

/// Reaction of the fluid on boundary particles `first..first + out.len()` (body particles) [N/m]:
/// `F_k = −Σ_a m_a f_ak`, `f_ak` the acceleration the boundary terms of
/// [`crate::physics::momentum_pass`] give fluid particle `a` from `k` — the same pair terms
/// ([`BoundaryTerms::pair`]), with the band's pressures taken as gauge pressures `P − P_bg`
/// (with `pressure_reference = "background"` exactly the term the fluid feels, so fluid and bodies
/// conserve momentum to round-off at any `P_bg`; otherwise in place of the `P − P_ref` the fluid
/// feels). A uniform background pressure on a closed outline sums to zero in the continuum but not
/// on the discrete band (its residue would be a spurious load of a few 0.1 % of `P_bg`), and a face
/// with no fluid beside it (the top of a piston in the open) must feel the atmosphere's `−P_bg`
/// from outside: gauge pressures do both. `c` is the fluid particles' sound speed (the band's
/// viscous term).
pub fn body_reaction_pass<V: Vector>(
    input: &PassInput<V>,
    c: &[Real],
    which: Reacting,
    out: &mut [V],
) {
    let PassInput {
        kernel,
        grid,
        particles: fp,
        boundary: bp,
        params,
        fluids,
        mirror,
        ..
    } = *input;
    let terms = BoundaryTerms::new(kernel, params);
    let body_force = params.body_force;
    let reaction = |k: usize| {
        let x_k = bp.pos[k];
        let mut sum = V::ZERO;
        for range in grid.all_fluid_ranges(x_k) {
            for a in range {
                // r_ak is x_a − x_k, as in the momentum pass.
                let r_ak = fp.pos[a] - x_k;
                let r2 = r_ak.length_squared();
                if r2 >= terms.support2 {
                    continue;
                }
                let consts_a = &fluids[fp.fluid[a] as usize];
                let (m_a, rho_a) = (fp.mass[a], fp.rho[a]);
                let side = FluidSide {
                    p_pos: fp.p[a].max(0.0),
                    rho: rho_a,
                    g: body_force.at(fp.pos[a]),
                    offset2: 2.0 * consts_a.p_bg,
                    difference: false,
                    visc: terms.viscosity(c[a], rho_a, consts_a.gas),
                    vel: fp.vel[a],
                };
                let strength = terms.strength(consts_a, m_a, rho_a);
                let f_ak = terms
                    .pair(mirror, k, r_ak, r2, &side, bp.vel[k])
                    .acceleration(&strength, r_ak);
                sum -= f_ak * m_a;
            }
        }
        sum
    };
    match which {
        Reacting::Range(first) => out
            .par_iter_mut()
            .enumerate()
            .for_each(|(i, f_k)| *f_k = reaction(first + i)),
        Reacting::List(list) => out
            .par_iter_mut()
            .zip(list.par_iter())
            .for_each(|(f_k, &k)| *f_k = reaction(k as usize)),
    }
}

/// The boundary particles [`body_reaction_pass`] takes the reaction on.
#[derive(Clone, Copy, Debug)]
pub enum Reacting<'a> {
    /// `first..first + out.len()`.
    Range(usize),
    /// These, one per entry of `out`.
    List(&'a [u32]),
}
