//! From a case to a [`Simulation`] (physics.md §1, §5, §6).
//!
//! - **Lattice**: candidate points `domain.min + (i + ½, j + ½) dx`; each takes the fluid of the last
//!   region containing it, points in no region stay empty.
//! - **Hydrostatic start** (§5): down each lattice column from its top, the first filled point after
//!   an empty gap (or the top) has gauge pressure `ρ0 |g_y| dx/2`, each next one adds
//!   `|g_y| dx (ρ0_upper + ρ0_lower)/2` (gravity pointing up walks the columns upward). A region with a
//!   `pressure_paraboloid` uses `peak (1 − r²/R²)` instead. Density from the inverted EOS, mass
//!   `ρ dx²`, so every particle starts with the lattice volume dx².
//! - **Walls**: boundary particles at spacing `dx/β` ([`crate::shapes::wall_particles`]).
//! - **Setback** (§6, ours): a wall holds a pressure at one gap only, so every fluid point within 2.5 dx
//!   of a wall segment is removed when it is closer than the balance gap less dx/2 (so the lattice layer nearest the gap is kept) for its absolute pressure
//!   `P = P_bg + p_gauge`, `ratio = K · 2m_k/(m_a + m_k) / (P/ρ)`, gap in `[0.5, 2.0] dx`. The gap comes
//!   from a table of [`balance_ratio`] at 0.5, 0.51, …, 2.0 dx, inverted by linear interpolation.

use crate::error::CaseError;
use crate::schema::Case;
use crate::shapes::{SegmentIndex, Shape, merge_particles, wall_particles};
use crate::validate::MAX_PARTICLES;
use airwater_core::particles::{BoundaryParticles, FluidParticles};
use airwater_core::physics::PhysicsParams;
use airwater_core::physics::body_force::BodyForce;
use airwater_core::physics::boundary_force::{balance_ratio, mass_factor};
use airwater_core::{Real, Settings, Simulation, Vector};

/// Smallest gap a wall is asked to hold [dx].
pub const MIN_GAP: Real = 0.5;
/// Largest gap a wall is asked to hold [dx].
pub const MAX_GAP: Real = 2.0;
/// Step of the balance-gap table [dx].
const GAP_STEP: Real = 0.01;
/// Fluid points farther than this from every wall are never set back [dx].
const SETBACK_REACH: Real = 2.5;

/// A built case: the simulation and the probes `(name, position [m])`.
#[derive(Debug)]
pub struct Built {
    /// The simulation at its start (initial forces evaluated).
    pub simulation: Simulation,
    /// Pressure probes: name and position [m].
    pub probes: Vec<(String, Vector)>,
}

/// `balance_ratio` tabulated over the gaps `MIN_GAP..=MAX_GAP`, inverted by linear interpolation.
pub(crate) struct GapTable {
    ratios: Vec<Real>,
}

impl GapTable {
    pub(crate) fn new(h_over_dx: Real, beta: Real) -> Self {
        let n = ((MAX_GAP - MIN_GAP) / GAP_STEP).round() as usize;
        Self {
            ratios: (0..=n)
                .map(|k| balance_ratio(Self::gap_at(k), h_over_dx, beta))
                .collect(),
        }
    }

    fn gap_at(k: usize) -> Real {
        MIN_GAP + k as Real * GAP_STEP
    }

    /// The gap [dx] that holds `ratio`, as `balance_gap(ratio, h/dx, β, MIN_GAP, MAX_GAP)` does.
    pub(crate) fn gap(&self, ratio: Real) -> Real {
        if ratio.is_nan() || ratio <= 0.0 || ratio.is_infinite() {
            return MAX_GAP;
        }
        if self.ratios.first().is_some_and(|&r0| r0 >= ratio) {
            return MIN_GAP;
        }
        match self.ratios.iter().position(|&r| r >= ratio) {
            None => MAX_GAP,
            Some(k) => {
                let (r0, r1) = (self.ratios[k - 1], self.ratios[k]);
                let t = if r1 > r0 && r0.is_finite() {
                    ((ratio - r0) / (r1 - r0)).clamp(0.0, 1.0)
                } else {
                    1.0
                };
                Self::gap_at(k - 1) + t * GAP_STEP
            }
        }
    }
}

/// A filled lattice point before the setback.
struct Candidate {
    pos: Vector,
    fluid: u16,
    region: usize,
    gauge: Real,
}

fn v(p: [Real; 2]) -> Vector {
    Vector::new(p[0], p[1])
}

impl Case {
    /// Builds the simulation: lattice, hydrostatic start, walls, setback, and the core's initial
    /// force evaluation. Validates first, so any case value is safe here.
    pub fn build(&self) -> Result<Built, CaseError> {
        let origin = format!("case \"{}\"", self.name);
        let case = self.resolved();
        case.validate(&origin)?;
        build_resolved(&case, &origin)
    }
}

fn build_resolved(case: &Case, origin: &str) -> Result<Built, CaseError> {
    let p_bg = case.background_pressure();
    let fluids: Vec<_> = case.fluids.iter().map(|f| f.to_fluid(p_bg)).collect();
    let dx = case.resolution.dx;
    let h_over_dx = case.resolution.h_over_dx;
    let beta = case.resolution.boundary_ratio;
    let domain_min = v(case.domain.min);
    let domain_max = v(case.domain.max);
    let gravity = v(case.physics.gravity);

    // Walls.
    let mut wall = Vec::new();
    let mut segments = Vec::new();
    for w in &case.walls {
        let line = w.polyline();
        segments.extend(
            line.windows(2)
                .map(|s| (v(s[0]), v(s[1])))
                .filter(|(a, b)| a != b),
        );
        merge_particles(
            &mut wall,
            wall_particles(&line, dx / beta),
            1e-6 * dx / beta,
        );
    }
    let mut boundary = BoundaryParticles::default();
    for &(p, n) in &wall {
        boundary.push_wall(p, n);
    }

    // Lattice, column by column.
    let shapes: Vec<Shape> = case.regions.iter().map(Shape::of).collect();
    let region_fluid: Vec<u16> = case
        .regions
        .iter()
        .map(|r| {
            case.fluids
                .iter()
                .position(|f| f.name == r.fluid)
                .unwrap_or(0) as u16
        })
        .collect();
    let bboxes: Vec<(Vector, Vector)> = shapes.iter().map(Shape::bbox).collect();
    let (ulo, uhi) = bboxes
        .iter()
        .fold((domain_max, domain_min), |(lo, hi), &(a, b)| {
            (lo.min(a), hi.max(b))
        });
    let index_range = |lo: Real, hi: Real, origin: Real| {
        // Lattice indices k with origin + (k + ½) dx in [lo, hi], widened by one for round-off.
        let first = ((lo - origin) / dx - 0.5).ceil() - 1.0;
        let last = ((hi - origin) / dx - 0.5).floor() + 1.0;
        (first.max(0.0) as i64, last as i64)
    };
    let (i0, i1) = index_range(ulo.x, uhi.x, domain_min.x);
    let g_abs = gravity.y.abs();
    let downward = gravity.y <= 0.0;
    let mut candidates: Vec<Candidate> = Vec::new();
    let mut intervals = Vec::new();
    let mut js: Vec<(i64, i64)> = Vec::new();
    let mut column: Vec<(i64, usize)> = Vec::new();
    for i in i0..=i1 {
        let x = domain_min.x + (i as Real + 0.5) * dx;
        js.clear();
        for (r, shape) in shapes.iter().enumerate() {
            if x < bboxes[r].0.x - dx || x > bboxes[r].1.x + dx {
                continue;
            }
            intervals.clear();
            shape.column_intervals(x, &mut intervals);
            for &(lo, hi) in &intervals {
                js.push(index_range(lo, hi, domain_min.y));
            }
        }
        js.sort_unstable();
        column.clear();
        let mut next_j = i64::MIN;
        for &(a, b) in &js {
            for j in a.max(next_j)..=b {
                let pos = Vector::new(x, domain_min.y + (j as Real + 0.5) * dx);
                if let Some(r) = (0..shapes.len()).rev().find(|&r| shapes[r].contains(pos)) {
                    column.push((j, r));
                }
            }
            next_j = next_j.max(b.saturating_add(1));
        }
        if candidates.len() + column.len() > MAX_PARTICLES {
            return Err(CaseError::at(
                origin,
                "resolution.dx",
                format!("the regions hold more than {MAX_PARTICLES} particles at dx = {dx}"),
            ));
        }
        // Hydrostatic walk from the top of the column (from the bottom if gravity points up).
        let start = candidates.len();
        let order: Box<dyn Iterator<Item = &(i64, usize)>> = if downward {
            Box::new(column.iter().rev())
        } else {
            Box::new(column.iter())
        };
        let mut prev: Option<(i64, Real)> = None;
        let mut gauge = 0.0;
        for &(j, r) in order {
            let f = region_fluid[r];
            let rho0 = fluids[f as usize].rho0;
            gauge = match prev {
                Some((pj, prho0)) if (pj - j).abs() == 1 => {
                    gauge + g_abs * dx * 0.5 * (prho0 + rho0)
                }
                _ => 0.5 * rho0 * g_abs * dx,
            };
            prev = Some((j, rho0));
            candidates.push(Candidate {
                pos: Vector::new(x, domain_min.y + (j as Real + 0.5) * dx),
                fluid: f,
                region: r,
                gauge,
            });
        }
        for c in &mut candidates[start..] {
            if let Some(pp) = &case.regions[c.region].pressure_paraboloid {
                let r2 = (c.pos - v(pp.center)).length_squared();
                c.gauge = pp.peak * (1.0 - r2 / (pp.radius * pp.radius));
            }
        }
    }

    // Setback from the walls, and the particles.
    let max_rho0 = fluids.iter().map(|f| f.rho0).fold(0.0, Real::max);
    let boundary_mass = max_rho0 * dx * dx / beta;
    let index = SegmentIndex::new(segments, SETBACK_REACH * dx);
    let table = (!case.walls.is_empty()).then(|| GapTable::new(h_over_dx, beta));
    let mut particles = FluidParticles::default();
    for c in candidates {
        let fluid = &fluids[c.fluid as usize];
        let rho = fluid.density_at_gauge(c.gauge);
        let mass = rho * dx * dx;
        if let (Some(table), Some(d)) = (&table, index.nearest(c.pos)) {
            let p = p_bg + c.gauge;
            let ratio = fluid.k_wall * mass_factor(mass, boundary_mass) / (p / rho);
            // Keep the lattice layer nearest to the balance gap: a layer half a dx off is pushed
            // gently into place, a whole dx off it is kicked (physics.md §6).
            if d < (table.gap(ratio) - 0.5) * dx * (1.0 - 1e-9) {
                continue;
            }
        }
        let region = &case.regions[c.region];
        let mut vel = v(region.velocity);
        if let Some(g) = region.velocity_gradient {
            vel += Vector::new(
                g[0][0] * c.pos.x + g[0][1] * c.pos.y,
                g[1][0] * c.pos.x + g[1][1] * c.pos.y,
            );
        }
        particles.push(c.pos, vel, rho, mass, c.fluid);
    }

    let params = PhysicsParams {
        alpha: case.physics.viscosity_alpha,
        viscosity_pairs: case.physics.viscosity_pairs.into(),
        epsilon: case.physics.interface_epsilon,
        body_force: BodyForce {
            gravity,
            central: case
                .physics
                .central_force
                .as_ref()
                .map(|cf| (v(cf.center), cf.omega * cf.omega)),
        },
        beta,
        boundary_volume: dx * dx / beta,
        boundary_mass,
    };
    let (settle_time, settle_damping) = crate::schema::default_settling(case);
    let settings = Settings {
        dx,
        h_over_dx,
        cfl: case.run.cfl,
        domain_min,
        domain_max,
        settle_time: case.run.settle_time.unwrap_or(settle_time),
        settle_damping: case.run.settle_damping.unwrap_or(settle_damping),
        dt_floor_fraction: case.run.dt_floor_fraction,
    };
    let simulation = Simulation::new(fluids, particles, boundary, params, settings)
        .map_err(|e| CaseError::whole(origin, format!("cannot build the simulation: {e}")))?;
    let probes = case
        .probes
        .iter()
        .map(|p| (p.name.clone(), v(p.position)))
        .collect();
    Ok(Built { simulation, probes })
}

#[cfg(test)]
mod tests {
    use super::*;
    use airwater_core::physics::boundary_force::balance_gap;

    #[test]
    fn gap_table_inverts_balance_ratio() {
        let table = GapTable::new(1.6, 2.0);
        for gap in [0.63, 1.0, 1.27, 1.5, 1.77, 1.95] {
            let ratio = balance_ratio(gap, 1.6, 2.0);
            assert!(
                (table.gap(ratio) - gap).abs() < 2e-3,
                "gap {gap}: {}",
                table.gap(ratio)
            );
            let exact = balance_gap(ratio, 1.6, 2.0, MIN_GAP, MAX_GAP);
            assert!((table.gap(ratio) - exact).abs() < 2e-3);
        }
        assert_eq!(table.gap(0.0), MAX_GAP);
        assert_eq!(table.gap(-1.0), MAX_GAP);
        assert_eq!(table.gap(Real::NAN), MAX_GAP);
        assert_eq!(table.gap(Real::INFINITY), MAX_GAP);
        assert_eq!(table.gap(1e-6), MIN_GAP);
        assert_eq!(table.gap(1e9), MAX_GAP);
    }
}
