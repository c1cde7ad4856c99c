//! Rigid bodies made of boundary particles, moved by the fluids.
//!
//! A body has mass `M` [kg/m], moment of inertia `I` about its centre of mass `R` [kg m²/m], angle `θ`,
//! velocity `V` and angular velocity `Ω`. Its boundary particles sit at fixed body-frame offsets `s_k`:
//! `r_k = R + Rot(θ) s_k`, `v_k = V + Ω ẑ × (r_k − R)`; they are placed from the pose every step and
//! never integrated on their own, so they cannot drift.
//!
//! `F = Σ_k F_k` and `τ = Σ_k (r_k − R) × F_k`, `F_k` the reaction of the fluid forces on particle `k`
//! ([`crate::physics::body_reaction_pass`]); `M dV/dt = F + M g`, `I dΩ/dt = τ` for the free degrees of
//! freedom. Each of x, y and the rotation is [`Motion::Free`], [`Motion::Fixed`] or
//! [`Motion::Prescribed`] by a [`VelocityLaw`]; a prescribed degree of freedom is placed at the exact
//! integral of its law, so it follows the law to round-off. The force is recorded in every mode.
//!
//! The body is advanced in the fluid's kick–drift–kick step: half kick of `V, Ω` with the last force,
//! drift of `R, θ` with the half-step velocity (the boundary particles move with the mean velocity of
//! the step, which the continuity equation sees), forces at the new positions, second half kick.
//! While the simulation settles (`t < 0`) bodies are held still.

use crate::math::{Real, Vec2, Vector, cross, perp};
use serde::{Deserialize, Serialize};
use std::ops::Range;

/// What the solver asks of a rigid body of its dimension ([`Body`] in 2D,
/// [`crate::rigid3::Body3`] in 3D): its particles, its pose and velocities, the kick–drift–kick
/// step and the loads.
pub trait RigidBody<V: Vector>:
    Clone + std::fmt::Debug + PartialEq + Send + Sync + Serialize + serde::de::DeserializeOwned
{
    /// Name, for outputs and messages.
    fn name(&self) -> &str;
    /// Its boundary particles.
    fn particles(&self) -> Range<usize>;
    /// Why its mass or inertia cannot move it, if they cannot.
    fn invalid(&self) -> Option<String>;
    /// Centre of mass \[m\].
    fn position(&self) -> V;
    /// Velocity of the centre of mass [m/s].
    fn velocity(&self) -> V;
    /// Angular velocity [rad/s].
    fn angular_velocity(&self) -> V::Spin;
    /// Acceleration of the centre of mass [m/s²].
    fn acceleration(&self) -> V;
    /// Mass [kg, or kg/m in 2D].
    fn mass(&self) -> Real;
    /// Kinetic energy, translation and rotation [J, or J/m in 2D].
    fn kinetic_energy(&self) -> Real;
    /// Angular momentum about the origin.
    fn angular_momentum(&self) -> V::Spin;
    /// Velocities at the start of the motion (t = 0).
    fn start(&mut self);
    /// Accelerations from the last loads and `gravity` at `t`; zero while `held`.
    fn update_acceleration(&mut self, gravity: V, t: Real, held: bool);
    /// Half kick of the free degrees of freedom.
    fn kick(&mut self, dt_half: Real);
    /// Drift from `t` to `t + dt`; the mean velocity and angular velocity over the step.
    fn drift(&mut self, t: Real, dt: Real) -> (V, V::Spin);
    /// Prescribed velocities at `t` (after the second kick).
    fn prescribe_velocity(&mut self, t: Real);
    /// World position of the body-frame offset `s` \[m\].
    fn place(&self, s: V) -> V;
    /// A body-frame direction turned into the world frame.
    fn turn(&self, v: V) -> V;
    /// Velocity of the body point at `r` moving with `vel` and `omega` [m/s].
    fn point_velocity(&self, r: V, vel: V, omega: V::Spin) -> V;
    /// Sets the fluids' force and torque about the centre of mass.
    fn set_loads(&mut self, force: V, torque: V::Spin);
    /// The fluids' force and torque.
    fn loads(&self) -> (V, V::Spin);
    /// The row of `bodies.csv` after `time, body`: 2D `x, y, θ, vx, vy, ω, ax, ay, fx, fy, torque`;
    /// 3D `x, y, z`, the quaternion `qw, qx, qy, qz`, `v`, `ω`, `a`, `f` and `torque` by component.
    fn row(&self) -> Vec<Real>;

    /// Sums the reaction forces on the body's particles into the force and torque, in index order
    /// (deterministic); `f[k − base]` is the force on boundary particle `k` at `pos[k]`.
    fn sum_loads(&mut self, pos: &[V], f: &[V], base: usize) {
        let (mut force, mut torque) = (V::ZERO, V::SPIN_ZERO);
        let x = self.position();
        for k in self.particles() {
            force += f[k - base];
            torque += (pos[k] - x).cross(f[k - base]);
        }
        self.set_loads(force, torque);
    }

    /// Adds the force `f` at `at` to the loads.
    fn add_load(&mut self, at: V, f: V) {
        let (force, torque) = self.loads();
        let torque = torque + (at - self.position()).cross(f);
        self.set_loads(force + f, torque);
    }
}

/// A velocity prescribed as a function of time (from `t = 0`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum VelocityLaw {
    /// `v(t) = v0` [m/s or rad/s].
    Constant(Real),
    /// `v(t) = A sin(ω t + φ)`: amplitude `A`, angular frequency `ω` [rad/s], phase `φ` \[rad\].
    Sine {
        /// Amplitude A [m/s or rad/s].
        amplitude: Real,
        /// Angular frequency ω [rad/s].
        omega: Real,
        /// Phase φ \[rad\].
        phase: Real,
    },
    /// `(t, v)` pairs, linear in between, constant beyond the ends (times increasing).
    Table(Vec<(Real, Real)>),
}

impl VelocityLaw {
    /// The velocity at time `t`.
    pub fn velocity(&self, t: Real) -> Real {
        match self {
            Self::Constant(v) => *v,
            Self::Sine {
                amplitude,
                omega,
                phase,
            } => amplitude * (omega * t + phase).sin(),
            Self::Table(points) => {
                let (first, last) = (points[0], points[points.len() - 1]);
                if t <= first.0 {
                    return first.1;
                }
                if t >= last.0 {
                    return last.1;
                }
                let i = points.partition_point(|p| p.0 <= t);
                let (a, b) = (points[i - 1], points[i]);
                a.1 + (b.1 - a.1) * (t - a.0) / (b.0 - a.0)
            }
        }
    }

    /// The acceleration `dv/dt` at time `t`.
    pub fn acceleration(&self, t: Real) -> Real {
        match self {
            Self::Constant(_) => 0.0,
            Self::Sine {
                amplitude,
                omega,
                phase,
            } => amplitude * omega * (omega * t + phase).cos(),
            Self::Table(points) => {
                let (first, last) = (points[0], points[points.len() - 1]);
                if t < first.0 || t >= last.0 {
                    return 0.0;
                }
                let i = points.partition_point(|p| p.0 <= t);
                let (a, b) = (points[i - 1], points[i]);
                (b.1 - a.1) / (b.0 - a.0)
            }
        }
    }

    /// The exact displacement `∫₀ᵗ v dt'` (t ≥ 0).
    pub fn displacement(&self, t: Real) -> Real {
        match self {
            Self::Constant(v) => v * t,
            Self::Sine {
                amplitude,
                omega,
                phase,
            } => {
                if *omega == 0.0 {
                    amplitude * phase.sin() * t
                } else {
                    -amplitude / omega * ((omega * t + phase).cos() - phase.cos())
                }
            }
            Self::Table(points) => {
                // G(τ) = ∫ v from the first time to τ (negative before it); ∫₀ᵗ = G(t) − G(0).
                let g = |tau: Real| -> Real {
                    let (first, last) = (points[0], points[points.len() - 1]);
                    if tau <= first.0 {
                        return first.1 * (tau - first.0);
                    }
                    let mut s = 0.0;
                    for w in points.windows(2) {
                        let (a, b) = (w[0], w[1]);
                        if tau <= a.0 {
                            break;
                        }
                        let end = tau.min(b.0);
                        let v_end = a.1 + (b.1 - a.1) * (end - a.0) / (b.0 - a.0);
                        s += 0.5 * (a.1 + v_end) * (end - a.0);
                    }
                    if tau > last.0 {
                        s += last.1 * (tau - last.0);
                    }
                    s
                };
                g(t) - g(0.0)
            }
        }
    }
}

/// How one degree of freedom moves.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Motion {
    /// Moved by the fluid forces (and gravity).
    Free,
    /// Held at its initial value.
    Fixed,
    /// Moves with a prescribed velocity.
    Prescribed(VelocityLaw),
}

/// A rigid body.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Body {
    /// Name, for outputs and messages.
    pub name: String,
    /// Mass per metre [kg/m].
    pub mass: Real,
    /// Moment of inertia about the centre of mass [kg m²/m].
    pub inertia: Real,
    /// Motion of x, y and the rotation.
    pub motion: [Motion; 3],
    /// Centre of mass at t = 0 \[m\].
    pub pos0: Vec2,
    /// Angle at t = 0 \[rad\].
    pub theta0: Real,
    /// Velocity given to the free degrees of freedom at t = 0 [m/s].
    pub vel0: Vec2,
    /// Angular velocity given at t = 0 when the rotation is free [rad/s].
    pub omega0: Real,
    /// Centre of mass \[m\].
    pub pos: Vec2,
    /// Angle \[rad\].
    pub theta: Real,
    /// Velocity of the centre of mass [m/s].
    pub vel: Vec2,
    /// Angular velocity [rad/s].
    pub omega: Real,
    /// Force of the fluids on the body, without gravity [N/m].
    pub force: Vec2,
    /// Torque of the fluids about the centre of mass [N m/m].
    pub torque: Real,
    /// Acceleration of the centre of mass [m/s²].
    pub acc: Vec2,
    /// Angular acceleration [rad/s²].
    pub alpha: Real,
    /// First boundary particle of the body.
    pub first: usize,
    /// One past its last boundary particle.
    pub last: usize,
}

impl Body {
    /// A body at rest at its initial pose; `first..last` are its boundary particles.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        name: String,
        mass: Real,
        inertia: Real,
        motion: [Motion; 3],
        pos0: Vec2,
        theta0: Real,
        vel0: Vec2,
        omega0: Real,
        first: usize,
        last: usize,
    ) -> Self {
        Self {
            name,
            mass,
            inertia,
            motion,
            pos0,
            theta0,
            vel0,
            omega0,
            pos: pos0,
            theta: theta0,
            vel: Vec2::ZERO,
            omega: 0.0,
            force: Vec2::ZERO,
            torque: 0.0,
            acc: Vec2::ZERO,
            alpha: 0.0,
            first,
            last,
        }
    }

    /// Velocities at the start of the motion (t = 0): the initial velocity on free degrees of
    /// freedom, the law's on prescribed ones.
    pub fn start(&mut self) {
        let v = [self.vel0.x, self.vel0.y, self.omega0];
        let mut out = [0.0; 3];
        for (d, m) in self.motion.iter().enumerate() {
            out[d] = match m {
                Motion::Free => v[d],
                Motion::Fixed => 0.0,
                Motion::Prescribed(law) => law.velocity(0.0),
            };
        }
        self.vel = Vec2::new(out[0], out[1]);
        self.omega = out[2];
    }

    /// Accelerations of the free degrees of freedom from the last force; prescribed ones from
    /// their law at `t`; zero while `held`.
    pub fn update_acceleration(&mut self, gravity: Vec2, t: Real, held: bool) {
        let free = [
            self.force.x / self.mass + gravity.x,
            self.force.y / self.mass + gravity.y,
            if self.inertia > 0.0 {
                self.torque / self.inertia
            } else {
                0.0
            },
        ];
        let mut a = [0.0; 3];
        for (d, m) in self.motion.iter().enumerate() {
            a[d] = match (held, m) {
                (true, _) | (false, Motion::Fixed) => 0.0,
                (false, Motion::Free) => free[d],
                (false, Motion::Prescribed(law)) => law.acceleration(t),
            };
        }
        self.acc = Vec2::new(a[0], a[1]);
        self.alpha = a[2];
    }

    /// Half kick of the free degrees of freedom by their acceleration.
    pub fn kick(&mut self, dt_half: Real) {
        if matches!(self.motion[0], Motion::Free) {
            self.vel.x += dt_half * self.acc.x;
        }
        if matches!(self.motion[1], Motion::Free) {
            self.vel.y += dt_half * self.acc.y;
        }
        if matches!(self.motion[2], Motion::Free) {
            self.omega += dt_half * self.alpha;
        }
    }

    /// Drift from time `t` to `t + dt` (t ≥ 0): free degrees of freedom with their velocity,
    /// prescribed ones to the exact integral of their law. Returns the mean velocity and angular
    /// velocity over the step, which the boundary particles move with.
    pub fn drift(&mut self, t: Real, dt: Real) -> (Vec2, Real) {
        let q0 = [self.pos0.x, self.pos0.y, self.theta0];
        let mut q = [self.pos.x, self.pos.y, self.theta];
        let v = [self.vel.x, self.vel.y, self.omega];
        let mut mean = [0.0; 3];
        for (d, m) in self.motion.iter().enumerate() {
            let before = q[d];
            q[d] = match m {
                Motion::Free => q[d] + dt * v[d],
                Motion::Fixed => q[d],
                Motion::Prescribed(law) => q0[d] + law.displacement(t + dt),
            };
            mean[d] = (q[d] - before) / dt;
        }
        self.pos = Vec2::new(q[0], q[1]);
        self.theta = q[2];
        (Vec2::new(mean[0], mean[1]), mean[2])
    }

    /// Sets prescribed velocities to their law at `t` (after the second kick).
    pub fn prescribe_velocity(&mut self, t: Real) {
        for (d, m) in self.motion.iter().enumerate() {
            if let Motion::Prescribed(law) = m {
                let v = law.velocity(t);
                match d {
                    0 => self.vel.x = v,
                    1 => self.vel.y = v,
                    _ => self.omega = v,
                }
            }
        }
    }

    /// Position of a body-frame offset `s` \[m\].
    #[inline]
    pub fn place(&self, s: Vec2) -> Vec2 {
        self.pos + Vec2::from_angle(self.theta).rotate(s)
    }

    /// Velocity of the body point at `r` with the given velocity and angular velocity [m/s].
    #[inline]
    pub fn point_velocity(&self, r: Vec2, vel: Vec2, omega: Real) -> Vec2 {
        vel + omega * perp(r - self.pos)
    }

    /// The row of `bodies.csv` after `time, body`: x, y, θ, vx, vy, ω, ax, ay, fx, fy, torque.
    pub fn row(&self) -> [Real; 11] {
        [
            self.pos.x,
            self.pos.y,
            self.theta,
            self.vel.x,
            self.vel.y,
            self.omega,
            self.acc.x,
            self.acc.y,
            self.force.x,
            self.force.y,
            self.torque,
        ]
    }
}

impl RigidBody<Vec2> for Body {
    fn name(&self) -> &str {
        &self.name
    }
    fn particles(&self) -> Range<usize> {
        self.first..self.last
    }
    fn invalid(&self) -> Option<String> {
        (!(self.mass > 0.0 && self.mass.is_finite() && self.inertia >= 0.0)).then(|| {
            format!(
                "mass {} and inertia {} must be positive",
                self.mass, self.inertia
            )
        })
    }
    fn position(&self) -> Vec2 {
        self.pos
    }
    fn velocity(&self) -> Vec2 {
        self.vel
    }
    fn angular_velocity(&self) -> Real {
        self.omega
    }
    fn acceleration(&self) -> Vec2 {
        self.acc
    }
    fn mass(&self) -> Real {
        self.mass
    }
    fn kinetic_energy(&self) -> Real {
        0.5 * (self.mass * self.vel.length_squared() + self.inertia * self.omega * self.omega)
    }
    fn angular_momentum(&self) -> Real {
        self.mass * cross(self.pos, self.vel) + self.inertia * self.omega
    }
    fn start(&mut self) {
        Body::start(self)
    }
    fn update_acceleration(&mut self, gravity: Vec2, t: Real, held: bool) {
        Body::update_acceleration(self, gravity, t, held)
    }
    fn kick(&mut self, dt_half: Real) {
        Body::kick(self, dt_half)
    }
    fn drift(&mut self, t: Real, dt: Real) -> (Vec2, Real) {
        Body::drift(self, t, dt)
    }
    fn prescribe_velocity(&mut self, t: Real) {
        Body::prescribe_velocity(self, t)
    }
    fn place(&self, s: Vec2) -> Vec2 {
        Body::place(self, s)
    }
    fn turn(&self, v: Vec2) -> Vec2 {
        Vec2::from_angle(self.theta).rotate(v)
    }
    fn point_velocity(&self, r: Vec2, vel: Vec2, omega: Real) -> Vec2 {
        Body::point_velocity(self, r, vel, omega)
    }
    fn set_loads(&mut self, force: Vec2, torque: Real) {
        self.force = force;
        self.torque = torque;
    }
    fn loads(&self) -> (Vec2, Real) {
        (self.force, self.torque)
    }
    fn row(&self) -> Vec<Real> {
        Body::row(self).to_vec()
    }
}

/// Area \[m²\], centroid \[m\] and polar moment of area about the centroid \[m⁴\] of a simple polygon
/// (either orientation).
pub fn polygon_mass_properties(points: &[Vec2]) -> (Real, Vec2, Real) {
    let n = points.len();
    let (mut a2, mut cx, mut cy, mut ixx, mut iyy) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for i in 0..n {
        let (p, q) = (points[i], points[(i + 1) % n]);
        let c = cross(p, q);
        a2 += c;
        cx += (p.x + q.x) * c;
        cy += (p.y + q.y) * c;
        ixx += (p.y * p.y + p.y * q.y + q.y * q.y) * c;
        iyy += (p.x * p.x + p.x * q.x + q.x * q.x) * c;
    }
    let area = 0.5 * a2;
    if area == 0.0 {
        return (0.0, points.first().copied().unwrap_or(Vec2::ZERO), 0.0);
    }
    let centroid = Vec2::new(cx, cy) / (3.0 * a2);
    // Second moments about the origin, then moved to the centroid (signs cancel for clockwise).
    let j_origin = (ixx + iyy) / 12.0;
    let j = j_origin - area * centroid.length_squared();
    (area.abs(), centroid, j.abs())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn laws_integrate_exactly() {
        let sine = VelocityLaw::Sine {
            amplitude: 2.0,
            omega: 3.0,
            phase: 0.5,
        };
        let t: Real = 0.7;
        let exact = -2.0 / 3.0 * ((3.0 * t + 0.5).cos() - 0.5_f64.cos());
        assert!((sine.displacement(t) - exact).abs() < 1e-15);
        let table = VelocityLaw::Table(vec![(0.0, 0.0), (1.0, 2.0), (2.0, 2.0)]);
        // 1 (triangle) + 2 (rectangle) + 2·0.5 beyond the end.
        assert!((table.displacement(2.5) - 4.0).abs() < 1e-15);
        assert!((table.displacement(0.5) - 0.25).abs() < 1e-15);
        assert_eq!(table.velocity(0.5), 1.0);
        assert_eq!(table.acceleration(0.5), 2.0);
        assert_eq!(table.velocity(3.0), 2.0);
    }

    #[test]
    fn rectangle_mass_properties() {
        let (w, h) = (2.0, 0.5);
        let pts = [
            Vec2::new(1.0, 1.0),
            Vec2::new(1.0 + w, 1.0),
            Vec2::new(1.0 + w, 1.0 + h),
            Vec2::new(1.0, 1.0 + h),
        ];
        let (a, c, j) = polygon_mass_properties(&pts);
        assert!((a - 1.0).abs() < 1e-14);
        assert!((c - Vec2::new(2.0, 1.25)).length() < 1e-14);
        assert!((j - w * h * (w * w + h * h) / 12.0).abs() < 1e-14);
        let rev: Vec<Vec2> = pts.iter().rev().copied().collect();
        let (a2, c2, j2) = polygon_mass_properties(&rev);
        assert!((a2 - a).abs() < 1e-14 && (c2 - c).length() < 1e-14 && (j2 - j).abs() < 1e-14);
    }
}
