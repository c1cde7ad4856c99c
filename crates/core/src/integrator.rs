//! Time integration: a kick–drift–kick leapfrog in which the density is advanced like
//! a position, after the drift, from the continuity equation at the new positions:
//!
//! ```text
//! v½ = v + dt/2 · a(x, ρ)
//! x' = x + dt · v½
//! ρ' = ρ + dt · Dρ(x', v½)
//! v' = v½ + dt/2 · a(x', ρ')
//! ```
//!
//! Kicking ρ beside v with the old rates reduces to forward Euler for sound waves and grows without
//! bound; staggering ρ like x makes the scheme symplectic for the acoustic (x, ρ, v) system and second
//! order. Rigid bodies take the same kicks and drift.
//!
//! Time step: `dt = C_cfl · min_a h/(c_a + |v_a|)` and `dt ≤ 0.25 · min_a √(h/|a_a|)`.

use crate::math::{Real, Vector};
use rayon::prelude::*;

/// The largest stable time step for the current sound speeds, velocities and accelerations \[s\].
pub fn stable_dt<V: Vector>(h: Real, cfl: Real, c: &[Real], vel: &[V], acc: &[V]) -> Real {
    stable_dt_and_speed(h, cfl, c, vel, acc).0
}

/// [`stable_dt`] and the largest speed `max_a |v_a|` [m/s], from the same pass over the particles.
pub fn stable_dt_and_speed<V: Vector>(
    h: Real,
    cfl: Real,
    c: &[Real],
    vel: &[V],
    acc: &[V],
) -> (Real, Real) {
    let (wave, force, speed) = c
        .par_iter()
        .zip(vel.par_iter())
        .zip(acc.par_iter())
        .map(|((&c, v), a)| {
            let s = v.length();
            (c + s, a.length_squared(), s)
        })
        .reduce(
            || (0.0, 0.0, 0.0),
            |x, y| (x.0.max(y.0), x.1.max(y.1), x.2.max(y.2)),
        );
    let mut dt = Real::INFINITY;
    if wave > 0.0 {
        dt = cfl * h / wave;
    }
    if force > 0.0 {
        dt = dt.min(0.25 * (h / force.sqrt()).sqrt());
    }
    (dt, speed)
}

/// `v += dt_half · a`, and reports whether every velocity stays finite.
pub fn kick<V: Vector>(vel: &mut [V], acc: &[V], dt_half: Real) -> bool {
    vel.par_iter_mut()
        .zip(acc.par_iter())
        .map(|(v, a)| {
            *v += *a * dt_half;
            v.is_finite()
        })
        .reduce(|| true, |x, y| x && y)
}

/// The first half kick and the drift in one pass over the particles: `v += dt_half · a`, then
/// `x += dt · v` (one fork–join and one read of `v` less than two passes). A particle whose
/// velocity became non-finite keeps its position (so the error can say where it was); reports
/// whether every velocity stays finite.
pub fn kick_drift<V: Vector>(
    pos: &mut [V],
    vel: &mut [V],
    acc: &[V],
    dt_half: Real,
    dt: Real,
) -> bool {
    pos.par_iter_mut()
        .zip(vel.par_iter_mut())
        .zip(acc.par_iter())
        .map(|((x, v), a)| {
            *v += *a * dt_half;
            let finite = v.is_finite();
            if finite {
                *x += *v * dt;
            }
            finite
        })
        .reduce(|| true, |x, y| x && y)
}

/// One particle's `ρ + dt · Dρ`, held at or above `floor`, the density of zero absolute pressure of
/// its fluid: with no tension, a fluid below it is broken up and its density means nothing, while
/// letting it fall further inflates its volume and with it its neighbours' density rates (a splash
/// in the dam break went to negative density at t = 1.47 s). The step applies it to every particle
/// with the equation of state in one pass (`physics::advance_density_and_state`).
#[inline]
pub fn advanced_density(rho: Real, drho: Real, floor: Real, dt: Real) -> Real {
    (rho + dt * drho).max(floor)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec2;

    #[test]
    fn time_step_takes_the_tighter_limit() {
        let dt = stable_dt(
            0.01,
            0.25,
            &[10.0, 20.0],
            &[Vec2::ZERO, Vec2::new(0.0, 5.0)],
            &[Vec2::ZERO; 2],
        );
        assert!((dt - 0.25 * 0.01 / 25.0).abs() < 1e-15);
        let dt = stable_dt(0.01, 0.25, &[10.0], &[Vec2::ZERO], &[Vec2::new(1e6, 0.0)]);
        assert!((dt - 0.25 * (0.01f64 / 1e6).sqrt()).abs() < 1e-15);
        let (_, speed) = stable_dt_and_speed(
            0.01,
            0.25,
            &[10.0, 20.0, 5.0],
            &[Vec2::new(3.0, 4.0), Vec2::new(0.0, -2.0), Vec2::ZERO],
            &[Vec2::ZERO; 3],
        );
        assert_eq!(speed, 5.0);
    }

    #[test]
    fn kick_drift_is_the_kick_then_the_drift_and_holds_a_blown_up_particle() {
        let pos = vec![
            Vec2::new(0.1, 0.2),
            Vec2::new(-0.3, 0.7),
            Vec2::new(1.0, 1.0),
        ];
        let vel = vec![Vec2::new(1.5, -2.0), Vec2::new(0.25, 3.0), Vec2::ZERO];
        let acc = vec![
            Vec2::new(-9.81, 3.3),
            Vec2::new(7.0, -1e3),
            Vec2::new(1.0, 2.0),
        ];
        let (dt_half, dt) = (0.37e-3, 0.74e-3);
        let (mut p1, mut v1) = (pos.clone(), vel.clone());
        assert!(kick(&mut v1, &acc, dt_half));
        p1.iter_mut().zip(&v1).for_each(|(x, v)| *x += dt * *v);
        let (mut p2, mut v2) = (pos.clone(), vel.clone());
        assert!(kick_drift(&mut p2, &mut v2, &acc, dt_half, dt));
        assert_eq!((p1, v1), (p2, v2), "bit for bit");
        let mut bad = acc.clone();
        bad[1] = Vec2::new(Real::INFINITY, 0.0);
        let (mut p3, mut v3) = (pos.clone(), vel.clone());
        assert!(!kick_drift(&mut p3, &mut v3, &bad, dt_half, dt));
        assert_eq!(p3[1], pos[1], "the blown-up particle stays where it was");
        assert_ne!(p3[0], pos[0]);
    }
}
