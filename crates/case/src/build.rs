//! From a case to a [`Simulation`].
//!
//! - **Lattice**: candidate points `domain.min + (i + ½, j + ½) dx`; each takes the fluid of the last
//!   region containing it, points in no region stay empty.
//! - **Hydrostatic start**: down each lattice column from its top, the first filled point after
//!   an empty gap (or the top) has gauge pressure `ρ0 |g_y| dx/2`, each next one adds
//!   `|g_y| dx (ρ0_upper + ρ0_lower)/2` (gravity pointing up walks the columns upward). A region with a
//!   `pressure_paraboloid` uses `peak (1 − r²/R²)` instead. Density from the inverted EOS, mass
//!   `ρ dx²`, so every particle starts with the lattice volume dx².
//! - **Walls**: boundary particles at spacing `dx/β` ([`crate::shapes::wall_particles`]) on the case's
//!   polyline moved half a dx away from the side the fluid is on (ours): the boundary particles then
//!   stand where a lattice layer beyond the fluid's edge would, the fluid fills the geometry up to the
//!   given line, and a lattice aligned with the wall has its first layer at 1.0 dx from the particles —
//!   the gap at which the default wall strength balances it (`Case::default_wall_strength`). A
//!   segment with fluid on both sides (a baffle) or none stays where it is.
//! - **Setback**: lattice points closer than 1.0 dx to a boundary-particle line are left out.

use crate::error::CaseError;
use crate::hulls::Outline;
use crate::schema::{Case, DofMode, DofMotion, EosKind, Relax};
use crate::shapes::{SegmentIndex, Shape, merge_particles, wall_particles};
use crate::validate::MAX_PARTICLES;
use airwater_core::bodies::{Body, Motion, VelocityLaw};
use airwater_core::math::{cross, distance_to_segment, perp};
use airwater_core::particles::{BoundaryParticles, FluidParticles};
use airwater_core::physics::PhysicsParams;
use airwater_core::physics::body_force::BodyForce;
use airwater_core::physics::boundary_force;
use airwater_core::relax::RelaxReport;
use airwater_core::{Real, Settings, Simulation, Vector};
use std::collections::HashSet;

/// Fluid lattice points closer than this to a wall line are left out [dx] (a lattice aligned with the
/// wall has its first layer at 0.5 dx in front of the line, the wall's first row 0.5 dx behind it).
const SETBACK: Real = 0.35;
/// Depth of the band of boundary particles behind a wall line [dx] ([`boundary_force::BAND_DEPTH`]).
pub const WALL_DEPTH: Real = boundary_force::BAND_DEPTH;
/// Fluid points farther than this from every wall are never set back [dx].
const SETBACK_REACH: Real = 2.5;

/// Iterations of the relaxed start ([`airwater_core::relax`]).
const RELAX_ITERATIONS: usize = 1_000;

/// A built case: the simulation and the probes `(name, position [m])`.
#[derive(Debug)]
pub struct Built {
    /// The simulation at its start (initial forces evaluated).
    pub simulation: Simulation,
    /// Pressure probes: name and position [m].
    pub probes: Vec<(String, Vector)>,
    /// What the relaxed start did (`resolution.relax`).
    pub relaxed: RelaxReport,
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
    /// Refuses a case that would need more memory than is available
    /// ([`crate::memory::available_memory`]) before allocating anything.
    pub fn build(&self) -> Result<Built, CaseError> {
        self.build_within(crate::memory::available_memory())
    }

    /// [`Case::build`] within `memory` bytes: refuses the case, naming its estimate, when its
    /// [`Case::estimate`] exceeds them.
    pub fn build_within(&self, memory: u64) -> Result<Built, CaseError> {
        let origin = format!("case \"{}\"", self.name);
        let case = self.resolved();
        case.validate(&origin)?;
        case.check_memory(memory, &origin)?;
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
    // Walls: with the wall pressure model a band of boundary particles on the fluid lattice behind
    // each wall line, 3 dx deep — for a wall along the lattice, exactly the mirror image of the fluid,
    // so a particle beside the wall sees a complete, symmetric support; otherwise (or where a segment
    // has fluid on both sides or none) one row of particles on the line at spacing dx/β.
    let step = dx / beta;
    let mut wall: Vec<(Vector, Vector, bool)> = Vec::new();
    let mut taken: HashSet<(i64, i64)> = HashSet::new();
    let mut segments = Vec::new();
    // The mirror vector of each band particle, by its position's bits.
    let key = |p: Vector| (p.x.to_bits(), p.y.to_bits());
    let mut mirrors: std::collections::HashMap<(u64, u64), Vector> = Default::default();
    let wet = |p: Vector| shapes.iter().any(|s| s.contains(p));
    for w in &case.walls {
        let mut line: Vec<Vector> = Vec::new();
        for p in w.polyline() {
            if line.last() != Some(&v(p)) {
                line.push(v(p));
            }
        }
        let segs: Vec<(Vector, Vector)> = line.windows(2).map(|s| (s[0], s[1])).collect();
        segments.extend(segs.iter().copied());
        // The solid side of each segment relative to its normal perp(b − a): +1, −1, or 0 (none).
        let mut solid: Vec<Real> = segs
            .iter()
            .map(|&(a, b)| {
                let m = 0.5 * (a + b);
                let n = perp((b - a).normalize_or_zero()) * (0.5 * dx);
                match (wet(m + n), wet(m - n)) {
                    (true, false) => -1.0,
                    (false, true) => 1.0,
                    _ => 0.0,
                }
            })
            .collect();
        let closed = line.len() >= 4 && line[0] == line[line.len() - 1];
        if closed {
            // A closed wall is solid on one side all round: the side its wetted segments say.
            let area: Real = segs.iter().map(|&(a, b)| cross(a, b)).sum();
            let inward = area.signum();
            if let Some(&s0) = solid.iter().find(|&&s| s != 0.0) {
                let solid_inside = s0 == inward;
                let sign = if solid_inside { inward } else { -inward };
                solid.iter_mut().for_each(|s| *s = sign);
            }
        }
        if !case.physics.wall_pressure {
            merge_particles(&mut wall, wall_particles(&w.polyline(), step), 1e-6 * step);
            continue;
        }
        for (k, &(a, b)) in segs.iter().enumerate() {
            if solid[k] == 0.0 {
                merge_particles(
                    &mut wall,
                    wall_particles(&[[a.x, a.y], [b.x, b.y]], step),
                    1e-6 * step,
                );
            }
        }
        // Visit the lattice cells of each segment's band by sampling its strip at half a dx.
        let index = |p: Vector| {
            let q = (p - domain_min) / dx - Vector::splat(0.5);
            (q.x.round() as i64, q.y.round() as i64)
        };
        for (k, &(a, b)) in segs.iter().enumerate() {
            if solid[k] == 0.0 {
                continue;
            }
            let len = (b - a).length();
            let d = (b - a) / len;
            let n = perp(d);
            let (ns, no) = (
                (len / (0.5 * dx)).ceil() as i64,
                (WALL_DEPTH / 0.5).ceil() as i64,
            );
            for is in -no..=ns + no {
                for io in 0..=no {
                    let probe =
                        a + d * (is as Real * 0.5 * dx) + n * (solid[k] * io as Real * 0.5 * dx);
                    let (i, j) = index(probe);
                    if taken.contains(&(i, j)) {
                        continue;
                    }
                    let p = domain_min + Vector::new(i as Real + 0.5, j as Real + 0.5) * dx;
                    // The nearest wetted segment decides whether the point is solid.
                    let nearest = segs
                        .iter()
                        .enumerate()
                        .filter(|&(k, _)| solid[k] != 0.0)
                        .map(|(k, &(a, b))| (distance_to_segment(p, a, b), k))
                        .min_by(|x, y| x.0.total_cmp(&y.0));
                    let Some((dist, m)) = nearest else { continue };
                    let (a, b) = segs[m];
                    let n = perp((b - a).normalize_or_zero());
                    if dist < WALL_DEPTH * dx && solid[m] * (p - a).dot(n) > 0.0 {
                        taken.insert((i, j));
                        wall.push((p, n, dist < dx));
                        // The mirror image across the nearest point of the line (a point mirror
                        // at a convex corner).
                        let ab = b - a;
                        let t = ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
                        mirrors.insert(key(p), 2.0 * (a + ab * t - p));
                    }
                }
            }
        }
    }
    let mut boundary = BoundaryParticles::default();
    for &(p, n, watch) in &wall {
        boundary.push_wall(p, n, watch);
        if let Some(&d) = mirrors.get(&key(p)) {
            boundary.set_mirror(boundary.len() - 1, d);
        }
    }
    let placed = place_bodies(case, &mut boundary);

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
            c.gauge += case.regions[c.region].pressure;
            if let Some(pp) = &case.regions[c.region].pressure_paraboloid {
                let r2 = (c.pos - v(pp.center)).length_squared();
                c.gauge = pp.peak * (1.0 - r2 / (pp.radius * pp.radius));
            }
        }
    }

    // Setback from the walls, and the particles.
    let max_rho0 = fluids.iter().map(|f| f.rho0).fold(0.0, Real::max);
    let boundary_volume = boundary_force::boundary_volume(dx, beta, case.physics.wall_pressure);
    let boundary_mass = boundary_force::boundary_mass(max_rho0, boundary_volume);
    let index = SegmentIndex::new(segments, SETBACK_REACH * dx);
    let mut particles = FluidParticles::default();
    for c in candidates {
        let fluid = &fluids[c.fluid as usize];
        let rho = fluid.density_at_gauge(c.gauge);
        let mass = rho * dx * dx;
        if index
            .nearest(c.pos)
            .is_some_and(|d| d < SETBACK * dx * (1.0 - 1e-6))
        {
            continue;
        }
        let mut pos = c.pos;
        if placed.iter().any(|b| b.setback(&mut pos, dx)) {
            continue;
        }
        let region = &case.regions[c.region];
        let mut vel = v(region.velocity);
        if let Some(g) = region.velocity_gradient {
            vel += Vector::new(
                g[0][0] * c.pos.x + g[0][1] * c.pos.y,
                g[1][0] * c.pos.x + g[1][1] * c.pos.y,
            );
        }
        particles.push(pos, vel, rho, mass, c.fluid);
    }

    // The relaxed start: the chosen fluids' interiors off the lattice, the boundary particles held.
    let moves: Vec<bool> = case
        .fluids
        .iter()
        .map(|f| match case.resolution.relax {
            Relax::Nothing => false,
            Relax::Gas => f.eos == EosKind::Adiabatic,
        })
        .collect();
    let relaxed = if case.physics.wall_pressure {
        let volume: Vec<Real> = (0..particles.len())
            .map(|a| particles.mass[a] / particles.rho[a])
            .collect();
        airwater_core::relax::relax(
            &mut particles.pos,
            &particles.fluid,
            &moves,
            &volume,
            &boundary.pos,
            boundary_volume,
            dx,
            h_over_dx * dx,
            RELAX_ITERATIONS,
        )
    } else {
        RelaxReport::default()
    };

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
        boundary_volume,
        boundary_mass,
        wall_pressure: case.physics.wall_pressure,
        core_h: boundary_force::core_h(dx),
        pressure_reference: case.physics.pressure_reference,
        wall_interpolation: case.physics.wall_interpolation,
        density_diffusion: case.physics.density_diffusion(),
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
    // Finite inputs can still overflow: a hydrostatic column under a huge gravity, a paraboloid's
    // peak beyond what the EOS inverts, a velocity gradient over a large domain.
    if let Some(i) = (0..particles.len()).find(|&i| {
        let (rho, m, vel) = (particles.rho[i], particles.mass[i], particles.vel[i]);
        !(rho.is_finite() && rho > 0.0 && m.is_finite() && m > 0.0 && vel.is_finite())
    }) {
        return Err(CaseError::whole(
            origin,
            format!(
                "the initial state of the fluid particle at ({}, {}) m is not finite: density {} kg/m³, mass {} kg/m, velocity ({}, {}) m/s (check the gravity, the pressure paraboloids, the velocities and the EOS)",
                particles.pos[i].x,
                particles.pos[i].y,
                particles.rho[i],
                particles.mass[i],
                particles.vel[i].x,
                particles.vel[i].y
            ),
        ));
    }
    let bodies = placed.into_iter().map(|p| p.body).collect();
    let mut simulation = Simulation::new(fluids, particles, boundary, params, settings)
        .and_then(|s| s.with_bodies(bodies))
        .map_err(|e| CaseError::whole(origin, format!("cannot build the simulation: {e}")))?;
    simulation.stop_on_crossing = case.run.stop_on_crossing;
    let probes = case
        .probes
        .iter()
        .map(|p| (p.name.clone(), v(p.position)))
        .collect();
    Ok(Built {
        simulation,
        probes,
        relaxed,
    })
}

/// A body with its outline placed in the world, for the fluid's setback.
struct Placed {
    body: Body,
    outline: Outline,
    origin: Vector,
    angle: Real,
}

impl Placed {
    /// For a fluid lattice point: `true` when it lies inside the body; one outside but nearer than
    /// [`BODY_SETBACK`] dx to the outline is moved out to that distance (along the direction from
    /// the outline's nearest point), keeping its mass. So the fluid fills the geometry up to the
    /// outline whatever the body's angle and offset to the lattice: leaving such points out would
    /// leave a void up to a dx thick that the body carries as extra displaced volume (a block held at
    /// mid-depth, 5 dx high, felt +17 % buoyancy with its faces a quarter of a dx off the lattice).
    fn setback(&self, p: &mut Vector, dx: Real) -> bool {
        let rot = Vector::from_angle(self.angle);
        let q = Vector::from_angle(-self.angle).rotate(*p - self.origin);
        if self.outline.contains(q) {
            return true;
        }
        let near = self.outline.closest_point(q);
        let d = (q - near).length();
        let min = BODY_SETBACK * dx;
        if d < min {
            let dir = if d > 1e-12 * dx {
                (q - near) / d
            } else {
                // On the outline: outward from the body's reference point.
                q.normalize_or(Vector::Y)
            };
            *p = self.origin + rot.rotate(near + dir * min);
        }
        false
    }
}

/// Fluid lattice points outside a body but nearer than this to its outline are moved out to it [dx]:
/// the mirror distance of the body's first band layer, 0.5 dx inside the outline (and outside the
/// 0.9 dx reach of its hard core).
const BODY_SETBACK: Real = 0.5;
/// Appends each body's band to `boundary` (after the walls) and returns the bodies at their
/// initial pose (the band: [`crate::hulls`]).
fn place_bodies(case: &Case, boundary: &mut BoundaryParticles) -> Vec<Placed> {
    let dx = case.resolution.dx;
    let mut placed = Vec::new();
    for (i, spec) in case.bodies.iter().enumerate() {
        let outline = Outline::of(spec);
        let (area, centroid, polar) = outline.mass_properties();
        let (mass, density) = match (spec.mass, spec.density) {
            (Some(m), _) => (m, m / area),
            (None, Some(d)) => (d * area, d),
            (None, None) => (0.0, 0.0),
        };
        let com = crate::hulls::center_of_mass(spec);
        let inertia = spec
            .inertia
            .unwrap_or(density * polar + mass * (com - centroid).length_squared());
        let angle = spec.angle_deg.to_radians();
        let origin = v(spec.position);
        let first = boundary.len();
        let rot = Vector::from_angle(angle);
        for (p, n, watch) in outline.band(dx) {
            boundary.push_body(i as u32, origin + rot.rotate(p), p - com, n, watch);
            // Its mirror image across the nearest point of the outline, in the body frame.
            boundary.set_mirror(boundary.len() - 1, 2.0 * (outline.closest_point(p) - p));
        }
        let dof = |m: &DofMotion| match m {
            DofMotion::Mode(DofMode::Free) => Motion::Free,
            DofMotion::Mode(DofMode::Fixed) => Motion::Fixed,
            DofMotion::Prescribed(p) => Motion::Prescribed(if let Some(v) = p.velocity {
                VelocityLaw::Constant(v)
            } else if let Some(s) = &p.sine {
                VelocityLaw::Sine {
                    amplitude: s.amplitude,
                    omega: s.omega,
                    phase: s.phase,
                }
            } else {
                VelocityLaw::Table(p.table.iter().flatten().map(|r| (r[0], r[1])).collect())
            }),
        };
        let body = Body::new(
            spec.name.clone(),
            mass,
            inertia,
            [
                dof(&spec.motion.x),
                dof(&spec.motion.y),
                dof(&spec.motion.rotation),
            ],
            origin + Vector::from_angle(angle).rotate(com),
            angle,
            v(spec.velocity),
            spec.angular_velocity,
            first,
            boundary.len(),
        );
        placed.push(Placed {
            body,
            outline,
            origin,
            angle,
        });
    }
    placed
}

#[cfg(test)]
mod tests {
    use crate::parse;
    use airwater_core::Vector;

    #[test]
    fn a_box_wall_is_the_mirror_band_of_the_fluid_lattice() {
        let text = r#"
version = 1
name = "box"
[domain]
min = [0.0, 0.0]
max = [0.2, 0.2]
[resolution]
dx = 0.02
[run]
end_time = 0.1
output_interval = 0.1
settle_time = 0.0
[[fluid]]
name = "water"
eos = "tait"
rho0 = 1000.0
sound_speed = 20.0
[[region]]
fluid = "water"
rectangle = { min = [0.0, 0.0], max = [0.2, 0.2] }
[[wall]]
box = { min = [0.0, 0.0], max = [0.2, 0.2] }
"#;
        let sim = parse(text, "test", &[])
            .unwrap()
            .build()
            .unwrap()
            .simulation;
        // 10 × 10 fluid particles, all kept (the first layer 0.5 dx from the wall line).
        assert_eq!(sim.len(), 100);
        // Three lattice layers all round, on the lattice, outside the box: 16² − 10² points less the
        // four outermost corner points, 3.5 dx from the wall (and beyond any fluid particle's support).
        let b = &sim.boundary;
        assert_eq!(b.len(), 16 * 16 - 10 * 10 - 4);
        for &p in &b.pos {
            let q = (p / 0.02) - Vector::splat(0.5);
            assert!((q - q.round()).length() < 1e-9, "{p:?} off the lattice");
            let outside = p.x < 0.0 || p.y < 0.0 || p.x > 0.2 || p.y > 0.2;
            assert!(
                outside && p.x > -0.06 && p.y > -0.06 && p.x < 0.26 && p.y < 0.26,
                "{p:?}"
            );
        }
        // Crossings are watched on the first layer only, away from the corners' diagonal.
        let watched = b.watch.iter().filter(|&&w| w).count();
        assert_eq!(watched, 4 * 10 + 4);
    }
}
