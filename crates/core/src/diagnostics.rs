//! Global diagnostics of a simulation: energies, momenta, mass per fluid, extreme densities and speeds,
//! and crossings of boundary lines. Computed on demand (at output times), never inside the step.

use crate::bodies::RigidBody;
use crate::math::{Real, Vec2, Vector};
use crate::simulation::Simulation;

/// Per-fluid figures.
#[derive(Clone, Debug, PartialEq)]
pub struct FluidDiagnostics {
    /// Total mass [kg/m].
    pub mass: Real,
    /// Smallest density [kg/m³].
    pub rho_min: Real,
    /// Largest density [kg/m³].
    pub rho_max: Real,
    /// Number of particles.
    pub count: usize,
}

/// A snapshot of the global state.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostics<V: Vector = Vec2> {
    /// Simulated time \[s\].
    pub time: Real,
    /// Steps taken.
    pub step: u64,
    /// Last time step \[s\].
    pub dt: Real,
    /// `½ Σ m v²` of the fluids, plus `½ M V² + ½ I Ω²` of the bodies [J/m].
    pub kinetic_energy: Real,
    /// `Σ m u(x)` of the fluids in the body-force potential, plus `−M g·R` of the bodies [J/m].
    pub potential_energy: Real,
    /// Elastic energy of the fluids `Σ m ∫ (P − P_bg)/ρ² dρ` [J/m].
    pub internal_energy: Real,
    /// `Σ m v` of the fluids plus `Σ M V` of the bodies [kg/s].
    pub momentum: V,
    /// `Σ m r × v` about the origin, plus `M R × V + I Ω` of the bodies [kg m/s].
    pub angular_momentum: V::Spin,
    /// Largest fluid speed [m/s].
    pub max_speed: Real,
    /// Largest fluid speed at any step since t = 0, this one included (while settling: since the
    /// settling began) [m/s].
    pub peak_speed: Real,
    /// Boundary-line crossings since the start.
    pub crossings: u64,
    /// One entry per fluid, in the order of `Simulation::fluids`.
    pub fluids: Vec<FluidDiagnostics>,
}

impl<V: Vector> Diagnostics<V> {
    /// Gathers the diagnostics of `sim`.
    pub fn of(sim: &Simulation<V>) -> Self {
        let fp = &sim.particles;
        let mut fluids: Vec<FluidDiagnostics> = sim
            .fluids
            .iter()
            .map(|_| FluidDiagnostics {
                mass: 0.0,
                rho_min: Real::INFINITY,
                rho_max: 0.0,
                count: 0,
            })
            .collect();
        let (mut ke, mut pe, mut ie, mut mom, mut ang, mut vmax) =
            (0.0, 0.0, 0.0, V::ZERO, V::SPIN_ZERO, 0.0);
        // Sum in particle-id order so the figures do not depend on the cell ordering.
        for i in sim.id_order() {
            let i = i as usize;
            let (m, v, x, rho) = (fp.mass[i], fp.vel[i], fp.pos[i], fp.rho[i]);
            let fl = &sim.fluids[fp.fluid[i] as usize];
            ke += 0.5 * m * v.length_squared();
            pe += m * sim.params.body_force.potential(x);
            ie += m * elastic_energy_per_mass(fl, rho);
            mom += v * m;
            ang += x.cross(v) * m;
            vmax = Real::max(vmax, v.length());
            let d = &mut fluids[fp.fluid[i] as usize];
            d.mass += m;
            d.rho_min = d.rho_min.min(rho);
            d.rho_max = d.rho_max.max(rho);
            d.count += 1;
        }
        for b in &sim.bodies {
            ke += b.kinetic_energy();
            pe -= b.mass() * sim.params.body_force.gravity.dot(b.position());
            mom += b.velocity() * b.mass();
            ang += b.angular_momentum();
        }
        Self {
            time: sim.time,
            step: sim.step_count,
            dt: sim.dt,
            kinetic_energy: ke,
            potential_energy: pe,
            internal_energy: ie,
            momentum: mom,
            angular_momentum: ang,
            max_speed: vmax,
            peak_speed: sim.peak_speed.max(vmax),
            crossings: sim.crossings,
            fluids,
        }
    }
}

/// `∫_{ρ0}^{ρ} (P − P_bg)/ρ'² dρ'` for the fluid's EOS [J/kg], in closed form.
fn elastic_energy_per_mass(f: &crate::fluid::Fluid, rho: Real) -> Real {
    // P − P_bg = B [(ρ/ρ0)^γ − 1]; ∫ B (ρ'^γ/ρ0^γ − 1)/ρ'² dρ' = B [ρ'^(γ−1)/((γ−1) ρ0^γ) + 1/ρ'].
    let (b, g, r0) = (f.stiffness(), f.gamma(), f.rho0);
    let prim = |r: Real| b * (r.powf(g - 1.0) / ((g - 1.0) * r0.powf(g)) + 1.0 / r);
    prim(rho) - prim(r0)
}
