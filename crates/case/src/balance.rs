//! Whether a case starts in balance: the rule that gives it a settling phase by default.
//!
//! The builder starts every fluid at rest in its hydrostatic state, column by column. That state
//! is a balance only where the isobars are horizontal: where every face between two fluids, or
//! between a fluid and empty space, is horizontal, and every other face lies against a wall or a
//! body. A tank at rest then needs only its lattice's small residual forces damped away (a short
//! settling phase), while a dam-break column, a bubble or a tilted surface is out of balance from
//! the first step: damping it would run the case before `t = 0` (the dam break's column slumped
//! from 1.00 to 1.05 m wide in 0.1 s; the bubble rose 2.5 cm and flattened), so it starts as given.
//!
//! The test: on the fluid lattice (spacing dx, or coarser to keep to 1,000 points along an axis;
//! offset half a spacing from `domain.min`), two horizontally
//! adjacent points with different contents (another fluid, or no fluid) must have a wall segment
//! or a body between or right beside them, or lie at the domain's edge. Regions with an initial
//! velocity or pressure field are not at rest.

use crate::hulls::Outline;
use crate::schema::Case;
use crate::shapes::Shape;
use airwater_core::math::distance_to_segment;
use airwater_core::{Real, Vec2};

/// The settling phase a case gets when it does not set `run.settle_time` / `run.settle_damping`:
/// `(settle_time [s], settle_damping [1/s])`.
///
/// 0.1 s at 20 /s for a case that starts in balance ([`starts_balanced`]: at rest,
/// every free surface and interface horizontal), none for one that does not (a dam-break column,
/// a bubble, a drop: they start from their initial condition at `t = 0`). Measured on the held
/// piston over relaxed air (dx = 0.01): the largest speed 1.9e-3 m/s without settling, 6.8e-4 m/s
/// after 0.1 s of it. A case may ask for longer (the still tank with air sets 0.6 s: after 0.1 s
/// its interface's air still accelerated at 29 m/s²).
pub fn default_settling(case: &Case) -> (Real, Real) {
    if starts_balanced(case) {
        (0.1, 20.0)
    } else {
        (0.0, 20.0)
    }
}

/// The most lattice points the test samples along either axis.
const MAX_SAMPLES: Real = 1000.0;

fn v(p: impl AsRef<[Real]>) -> Vec2 {
    let p = p.as_ref();
    Vec2::new(p[0], p[1])
}

/// True when the case's fluids start at rest with every free surface and interface horizontal
/// (faces against walls and bodies aside).
pub fn starts_balanced(case: &Case) -> bool {
    let at_rest = case.regions.iter().all(|r| {
        r.velocity.iter().all(|&v| v == 0.0)
            && r.velocity_gradient.is_none()
            && r.pressure_paraboloid.is_none()
    });
    if case.dimension() == 3 {
        return at_rest && !has_open_face_3d(case);
    }
    at_rest && first_open_face(case).is_none()
}

/// Whether two neighbouring sample points of a 3D case, side by side along x or y, hold other
/// contents (another fluid, or fluid beside none) with no wall box between them: a face that is
/// not horizontal. At most 100 samples along an axis.
fn has_open_face_3d(case: &Case) -> bool {
    use glam::DVec3;
    let (lo, hi) = (
        DVec3::from_array(case.domain.min.xyz()),
        DVec3::from_array(case.domain.max.xyz()),
    );
    let span = (hi - lo).max_element();
    let dx = case.resolution.dx.max(span / 100.0);
    if !(dx.is_finite() && dx > 0.0 && span.is_finite()) {
        return false;
    }
    let solids: Vec<_> = case
        .regions
        .iter()
        .map(|r| crate::validate::region_solid(r).ok())
        .collect();
    let walls: Vec<(DVec3, DVec3)> = case
        .walls
        .iter()
        .filter_map(|w| w.r#box.as_ref())
        .map(|b| {
            (
                DVec3::from_array(b.min.xyz()),
                DVec3::from_array(b.max.xyz()),
            )
        })
        .collect();
    let content = |p: DVec3| -> Option<&str> {
        let r = solids
            .iter()
            .rposition(|s| s.as_ref().is_some_and(|s| s.depth(p).is_some()))?;
        Some(case.regions[r].fluid.as_str())
    };
    let inside = |p: DVec3, (a, b): (DVec3, DVec3)| p.cmpge(a).all() && p.cmple(b).all();
    let n = ((hi - lo) / dx).floor();
    for k in 0..n.z as usize {
        for j in 0..n.y as usize {
            for i in 0..n.x as usize {
                let p = lo + (DVec3::new(i as Real, j as Real, k as Real) + 0.5) * dx;
                for step in [DVec3::X, DVec3::Y] {
                    let q = p + step * dx;
                    if q.cmpgt(hi).any() {
                        continue;
                    }
                    let walled = walls.iter().any(|&w| inside(p, w) != inside(q, w));
                    if !walled && content(p) != content(q) {
                        return true;
                    }
                }
            }
        }
    }
    false
}

/// The first lattice point (row by row from the bottom) whose right-hand neighbour holds other
/// contents with nothing solid between them: a face that is neither horizontal nor held.
pub fn first_open_face(case: &Case) -> Option<Vec2> {
    let (lo, hi) = (v(case.domain.min), v(case.domain.max));
    // At most `MAX_SAMPLES` lattice points a row and a column: a face is found to within one
    // sample (a case that validation would refuse, dx = 1e-300, costs no more).
    let span = (hi - lo).max_element();
    let dx = case.resolution.dx.max(span / MAX_SAMPLES);
    if !(dx.is_finite() && dx > 0.0 && span.is_finite()) {
        return None;
    }
    let shapes: Vec<Shape> = case.regions.iter().map(Shape::of).collect();
    let fluid_at = |p: Vec2| -> Option<usize> {
        let r = shapes.iter().rposition(|s| s.contains(p))?;
        case.fluids
            .iter()
            .position(|f| f.name == case.regions[r].fluid)
    };
    let segments: Vec<(Vec2, Vec2)> = case
        .walls
        .iter()
        .flat_map(|w| {
            let line: Vec<Vec2> = w.polyline().into_iter().map(v).collect();
            line.windows(2).map(|s| (s[0], s[1])).collect::<Vec<_>>()
        })
        .collect();
    let bodies: Vec<(Outline, Vec2, Real)> = case
        .bodies
        .iter()
        .map(|b| (Outline::of(b), v(b.position), b.angle_deg.to_radians()))
        .collect();
    // Solid: inside a body or within a dx of its outline, or within half a dx of a wall line.
    let solid = |p: Vec2| {
        bodies.iter().any(|(outline, at, angle)| {
            let q = Vec2::from_angle(-angle).rotate(p - *at);
            outline.contains(q) || outline.distance(q) < dx
        }) || segments
            .iter()
            .any(|&(a, b)| distance_to_segment(p, a, b) <= 0.5 * dx * (1.0 + 1e-9))
    };
    let (nx, ny) = (
        ((hi.x - lo.x) / dx).floor() as i64,
        ((hi.y - lo.y) / dx).floor() as i64,
    );
    for j in 0..ny {
        let y = lo.y + (j as Real + 0.5) * dx;
        let mut left = fluid_at(Vec2::new(lo.x + 0.5 * dx, y));
        for i in 1..nx {
            let p = Vec2::new(lo.x + (i as Real + 0.5) * dx, y);
            let here = fluid_at(p);
            if here != left {
                let q = p - Vec2::new(dx, 0.0);
                let held = solid(p) || solid(q) || crosses_wall(&segments, q, p);
                if !held {
                    return Some(0.5 * (p + q));
                }
            }
            left = here;
        }
    }
    None
}

/// Whether the segment `p`–`q` crosses a wall segment.
fn crosses_wall(segments: &[(Vec2, Vec2)], p: Vec2, q: Vec2) -> bool {
    let side = |a: Vec2, b: Vec2, c: Vec2| (b - a).perp_dot(c - a);
    segments
        .iter()
        .any(|&(a, b)| side(a, b, p) * side(a, b, q) <= 0.0 && side(p, q, a) * side(p, q, b) <= 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn balanced(name: &str) -> bool {
        starts_balanced(&crate::load(name, &[]).unwrap())
    }

    #[test]
    fn tanks_at_rest_are_balanced_and_released_columns_and_bubbles_are_not() {
        for name in [
            "still-tank",
            "still-tank-water",
            "wedge",
            "wedge-no-air",
            "wedge-constant-speed",
            "catamaran",
            "catamaran-no-air",
            "piston",
        ] {
            assert!(balanced(name), "{name} starts in balance");
        }
        for name in ["dam-break", "dam-break-air", "bubble", "elliptical-drop"] {
            assert!(!balanced(name), "{name} starts out of balance");
        }
    }

    #[test]
    fn a_step_in_the_surface_is_out_of_balance() {
        let sets = [
            "region.0.rectangle.max=[0.5, 0.3]".to_string(),
            "run.end_time=0.01".to_string(),
        ];
        let case = crate::load("still-tank-water", &sets).unwrap();
        let face = first_open_face(&case).expect("a step in the surface is an open face");
        assert!((face.x - 0.5).abs() < case.resolution.dx, "face at {face}");
    }

    #[test]
    fn the_dam_break_starts_at_t_0_with_its_front_at_the_column_edge() {
        let sets = ["resolution.dx=0.04".to_string()];
        let built = crate::load("dam-break", &sets).unwrap().build().unwrap();
        let sim = built.simulation;
        assert_eq!(sim.time, 0.0, "no settling before t = 0");
        assert!(!sim.settling());
        let front = sim.particles.pos.iter().map(|p| p.x).fold(0.0, Real::max);
        assert!(
            (front - 1.0).abs() <= 0.04,
            "front at {front} m, the column's edge at 1 m"
        );
    }
}
