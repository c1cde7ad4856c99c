//! A rigid body in three dimensions: six degrees of freedom, for the 3D solver's bodies.
//!
//! State: centre of mass `x`, velocity `v`, orientation as a unit quaternion `q` (body frame to
//! world), angular momentum `L` about the centre of mass (world frame). The body frame is the
//! principal frame, `I = diag(I₁, I₂, I₃)` ([`principal_axes`] finds it from an inertia tensor), so
//! `ω = q I⁻¹ π q⁻¹` with `π = q⁻¹ L q` the angular momentum in the body frame.
//!
//! The step has the shape of the fluid's kick–drift–kick leapfrog ([`crate::integrator`]): a kick
//! `v += ½dt F/m`, `L += ½dt τ`; a drift `x += dt v` and the torque-free rotation over `dt`; the
//! second kick with the loads at the new pose. The free rotation is the symplectic splitting of
//! Dullweber, Leimkuhler & McLachlan (1997): exact rotations about the body axes 1, 2, 3, 2, 1 for
//! `½dt, ½dt, dt, ½dt, ½dt`, each the exact flow of `π_i²/(2 I_i)` — it turns `π` about axis `i`
//! by `−dt_i π_i/I_i` and `q` by `+dt_i π_i/I_i`. Each sub-step keeps `|π|` and the world `L`
//! exactly (so `L` is not touched by the drift at all); the kinetic energy's error stays bounded,
//! second order in `dt`, for all time (the torque-free symmetric top's closed-form precession is
//! the test).
//!
//! Each translation is free, fixed or prescribed as in 2D ([`Motion`]). The rotation ([`Rotation`])
//! is free, fixed, free about one world axis only (a hinge: the angular momentum about the axis
//! `a` is kicked by `τ·a`, and the body turns by `dt L_a / I_a` with `I_a = aᵀ R I Rᵀ a`, which a
//! turn about `a` leaves as it is), or prescribed about one axis by a velocity law.

use crate::bodies::{Motion, RigidBody, VelocityLaw};
use crate::math::Real;
use glam::{DMat3, DQuat, DVec3};
use serde::{Deserialize, Serialize};
use std::ops::Range;

/// How the rotation of a 3D body moves.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Rotation {
    /// Turned by the torques.
    Free,
    /// Held at its initial orientation.
    Fixed,
    /// Turned by the torque about this world axis (a unit vector) only.
    About(DVec3),
    /// Turned about this world axis (a unit vector) at the angular velocity of the law [rad/s].
    Prescribed(DVec3, VelocityLaw),
}

/// A rigid body with six degrees of freedom.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RigidBody3 {
    /// Mass \[kg\].
    pub mass: Real,
    /// Principal moments of inertia about the centre of mass, `(I₁, I₂, I₃)` \[kg m²\].
    pub inertia: DVec3,
    /// Motion of x, y and z.
    pub translation: [Motion; 3],
    /// Motion of the orientation.
    pub rotation: Rotation,
    /// Centre of mass at t = 0 \[m\].
    pub pos0: DVec3,
    /// Centre of mass \[m\].
    pub pos: DVec3,
    /// Velocity of the centre of mass [m/s].
    pub vel: DVec3,
    /// Orientation: body (principal) frame to world, a unit quaternion.
    pub q: DQuat,
    /// Angular momentum about the centre of mass, world frame [kg m²/s].
    pub angular_momentum: DVec3,
    /// Force on the body, gravity included \[N\].
    pub force: DVec3,
    /// Torque about the centre of mass, world frame \[N m\].
    pub torque: DVec3,
}

impl RigidBody3 {
    /// A free body at rest at `pos` with orientation `q`.
    pub fn new(mass: Real, inertia: DVec3, pos: DVec3, q: DQuat) -> Self {
        Self {
            mass,
            inertia,
            translation: [Motion::Free, Motion::Free, Motion::Free],
            rotation: Rotation::Free,
            pos0: pos,
            pos,
            vel: DVec3::ZERO,
            q: q.normalize(),
            angular_momentum: DVec3::ZERO,
            force: DVec3::ZERO,
            torque: DVec3::ZERO,
        }
    }

    /// The angular velocity, world frame [rad/s].
    pub fn omega(&self) -> DVec3 {
        let pi = self.q.inverse() * self.angular_momentum;
        self.q * (pi / self.inertia)
    }

    /// Sets the angular velocity (world frame) [rad/s]: `L = q I q⁻¹ ω`.
    pub fn set_omega(&mut self, omega: DVec3) {
        let body = self.q.inverse() * omega;
        self.angular_momentum = self.q * (self.inertia * body);
    }

    /// Kinetic energy, translation and rotation \[J\].
    pub fn kinetic_energy(&self) -> Real {
        let pi = self.q.inverse() * self.angular_momentum;
        0.5 * self.mass * self.vel.length_squared() + 0.5 * (pi * pi / self.inertia).element_sum()
    }

    /// Half a kick with the current force and torque: the free degrees of freedom only.
    pub fn kick(&mut self, dt_half: Real) {
        let a = self.force / self.mass;
        for d in 0..3 {
            if matches!(self.translation[d], Motion::Free) {
                self.vel[d] += dt_half * a[d];
            }
        }
        match &self.rotation {
            Rotation::Free => self.angular_momentum += dt_half * self.torque,
            Rotation::About(axis) => {
                let along = self.angular_momentum.dot(*axis) + dt_half * self.torque.dot(*axis);
                self.angular_momentum = along * *axis;
            }
            Rotation::Fixed | Rotation::Prescribed(..) => {}
        }
    }

    /// The moment of inertia about the world axis `axis` (a unit vector) \[kg m²\].
    pub fn inertia_about(&self, axis: DVec3) -> Real {
        let body = self.q.inverse() * axis;
        (body * body * self.inertia).element_sum()
    }

    /// Drift from time `t` to `t + dt` (t ≥ 0): free translations with their velocity, prescribed
    /// ones to the exact integral of their law; a free rotation by the splitting of the module
    /// doc. Returns the mean velocity over the step, which the boundary particles move with.
    pub fn drift(&mut self, t: Real, dt: Real) -> DVec3 {
        let before = self.pos;
        for d in 0..3 {
            self.pos[d] = match &self.translation[d] {
                Motion::Free => self.pos[d] + dt * self.vel[d],
                Motion::Fixed => self.pos[d],
                Motion::Prescribed(law) => self.pos0[d] + law.displacement(t + dt),
            };
        }
        match &self.rotation {
            Rotation::Free => self.rotate_free(dt),
            Rotation::Fixed => {}
            Rotation::About(axis) => {
                let rate = self.angular_momentum.dot(*axis) / self.inertia_about(*axis);
                self.q = (DQuat::from_axis_angle(*axis, dt * rate) * self.q).normalize();
            }
            Rotation::Prescribed(axis, law) => {
                let angle = law.displacement(t + dt) - law.displacement(t);
                self.q = (DQuat::from_axis_angle(*axis, angle) * self.q).normalize();
                self.set_omega(law.velocity(t + dt) * *axis);
            }
        }
        (self.pos - before) / dt
    }

    /// Sets prescribed velocities to their law at `t` (after the second kick).
    pub fn prescribe_velocity(&mut self, t: Real) {
        for d in 0..3 {
            if let Motion::Prescribed(law) = &self.translation[d] {
                self.vel[d] = law.velocity(t);
            }
        }
    }

    /// The torque-free rotation over `dt`: sub-steps about body axes 1, 2, 3, 2, 1.
    fn rotate_free(&mut self, dt: Real) {
        let mut pi = self.q.inverse() * self.angular_momentum;
        let mut q = self.q;
        for (axis, h) in [(0, 0.5), (1, 0.5), (2, 1.0), (1, 0.5), (0, 0.5)] {
            let angle = h * dt * pi[axis] / self.inertia[axis];
            let e = DVec3::AXES[axis];
            pi = DQuat::from_axis_angle(e, -angle) * pi;
            q *= DQuat::from_axis_angle(e, angle);
        }
        // The world angular momentum is unchanged by a free rotation, so it is kept as it was
        // (not carried back as `q π q⁻¹`, which would differ by round-off).
        self.q = q.normalize();
    }
}

/// A 3D body of the solver: a [`RigidBody3`] with its name, its boundary particles, the velocities
/// it starts with and the fluids' loads. `rigid.force` and `rigid.torque` are what its kicks take:
/// the fluids' loads and gravity, zero while it is held.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Body3 {
    /// Name, for outputs and messages.
    pub name: String,
    /// The dynamics.
    pub rigid: RigidBody3,
    /// Velocity given to the free translations at t = 0 [m/s].
    pub vel0: DVec3,
    /// Angular velocity given to a free rotation at t = 0, world frame [rad/s].
    pub omega0: DVec3,
    /// Force of the fluids, without gravity \[N\].
    pub force: DVec3,
    /// Torque of the fluids about the centre of mass \[N m\].
    pub torque: DVec3,
    /// Acceleration of the centre of mass [m/s²].
    pub acc: DVec3,
    /// First boundary particle of the body.
    pub first: usize,
    /// One past its last boundary particle.
    pub last: usize,
}

impl Body3 {
    /// A body of `rigid` at rest; `first..last` are its boundary particles.
    pub fn new(name: String, rigid: RigidBody3, first: usize, last: usize) -> Self {
        Self {
            name,
            rigid,
            vel0: DVec3::ZERO,
            omega0: DVec3::ZERO,
            force: DVec3::ZERO,
            torque: DVec3::ZERO,
            acc: DVec3::ZERO,
            first,
            last,
        }
    }
}

impl RigidBody<DVec3> for Body3 {
    fn name(&self) -> &str {
        &self.name
    }
    fn particles(&self) -> Range<usize> {
        self.first..self.last
    }
    fn invalid(&self) -> Option<String> {
        let (m, i) = (self.rigid.mass, self.rigid.inertia);
        (!(m > 0.0 && m.is_finite() && i.min_element() >= 0.0 && i.is_finite()))
            .then(|| format!("mass {m} and inertia {i} must be positive"))
    }
    fn position(&self) -> DVec3 {
        self.rigid.pos
    }
    fn velocity(&self) -> DVec3 {
        self.rigid.vel
    }
    fn angular_velocity(&self) -> DVec3 {
        if self.rigid.inertia.min_element() > 0.0 {
            self.rigid.omega()
        } else {
            DVec3::ZERO
        }
    }
    fn acceleration(&self) -> DVec3 {
        self.acc
    }
    fn mass(&self) -> Real {
        self.rigid.mass
    }
    fn kinetic_energy(&self) -> Real {
        self.rigid.kinetic_energy()
    }
    fn angular_momentum(&self) -> DVec3 {
        let r = &self.rigid;
        r.mass * r.pos.cross(r.vel) + r.angular_momentum
    }
    fn start(&mut self) {
        let r = &mut self.rigid;
        for d in 0..3 {
            r.vel[d] = match &r.translation[d] {
                Motion::Free => self.vel0[d],
                Motion::Fixed => 0.0,
                Motion::Prescribed(law) => law.velocity(0.0),
            };
        }
        let omega = match &r.rotation {
            Rotation::Free => self.omega0,
            Rotation::About(axis) => self.omega0.dot(*axis) * *axis,
            Rotation::Fixed => DVec3::ZERO,
            Rotation::Prescribed(axis, law) => law.velocity(0.0) * *axis,
        };
        r.set_omega(omega);
    }
    fn update_acceleration(&mut self, gravity: DVec3, t: Real, held: bool) {
        let r = &mut self.rigid;
        if held {
            (r.force, r.torque, self.acc) = (DVec3::ZERO, DVec3::ZERO, DVec3::ZERO);
            return;
        }
        r.force = self.force + r.mass * gravity;
        r.torque = self.torque;
        for d in 0..3 {
            self.acc[d] = match &r.translation[d] {
                Motion::Free => r.force[d] / r.mass,
                Motion::Fixed => 0.0,
                Motion::Prescribed(law) => law.acceleration(t),
            };
        }
    }
    fn kick(&mut self, dt_half: Real) {
        self.rigid.kick(dt_half)
    }
    fn drift(&mut self, t: Real, dt: Real) -> (DVec3, DVec3) {
        let q0 = self.rigid.q;
        let v = self.rigid.drift(t, dt);
        // The mean angular velocity of the turn over the step.
        let (axis, angle) = (self.rigid.q * q0.inverse()).to_axis_angle();
        let angle = if angle > std::f64::consts::PI {
            angle - std::f64::consts::TAU
        } else {
            angle
        };
        (v, axis * (angle / dt))
    }
    fn prescribe_velocity(&mut self, t: Real) {
        self.rigid.prescribe_velocity(t)
    }
    fn place(&self, s: DVec3) -> DVec3 {
        self.rigid.pos + self.rigid.q * s
    }
    fn turn(&self, v: DVec3) -> DVec3 {
        self.rigid.q * v
    }
    fn point_velocity(&self, r: DVec3, vel: DVec3, omega: DVec3) -> DVec3 {
        vel + omega.cross(r - self.rigid.pos)
    }
    fn set_loads(&mut self, force: DVec3, torque: DVec3) {
        (self.force, self.torque) = (force, torque);
    }
    fn loads(&self) -> (DVec3, DVec3) {
        (self.force, self.torque)
    }
    fn row(&self) -> Vec<Real> {
        let r = &self.rigid;
        let q = r.q;
        let w = self.angular_velocity();
        let mut row = r.pos.to_array().to_vec();
        row.extend([q.w, q.x, q.y, q.z]);
        for v in [r.vel, w, self.acc, self.force, self.torque] {
            row.extend(v.to_array());
        }
        row
    }
}

/// The principal moments `(I₁, I₂, I₃)` (ascending) of a symmetric inertia tensor and the rotation
/// from the principal frame to the tensor's frame (`tensor = R diag(I) Rᵀ`), by cyclic Jacobi
/// rotations to round-off.
pub fn principal_axes(tensor: DMat3) -> (DVec3, DQuat) {
    let mut a = [[0.0; 3]; 3];
    for (i, row) in a.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = tensor.col(j)[i];
        }
    }
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let scale = (0..3)
        .map(|i| a[i][i].abs())
        .fold(0.0, Real::max)
        .max(1e-300);
    for _sweep in 0..50 {
        let off = a[0][1].abs() + a[0][2].abs() + a[1][2].abs();
        if off <= 1e-15 * scale {
            break;
        }
        for (p, r) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][r].abs() <= 1e-300 {
                continue;
            }
            let theta = (a[r][r] - a[p][p]) / (2.0 * a[p][r]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            for k in 0..3 {
                let (akp, akr) = (a[k][p], a[k][r]);
                a[k][p] = c * akp - s * akr;
                a[k][r] = s * akp + c * akr;
            }
            for k in 0..3 {
                let (apk, ark) = (a[p][k], a[r][k]);
                a[p][k] = c * apk - s * ark;
                a[r][k] = s * apk + c * ark;
            }
            for row in v.iter_mut() {
                let (vp, vr) = (row[p], row[r]);
                row[p] = c * vp - s * vr;
                row[r] = s * vp + c * vr;
            }
        }
    }
    let mut order = [0, 1, 2];
    order.sort_by(|&i, &j| a[i][i].total_cmp(&a[j][j]));
    let column = |j: usize| DVec3::new(v[0][j], v[1][j], v[2][j]);
    let (e1, e2) = (column(order[0]), column(order[1]));
    // A right-handed frame: the third axis is the cross product of the first two.
    let e3 = e1.cross(e2);
    let moments = DVec3::new(
        a[order[0]][order[0]],
        a[order[1]][order[1]],
        a[order[2]][order[2]],
    );
    (moments, DQuat::from_mat3(&DMat3::from_cols(e1, e2, e3)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bodies::VelocityLaw;

    fn top(inertia: DVec3, omega_body: DVec3) -> RigidBody3 {
        let q = DQuat::from_axis_angle(DVec3::new(1.0, 2.0, 0.5).normalize(), 0.7);
        let mut b = RigidBody3::new(2.0, inertia, DVec3::ZERO, q);
        b.set_omega(q * omega_body);
        b
    }

    fn run(b: &mut RigidBody3, dt: Real, steps: usize) {
        for i in 0..steps {
            b.kick(0.5 * dt);
            b.drift(i as Real * dt, dt);
            b.kick(0.5 * dt);
        }
    }

    /// A torque-free symmetric top (I₁ = I₂ = 1, I₃ = 3 kg m²) spun mostly about its axis: in the
    /// body frame `ω₃` stays and `(ω₁, ω₂)` turns at `Ω = (I₃ − I₁) ω₃ / I₁` (the closed form);
    /// in the world frame the axis precesses about `L` at `|L|/I₁` at a constant angle. Over 10 s
    /// (40 body-frame turns) at dt = 1 ms: the body rate within 1e-4 of the closed form (the
    /// splitting's phase error, ∝ dt²) and the energy within 1e-7 (the world `L` is kept by
    /// construction).
    #[test]
    fn a_torque_free_symmetric_top_precesses_as_the_closed_form() {
        let (i1, i3) = (1.0, 3.0);
        let w0 = DVec3::new(0.3, 0.0, 2.0);
        let mut b = top(DVec3::new(i1, i1, i3), w0);
        let (l0, e0) = (b.angular_momentum, b.kinetic_energy());
        let axis0 = b.q * DVec3::Z;
        let cone = axis0.angle_between(l0);
        let (dt, steps) = (1e-3, 10_000);
        run(&mut b, dt, steps);
        let t = dt * steps as Real;
        let big_omega = (i3 - i1) * w0.z / i1;
        let exact = DVec3::new(
            w0.x * (big_omega * t).cos(),
            w0.x * (big_omega * t).sin(),
            w0.z,
        );
        let body = b.q.inverse() * b.omega();
        assert!(
            (body - exact).length() < 1e-4,
            "body rate {body:?} vs {exact:?}"
        );
        let e = b.kinetic_energy();
        assert!(((e - e0) / e0).abs() < 1e-7, "energy {e} vs {e0}");
        // World frame: the axis keeps its angle to L and turns about it at |L|/I₁.
        let axis = b.q * DVec3::Z;
        assert!((axis.angle_between(l0) - cone).abs() < 1e-6);
        let l_hat = l0.normalize();
        let perp = |a: DVec3| (a - a.dot(l_hat) * l_hat).normalize();
        let (p0, p1) = (perp(axis0), perp(axis));
        let turned = p0.cross(p1).dot(l_hat).atan2(p0.dot(p1));
        let expected = (l0.length() / i1 * t).rem_euclid(std::f64::consts::TAU);
        let expected = if expected > std::f64::consts::PI {
            expected - std::f64::consts::TAU
        } else {
            expected
        };
        assert!(
            (turned - expected).abs() < 1e-3,
            "precession {turned} vs {expected}"
        );
    }

    /// A body spun near its intermediate axis tumbles (the tennis-racket flip), and still keeps
    /// its energy within 1e-6 over 20 s.
    #[test]
    fn a_tumbling_body_keeps_its_energy() {
        let mut b = top(DVec3::new(1.0, 2.0, 3.0), DVec3::new(0.01, 3.0, 0.01));
        let e0 = b.kinetic_energy();
        let axis0 = b.q * DVec3::Y;
        let mut flipped = false;
        for _ in 0..20 {
            run(&mut b, 1e-3, 1000);
            flipped |= (b.q * DVec3::Y).dot(axis0) < -0.9;
        }
        assert!(flipped, "the intermediate axis flips");
        let e = b.kinetic_energy();
        assert!(((e - e0) / e0).abs() < 1e-6, "energy {e} vs {e0}");
    }

    /// Under a constant force and torque-free, a free translation is the exact parabola (the
    /// leapfrog is exact for a constant acceleration); a fixed axis stays; a prescribed axis moves
    /// by its law.
    #[test]
    fn translations_are_free_fixed_or_prescribed() {
        let mut b = RigidBody3::new(4.0, DVec3::ONE, DVec3::new(1.0, 2.0, 3.0), DQuat::IDENTITY);
        b.translation[1] = Motion::Fixed;
        b.translation[2] = Motion::Prescribed(VelocityLaw::Constant(-2.0));
        b.force = DVec3::new(8.0, 8.0, 8.0);
        b.vel = DVec3::new(0.5, 0.0, -2.0);
        let (dt, steps) = (0.01, 100);
        for i in 0..steps {
            let t = i as Real * dt;
            b.kick(0.5 * dt);
            b.drift(t, dt);
            b.kick(0.5 * dt);
            b.prescribe_velocity(t + dt);
        }
        let t = dt * steps as Real;
        assert!((b.pos.x - (1.0 + 0.5 * t + 0.5 * 2.0 * t * t)).abs() < 1e-12);
        assert_eq!(b.pos.y, 2.0);
        assert!((b.pos.z - (3.0 - 2.0 * t)).abs() < 1e-12);
        assert_eq!(b.q, DQuat::IDENTITY);
    }

    /// A hinge: under a constant torque with a part along the axis, the body turns about the axis
    /// by `½ (τ·a / I_a) t²` exactly (the leapfrog is exact for a constant rate of change), the
    /// axis itself stays put, and the torque across the axis does nothing; a prescribed rotation
    /// turns by the integral of its law.
    #[test]
    fn a_rotation_is_free_about_one_axis_or_prescribed() {
        let axis = DVec3::new(1.0, 1.0, 0.0).normalize();
        let q0 = DQuat::from_axis_angle(DVec3::Z, 0.3);
        let mut b = RigidBody3::new(1.0, DVec3::new(1.0, 2.0, 3.0), DVec3::ZERO, q0);
        b.rotation = Rotation::About(axis);
        b.torque = 0.6 * axis + DVec3::new(0.0, 0.0, 5.0);
        let i_a = b.inertia_about(axis);
        let (dt, steps) = (1e-3, 2000);
        run(&mut b, dt, steps);
        let t = dt * steps as Real;
        let turned = b.q * q0.inverse();
        let (turned_axis, angle) = turned.to_axis_angle();
        assert!((angle - 0.5 * 0.6 / i_a * t * t).abs() < 1e-9, "{angle}");
        assert!((turned_axis - axis).length() < 1e-9, "{turned_axis:?}");
        assert!((b.inertia_about(axis) - i_a).abs() < 1e-12);
        let mut p = RigidBody3::new(1.0, DVec3::ONE, DVec3::ZERO, DQuat::IDENTITY);
        p.rotation = Rotation::Prescribed(DVec3::X, VelocityLaw::Constant(2.0));
        run(&mut p, 1e-3, 500);
        let (x, angle) = p.q.to_axis_angle();
        assert!((angle - 1.0).abs() < 1e-12 && (x - DVec3::X).length() < 1e-12);
        assert!((p.omega() - DVec3::new(2.0, 0.0, 0.0)).length() < 1e-12);
    }

    /// The principal axes of a tensor built from known moments and a known rotation: the moments
    /// in ascending order and a rotation that diagonalises the tensor, to round-off.
    #[test]
    fn principal_axes_diagonalise_a_rotated_tensor() {
        let r = DQuat::from_axis_angle(DVec3::new(0.3, -1.0, 0.6).normalize(), 1.1);
        let m = DMat3::from_quat(r);
        let tensor = m * DMat3::from_diagonal(DVec3::new(5.0, 2.0, 3.5)) * m.transpose();
        let (moments, axes) = principal_axes(tensor);
        assert!((moments - DVec3::new(2.0, 3.5, 5.0)).length() < 1e-12);
        let a = DMat3::from_quat(axes);
        let diagonal = a.transpose() * tensor * a;
        for i in 0..3 {
            for j in 0..3 {
                let want = if i == j { moments[i] } else { 0.0 };
                assert!((diagonal.col(j)[i] - want).abs() < 1e-12, "{diagonal:?}");
            }
        }
        assert!((a.determinant() - 1.0).abs() < 1e-12, "right-handed");
    }
}
