//! The fluid lattice: each candidate point takes the fluid of the last region containing it (later
//! regions override earlier ones), with its hydrostatic gauge pressure; then the setback from the
//! walls and bodies, and the particles.

use super::bodies::Placed;
use crate::error::CaseError;
use crate::limits::MAX_PARTICLES;
use crate::schema::Case;
use crate::shapes::{SegmentIndex, Shape};
use airwater_core::particles::FluidParticles;
use airwater_core::{Fluid, Real, Vec2};

/// Fluid lattice points closer than this to a wall line are left out [dx] (a lattice aligned with the
/// wall has its first layer at 0.5 dx in front of the line, the wall's first row 0.5 dx behind it).
const SETBACK: Real = 0.35;
/// Fluid points farther than this from every wall are never set back [dx].
const SETBACK_REACH: Real = 2.5;

fn v(p: impl AsRef<[Real]>) -> Vec2 {
    let p = p.as_ref();
    Vec2::new(p[0], p[1])
}

/// A filled lattice point before the setback.
pub(super) struct Candidate {
    pos: Vec2,
    fluid: u16,
    region: usize,
    gauge: Real,
}

/// The regions' shapes and bounding boxes and the index of each one's fluid.
pub(super) struct Regions {
    pub(super) shapes: Vec<Shape>,
    bboxes: Vec<(Vec2, Vec2)>,
    fluid: Vec<u16>,
}

impl Regions {
    pub(super) fn of(case: &Case) -> Self {
        let shapes: Vec<Shape> = case.regions.iter().map(Shape::of).collect();
        let fluid = case
            .regions
            .iter()
            .map(|r| {
                case.fluids
                    .iter()
                    .position(|f| f.name == r.fluid)
                    .unwrap_or(0) as u16
            })
            .collect();
        let bboxes = shapes.iter().map(Shape::bbox).collect();
        Self {
            shapes,
            bboxes,
            fluid,
        }
    }
}

/// Lattice indices k with origin + (k + ½) dx in [lo, hi], widened by one for round-off.
fn index_range(lo: Real, hi: Real, origin: Real, dx: Real) -> (i64, i64) {
    let first = ((lo - origin) / dx - 0.5).ceil() - 1.0;
    let last = ((hi - origin) / dx - 0.5).floor() + 1.0;
    (first.max(0.0) as i64, last as i64)
}

/// The filled lattice points, column by column, with their hydrostatic start.
pub(super) fn candidates(
    case: &Case,
    regions: &Regions,
    fluids: &[Fluid],
    origin: &str,
) -> Result<Vec<Candidate>, CaseError> {
    let dx = case.resolution.dx;
    let (domain_min, domain_max) = (v(case.domain.min), v(case.domain.max));
    let shapes = &regions.shapes;
    let (ulo, uhi) = regions
        .bboxes
        .iter()
        .fold((domain_max, domain_min), |(lo, hi), &(a, b)| {
            (lo.min(a), hi.max(b))
        });
    let (i0, i1) = index_range(ulo.x, uhi.x, domain_min.x, dx);
    let mut candidates: Vec<Candidate> = Vec::new();
    let mut intervals = Vec::new();
    let mut js: Vec<(i64, i64)> = Vec::new();
    let mut column: Vec<(i64, usize)> = Vec::new();
    for i in i0..=i1 {
        let x = domain_min.x + (i as Real + 0.5) * dx;
        js.clear();
        for (r, shape) in shapes.iter().enumerate() {
            if x < regions.bboxes[r].0.x - dx || x > regions.bboxes[r].1.x + dx {
                continue;
            }
            intervals.clear();
            shape.column_intervals(x, &mut intervals);
            for &(lo, hi) in &intervals {
                js.push(index_range(lo, hi, domain_min.y, dx));
            }
        }
        js.sort_unstable();
        column.clear();
        let mut next_j = i64::MIN;
        for &(a, b) in &js {
            for j in a.max(next_j)..=b {
                let pos = Vec2::new(x, domain_min.y + (j as Real + 0.5) * dx);
                // The last region containing the point wins.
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
        let start = candidates.len();
        hydrostatic_column(case, regions, fluids, x, &column, &mut candidates);
        for c in &mut candidates[start..] {
            c.gauge += case.regions[c.region].pressure;
            if let Some(pp) = &case.regions[c.region].pressure_paraboloid {
                let r2 = (c.pos - v(pp.center)).length_squared();
                c.gauge = pp.peak * (1.0 - r2 / (pp.radius * pp.radius));
            }
        }
    }
    Ok(candidates)
}

/// The hydrostatic walk from the top of one column (from the bottom if gravity points up):
/// `(j, region)` of its filled points, bottom up.
fn hydrostatic_column(
    case: &Case,
    regions: &Regions,
    fluids: &[Fluid],
    x: Real,
    column: &[(i64, usize)],
    out: &mut Vec<Candidate>,
) {
    let dx = case.resolution.dx;
    let domain_min = v(case.domain.min);
    let gravity = v(case.physics.gravity);
    let g_abs = gravity.y.abs();
    let downward = gravity.y <= 0.0;
    let order: Box<dyn Iterator<Item = &(i64, usize)>> = if downward {
        Box::new(column.iter().rev())
    } else {
        Box::new(column.iter())
    };
    let mut prev: Option<(i64, Real)> = None;
    let mut gauge = 0.0;
    for &(j, r) in order {
        let f = regions.fluid[r];
        let rho0 = fluids[f as usize].rho0;
        gauge = match prev {
            Some((pj, prho0)) if (pj - j).abs() == 1 => gauge + g_abs * dx * 0.5 * (prho0 + rho0),
            _ => 0.5 * rho0 * g_abs * dx,
        };
        prev = Some((j, rho0));
        out.push(Candidate {
            pos: Vec2::new(x, domain_min.y + (j as Real + 0.5) * dx),
            fluid: f,
            region: r,
            gauge,
        });
    }
}

/// The fluid particles: the candidates less those set back from a wall line or inside a body
/// (those near a body's outline moved out to it), density from the inverted EOS, mass `ρ dx²`.
pub(super) fn particles(
    case: &Case,
    candidates: Vec<Candidate>,
    fluids: &[Fluid],
    segments: Vec<(Vec2, Vec2)>,
    placed: &[Placed],
) -> FluidParticles {
    let dx = case.resolution.dx;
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
            vel += Vec2::new(
                g[0][0] * c.pos.x + g[0][1] * c.pos.y,
                g[1][0] * c.pos.x + g[1][1] * c.pos.y,
            );
        }
        particles.push(pos, vel, rho, mass, c.fluid);
    }
    particles
}
