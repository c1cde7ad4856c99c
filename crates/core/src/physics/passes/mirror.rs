//! The band's mirror images with interpolated fluid (ours, `physics.wall_interpolation`, default
//! off; only with the band of [`crate::physics::boundary_force`]): the fluid's pressure and velocity at the
//! reflection of every boundary particle across its wall line or body outline, by linear moving
//! least squares (after the fixed ghost particles of Marrone et al. 2011).

use crate::math::{Real, Vector};
use crate::physics::params::{MirrorFields, PassInput};
use rayon::prelude::*;

/// Interpolates the fluid's pressure and velocity at the mirror point `x_k + mirror(k)` of every
/// boundary particle `k` with a mirror (ours, after the fixed ghost particles of Marrone et al. 2011):
/// linear moving least squares, `f(m) = Σ_b V_b W(x_b − m) (c_0 + c·(x_b − m)) f_b` with the
/// coefficients that make it exact for linear fields; Shepard where the moments are singular; none
/// (NaN) where the kernel sum `Σ_b V_b W` is below 0.45, i.e. where the mirror point is not inside
/// the fluid (h = 1.6 dx, lattice: 0.74 at 0.5 dx inside a straight wall, 0.54 at (0.5, 0.5) dx in a
/// corner, 0.50 on the wall line, 0.27 at 0.5 dx outside — the side of a body facing a wall). The image's velocity is the
/// interpolated one with its component along the mirror direction reflected about the boundary's
/// velocity (free slip). Gather over each point's neighbours in fixed order: thread-independent.
pub fn mirror_pass(input: &PassInput, out: &mut MirrorFields) {
    let PassInput {
        kernel,
        grid,
        particles: fp,
        volume,
        boundary: bp,
        params,
        ..
    } = *input;
    let nb = bp.len();
    out.p.resize(nb, Real::NAN);
    out.v.resize(nb, Vector::ZERO);
    out.r.resize(nb, Vector::ZERO);
    if !(params.wall_pressure && params.wall_interpolation) {
        out.p.iter_mut().for_each(|p| *p = Real::NAN);
        return;
    }
    let support2 = kernel.support() * kernel.support();
    let inv_h = 1.0 / kernel.h;
    out.p
        .par_iter_mut()
        .zip(out.v.par_iter_mut())
        .zip(out.r.par_iter_mut())
        .enumerate()
        .for_each(|(k, ((p_k, v_k), r_k))| {
            let d = bp.mirror(k);
            *p_k = Real::NAN;
            *v_k = Vector::ZERO;
            *r_k = Vector::ZERO;
            if d == Vector::ZERO {
                return;
            }
            let m = bp.pos[k] + d;
            if grid.coords(m).is_none() {
                return;
            }
            // Moments in units of h: a[0] = Σ w, a[1] = Σ w ξ, a[2] = Σ w η, a[3] = Σ w ξ², ...
            let (mut a00, mut a01, mut a02, mut a11, mut a12, mut a22) =
                (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
            let mut fp_ = [0.0; 3];
            let mut fvx = [0.0; 3];
            let mut fvy = [0.0; 3];
            for range in grid.fluid_ranges(m) {
                for b in range {
                    let r = fp.pos[b] - m;
                    let r2 = r.length_squared();
                    if r2 >= support2 {
                        continue;
                    }
                    let w = volume[b] * kernel.w(r2.sqrt());
                    let (x, y) = (r.x * inv_h, r.y * inv_h);
                    a00 += w;
                    a01 += w * x;
                    a02 += w * y;
                    a11 += w * x * x;
                    a12 += w * x * y;
                    a22 += w * y * y;
                    let (pb, vb) = (fp.p[b], fp.vel[b]);
                    for (f, val) in [(&mut fp_, pb), (&mut fvx, vb.x), (&mut fvy, vb.y)] {
                        f[0] += w * val;
                        f[1] += w * x * val;
                        f[2] += w * y * val;
                    }
                }
            }
            if a00 < 0.45 {
                return;
            }
            // The first row of the inverse of the symmetric moment matrix (cofactors / det).
            let c0 = a11 * a22 - a12 * a12;
            let c1 = a02 * a12 - a01 * a22;
            let c2 = a01 * a12 - a02 * a11;
            let det = a00 * c0 + a01 * c1 + a02 * c2;
            let row = if det.abs() > 1e-6 * a00 * a00 * a00 {
                [c0 / det, c1 / det, c2 / det]
            } else {
                [1.0 / a00, 0.0, 0.0]
            };
            let dot = |f: &[Real; 3]| row[0] * f[0] + row[1] * f[1] + row[2] * f[2];
            let v = Vector::new(dot(&fvx), dot(&fvy));
            let u = d.normalize();
            *p_k = dot(&fp_);
            *v_k = v - (2.0 * (v - bp.vel[k]).dot(u)) * u;
            *r_k = -d;
        });
}
