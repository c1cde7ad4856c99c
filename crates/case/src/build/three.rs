//! From a 3D case to a [`Simulation<Vec3>`]: the same steps as in 2D, on the cubic lattice.
//!
//! - **Lattice**: points `domain.min + (i + ½, j + ½, k + ½) dx` in the domain (one on its face
//!   included), each of the fluid of the last
//!   region (a box, sphere, cylinder or cone) containing it.
//! - **Hydrostatic start**: down each vertical column from its top, as in 2D: the first filled
//!   point after a gap has gauge pressure `ρ0 |g_z| dx/2`, each next adds `|g_z| dx (ρ0_upper +
//!   ρ0_lower)/2`, plus the region's `pressure`; density from the inverted EOS, mass `ρ dx³`.
//! - **Walls**: a box wall is a closed container: its band is the lattice points outside it within
//!   `BAND_DEPTH` spacings (on every axis), each with its mirror image across the nearest point of
//!   the box and its normal towards it; crossings are watched on the first layer of a face (not
//!   along an edge or at a corner). Fluid points in a band are left out.
//! - **Bodies** (`bodies3.rs`): each body's band on the same lattice after the walls'; a fluid
//!   point inside a body is left out, one outside nearer than `SETBACK` to it is moved out to
//!   that distance from the surface, keeping its mass.
//! - **Relaxed start**: the gas's interior moved off the lattice as in 2D ([`airwater_core::relax`]).

use super::Built;
use crate::error::CaseError;
use crate::schema::Case;
use crate::solids::Solid;
use crate::validate::region_solid;
use airwater_core::Real;
use airwater_core::math::Vec3;
use airwater_core::particles::{BoundaryParticles, FluidParticles};
use airwater_core::physics::body_force::BodyForce;
use airwater_core::physics::boundary_force::{self, BAND_DEPTH};

/// Builds a validated 3D case.
pub(super) fn build_3d(case: &Case, origin: &str) -> Result<Built<Vec3>, CaseError> {
    let dx = case.resolution.dx;
    let p_bg = case.background_pressure();
    let fluids: Vec<_> = case.fluids.iter().map(|f| f.to_fluid(p_bg)).collect();
    let v = |c: &crate::schema::Coords| Vec3::from_array(c.xyz());
    let (lo, hi) = (v(&case.domain.min), v(&case.domain.max));
    let walls: Vec<(Vec3, Vec3)> = case
        .walls
        .iter()
        .filter_map(|w| w.r#box.as_ref())
        .map(|b| (v(&b.min), v(&b.max)))
        .collect();
    let mut boundary = super::walls_in_period(case, box_bands(dx, lo, &walls));
    let solids = super::bodies3::solids(case, origin)?;
    let bodies = super::bodies3::place_bodies(case, &solids, lo + 0.5 * dx, &mut boundary);
    let mut particles = lattice(case, dx, (lo, hi), &walls, &solids, &fluids, origin)?;
    let rho_max = fluids.iter().map(|f| f.rho0).fold(0.0, Real::max);
    let boundary_volume = dx * dx * dx;
    let relaxed = super::relax(
        case,
        &mut particles,
        &boundary,
        boundary_volume,
        &mut |_| {},
    );
    let body_force = BodyForce {
        gravity: v(&case.physics.gravity),
        central: None,
    };
    let boundary_mass = boundary_force::boundary_mass(rho_max, boundary_volume);
    let params = super::physics_params_with(case, body_force, boundary_volume, boundary_mass);
    let mut built = super::finish(case, origin, fluids, particles, boundary, params, bodies)?;
    built.relaxed = relaxed;
    Ok(built)
}

/// The distance vector from `p` to the nearest point of the box `(a, b)` (zero inside).
fn to_box(p: Vec3, (a, b): (Vec3, Vec3)) -> Vec3 {
    p.clamp(a, b) - p
}

/// The bands of the box walls on the lattice of origin `lo` (see the module doc).
fn box_bands(dx: Real, lo: Vec3, walls: &[(Vec3, Vec3)]) -> BoundaryParticles<Vec3> {
    let mut band = BoundaryParticles::default();
    for &wall in walls {
        band.push_box_band(dx, BAND_DEPTH, lo, wall);
    }
    band
}

/// The fluid lattice with its hydrostatic start (see the module doc).
fn lattice(
    case: &Case,
    dx: Real,
    (lo, hi): (Vec3, Vec3),
    walls: &[(Vec3, Vec3)],
    bodies: &[Solid],
    fluids: &[airwater_core::Fluid],
    origin: &str,
) -> Result<FluidParticles<Vec3>, CaseError> {
    let solids = case
        .regions
        .iter()
        .map(region_solid)
        .collect::<Result<Vec<_>, _>>()
        .map_err(|m| CaseError::whole(origin, m))?;
    // The lattice points of the domain within the regions' bounding boxes.
    let (a, b) = solids.iter().fold(
        (Vec3::splat(Real::INFINITY), Vec3::splat(Real::NEG_INFINITY)),
        |(a, b), s| (a.min(s.bounds().0), b.max(s.bounds().1)),
    );
    // The lattice points in the domain, one on its face included (a span of 7 dx may divide to
    // 6.999…), as in 2D: a point the wall band leaves out is fluid, or a box 7.5 dx wide has a
    // row of no particle between its fluid and its band.
    let n = ((hi - lo) / dx - 0.5 + 1e-9).floor() + 1.0;
    let first = ((a.max(lo) - lo) / dx - 0.5).floor().max(Vec3::ZERO);
    let last = ((b.min(hi) - lo) / dx + 0.5).ceil().min(n);
    let (i0, j0, k0) = (first.x as usize, first.y as usize, first.z as usize);
    let (nx, ny, nz) = (last.x as usize, last.y as usize, last.z as usize);
    let setback = super::bodies3::SETBACK * dx;
    let in_band = |p: Vec3| {
        walls.iter().any(|&w| {
            let d = to_box(p, w);
            d != Vec3::ZERO && d.abs().max_element() <= BAND_DEPTH * dx
        }) || bodies.iter().any(|s| s.contains(p))
    };
    // A point outside a body but nearer than the setback to it is moved out to the setback.
    let set_back = |p: Vec3| {
        bodies
            .iter()
            .fold(p, |p, s| match s.nearest_from_outside(p, setback) {
                Some(q) => q + (p - q) * (setback / (p - q).length()),
                None => p,
            })
    };
    let g = case.physics.gravity[2].abs();
    let mut particles = FluidParticles::default();
    for j in j0..ny {
        for i in i0..nx {
            // Down the column from its top: (region, gauge pressure) of the point above.
            let mut above: Option<(usize, Real)> = None;
            let mut column = Vec::new();
            for k in (k0..nz).rev() {
                let p = lo + (Vec3::new(i as Real, j as Real, k as Real) + 0.5) * dx;
                let region = solids.iter().rposition(|s| s.depth(p).is_some());
                let Some(r) = region.filter(|_| !in_band(p)) else {
                    above = None;
                    continue;
                };
                let f = fluid_index(case, r);
                let rho0 = fluids[f].rho0;
                let hydro = match above {
                    None => rho0 * g * 0.5 * dx,
                    Some((ra, pa)) => {
                        let rho_a = fluids[fluid_index(case, ra)].rho0;
                        pa + g * dx * 0.5 * (rho_a + rho0)
                    }
                };
                above = Some((r, hydro));
                column.push((p, r, f, hydro));
            }
            for (p, r, f, hydro) in column.into_iter().rev() {
                let reg = &case.regions[r];
                let rho = fluids[f].density_at_gauge(hydro + reg.pressure);
                let vel = Vec3::from_array(reg.velocity.xyz());
                particles.push(set_back(p), vel, rho, rho * dx * dx * dx, f as u16);
            }
        }
    }
    if particles.is_empty() {
        return Err(CaseError::whole(
            origin,
            "no lattice point lies in a region: the case has no fluid",
        ));
    }
    Ok(particles)
}

/// The index of region `r`'s fluid (validated to exist).
fn fluid_index(case: &Case, r: usize) -> usize {
    let name = &case.regions[r].fluid;
    case.fluids
        .iter()
        .position(|f| &f.name == name)
        .unwrap_or(0)
}
