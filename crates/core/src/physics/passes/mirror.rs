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
pub fn mirror_pass<V: Vector>(input: &PassInput<V>, out: &mut MirrorFields<V>) {
    let PassInput {
        kernel,
        grid,
        particles: fp,
        volume,
        boundary: bp,
        params,
        ..
    } = *input;
    if !(params.wall_pressure && params.wall_interpolation) {
        // No images: the fields stay empty ([`MirrorFields::image`] is `None` for every particle).
        *out = MirrorFields::default();
        return;
    }
    let nb = bp.len();
    out.p.resize(nb, Real::NAN);
    out.v.resize(nb, V::ZERO);
    out.r.resize(nb, V::ZERO);
    let support2 = kernel.support() * kernel.support();
    let inv_h = 1.0 / kernel.h;
    let n = V::DIM + 1;
    out.p
        .par_iter_mut()
        .zip(out.v.par_iter_mut())
        .zip(out.r.par_iter_mut())
        .enumerate()
        .for_each(|(k, ((p_k, v_k), r_k))| {
            let d = bp.mirror[k];
            *p_k = Real::NAN;
            *v_k = V::ZERO;
            *r_k = V::ZERO;
            if d == V::ZERO {
                return;
            }
            let m = bp.pos[k] + d;
            if grid.coords(m).is_none() {
                return;
            }
            // Moments in units of h, `a[i][j] = Σ w ξ_i ξ_j` with `ξ = (1, r/h)`, and the moments
            // `f[c][i] = Σ w ξ_i f_c` of the pressure (c = 0) and the velocity's components.
            let mut a = [[0.0; 4]; 4];
            let mut f = [[0.0; 4]; 4];
            for range in grid.all_fluid_ranges(m) {
                for b in range {
                    let r = fp.pos[b] - m;
                    let r2 = r.length_squared();
                    if r2 >= support2 {
                        continue;
                    }
                    let w = volume[b] * kernel.w(r2.sqrt());
                    let xi: [Real; 4] = std::array::from_fn(|i| {
                        if i == 0 || i > V::DIM {
                            1.0
                        } else {
                            r.axis(i - 1) * inv_h
                        }
                    });
                    for i in 0..n {
                        for j in i..n {
                            a[i][j] += w * xi[i] * xi[j];
                        }
                    }
                    let vb = fp.vel[b];
                    for c in 0..n {
                        let val = if c == 0 { fp.p[b] } else { vb.axis(c - 1) };
                        for i in 0..n {
                            f[c][i] += w * xi[i] * val;
                        }
                    }
                }
            }
            if a[0][0] < 0.45 {
                return;
            }
            let row = first_row_of_inverse(&a, n);
            let dot = |f: &[Real; 4]| (0..n).map(|i| row[i] * f[i]).fold(0.0, |s, x| s + x);
            let v = V::from_axes(|c| dot(&f[c + 1]));
            let u = d.normalize();
            *p_k = dot(&f[0]);
            *v_k = v - u * (2.0 * (v - bp.vel[k]).dot(u));
            *r_k = -d;
        });
}

/// The first row of the inverse of the symmetric moment matrix `a` (its upper triangle, `n` = 3
/// or 4 rows): by cofactors in 2D, by Gauss–Jordan elimination with partial pivoting in 3D;
/// Shepard's `(1/a₀₀, 0, ...)` where the matrix is near singular.
fn first_row_of_inverse(a: &[[Real; 4]; 4], n: usize) -> [Real; 4] {
    let a00 = a[0][0];
    let shepard = [1.0 / a00, 0.0, 0.0, 0.0];
    if n == 3 {
        let (a01, a02, a11, a12, a22) = (a[0][1], a[0][2], a[1][1], a[1][2], a[2][2]);
        let c0 = a11 * a22 - a12 * a12;
        let c1 = a02 * a12 - a01 * a22;
        let c2 = a01 * a12 - a02 * a11;
        let det = a00 * c0 + a01 * c1 + a02 * c2;
        return if det.abs() > 1e-6 * a00 * a00 * a00 {
            [c0 / det, c1 / det, c2 / det, 0.0]
        } else {
            shepard
        };
    }
    // Solve `A x = e₀` (the first column of the inverse is its first row: `A` is symmetric).
    let mut m = [[0.0; 5]; 4];
    for i in 0..n {
        for j in 0..n {
            m[i][j] = if j >= i { a[i][j] } else { a[j][i] };
        }
        m[i][4] = if i == 0 { 1.0 } else { 0.0 };
    }
    for col in 0..n {
        let pivot = (col..n)
            .max_by(|&x, &y| m[x][col].abs().total_cmp(&m[y][col].abs()))
            .unwrap_or(col);
        if m[pivot][col].abs() <= 1e-6 * a00 {
            return shepard;
        }
        m.swap(col, pivot);
        let inv = 1.0 / m[col][col];
        for j in 0..5 {
            m[col][j] *= inv;
        }
        for i in (0..n).filter(|&i| i != col) {
            let factor = m[i][col];
            for j in 0..5 {
                m[i][j] -= factor * m[col][j];
            }
        }
    }
    [m[0][4], m[1][4], m[2][4], m[3][4]]
}
