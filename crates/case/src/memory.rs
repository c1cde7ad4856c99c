//! What a case will allocate, estimated from its areas and lengths before anything is built, and
//! the memory there is to build it in: [`Case::build`] refuses a case whose estimate exceeds the
//! memory available (`MemAvailable` of `/proc/meminfo`, else [`FALLBACK_MEMORY`]), naming both.
//!
//! The figures per particle are upper bounds of what building and running hold at their peak
//! (ours, counted from the structures): a fluid particle has 86 bytes of state, 46 of sort buffers
//! and sound speed, twice that while the vectors grow during the build, plus 40 bytes of build
//! candidate, 28 of snapshot buffer and a checkpoint copy of its state; a boundary particle 69
//! bytes of state plus the band search's hash set; a neighbour cell two `u32` starts. On top of
//! that, a fluid particle's volume and cell (12 bytes, within the 512) and its neighbour list, 4 bytes
//! a neighbour: about `π (2 h/dx)²` of them.

use crate::error::CaseError;
use crate::schema::Case;
use crate::shapes::{self, Shape};
use airwater_core::Real;
use airwater_core::neighbours::REACH;

/// Bytes per fluid particle, peak of build and run (upper bound; see the module doc).
pub const BYTES_PER_FLUID_PARTICLE: Real = 512.0;
/// Bytes per entry of a fluid particle's neighbour list.
pub const BYTES_PER_NEIGHBOUR: Real = 4.0;
/// Bytes per boundary particle (upper bound).
pub const BYTES_PER_BOUNDARY_PARTICLE: Real = 256.0;
/// Bytes per neighbour-search cell.
pub const BYTES_PER_CELL: Real = 8.0;
/// Fixed bytes (program, thread stacks, buffers).
pub const BYTES_FIXED: Real = 16.0 * 1024.0 * 1024.0;
/// The memory assumed available where `/proc/meminfo` cannot be read \[bytes\].
pub const FALLBACK_MEMORY: u64 = 4 << 30;

/// Sizes of a case estimated before building it (upper bounds; NaN or infinite for a case that
/// does not validate).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// Fluid particles: the regions' areas (polygons: their bounding boxes), at most the domain's,
    /// over dx².
    pub fluid_particles: Real,
    /// Boundary particles: the walls' length over dx times the larger of β and the band's four
    /// layers, plus the band's ends.
    pub boundary_particles: Real,
    /// Neighbour-search cells.
    pub cells: Real,
    /// Memory \[bytes\].
    pub bytes: Real,
}

/// `bytes` as "1.5 GiB", "320 MiB".
pub fn human_bytes(bytes: Real) -> String {
    const UNITS: [&str; 5] = ["B", "KiB", "MiB", "GiB", "TiB"];
    let mut v = bytes;
    let mut u = 0;
    while v >= 1024.0 && u + 1 < UNITS.len() {
        v /= 1024.0;
        u += 1;
    }
    if v.is_finite() {
        format!("{v:.1} {}", UNITS[u])
    } else {
        format!("{bytes} B")
    }
}

/// The memory available to a build \[bytes\]: `MemAvailable` of `/proc/meminfo`, else
/// [`FALLBACK_MEMORY`].
pub fn available_memory() -> u64 {
    std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|text| mem_available(&text))
        .unwrap_or(FALLBACK_MEMORY)
}

/// `MemAvailable` in a `/proc/meminfo` text \[bytes\].
fn mem_available(text: &str) -> Option<u64> {
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let mut words = line.split_whitespace().skip(1);
    let value: u64 = words.next()?.parse().ok()?;
    let scale = match words.next() {
        Some("kB") | Some("KB") => 1024,
        None => 1,
        Some(_) => return None,
    };
    value.checked_mul(scale)
}

impl Case {
    /// The sizes of this case, estimated before building (see [`Estimate`]).
    pub fn estimate(&self) -> Estimate {
        let (lo, hi) = (self.domain.min, self.domain.max);
        let (lx, ly) = (hi[0] - lo[0], hi[1] - lo[1]);
        let r = &self.resolution;
        let dx2 = r.dx * r.dx;
        let area: Real = self
            .regions
            .iter()
            .map(|reg| Shape::of(reg).area_bound())
            .sum();
        let fluid_particles = area.min(lx * ly) / dx2;
        let (mut length, mut segments) = (0.0, 0.0);
        for w in &self.walls {
            let line = w.polyline();
            length += shapes::polyline_length(&line);
            segments += line.len().saturating_sub(1) as Real;
        }
        let boundary_particles = length * r.boundary_ratio.max(4.0) / r.dx + 32.0 * segments;
        // As CellGrid::new lays them out (cells of half the support; with the lists' skin they are a
        // little larger, so fewer: an upper bound).
        let support = 2.0 * r.h_over_dx * r.dx;
        let cell = support / airwater_core::neighbours::REACH as Real;
        // (l + 2 support)/cell + 1 + 2 REACH, one more for round-off; 2 support/cell = 2 REACH, so no
        // inf/inf when the support overflows.
        let along = |l: Real| l / cell + 2.0 + 4.0 * REACH as Real;
        let cells = along(lx) * along(ly);
        // The neighbour lists: the particles within the support and the skin of each, a quarter
        // more for compression, and the lists' start and slack.
        let radius = (2.0 + airwater_core::neighbours::SKIN_OVER_H) * r.h_over_dx;
        let neighbours = 1.25 * std::f64::consts::PI * radius.powi(2) + 4.0;
        let bytes = BYTES_FIXED
            + fluid_particles * (BYTES_PER_FLUID_PARTICLE + BYTES_PER_NEIGHBOUR * neighbours)
            + boundary_particles * BYTES_PER_BOUNDARY_PARTICLE
            + cells * BYTES_PER_CELL;
        Estimate {
            fluid_particles,
            boundary_particles,
            cells,
            bytes,
        }
    }

    /// Refuses the case when its [`Estimate`] needs more than `available` bytes; `origin` names it.
    pub(crate) fn check_memory(&self, available: u64, origin: &str) -> Result<(), CaseError> {
        let e = self.estimate();
        if e.bytes <= available as Real {
            return Ok(());
        }
        Err(CaseError::at(
            origin,
            "resolution.dx",
            format!(
                "the case needs about {} of memory ({:.3e} fluid and {:.3e} boundary particles, {:.3e} cells at dx = {} m) but {} is available: coarsen `resolution.dx` or shrink the regions",
                human_bytes(e.bytes),
                e.fluid_particles,
                e.boundary_particles,
                e.cells,
                self.resolution.dx,
                human_bytes(available as Real)
            ),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn meminfo_and_units() {
        let text = "MemTotal:       24683612 kB\nMemFree: 1 kB\nMemAvailable:   1024 kB\n";
        assert_eq!(mem_available(text), Some(1 << 20));
        assert_eq!(mem_available("MemTotal: 5 kB\n"), None);
        assert_eq!(mem_available("MemAvailable: lots kB\n"), None);
        assert_eq!(
            mem_available("MemAvailable: 99999999999999999999 kB\n"),
            None
        );
        assert!(available_memory() > 0);
        assert_eq!(human_bytes(1536.0 * 1024.0 * 1024.0), "1.5 GiB");
        assert_eq!(human_bytes(100.0), "100.0 B");
        assert_eq!(human_bytes(Real::INFINITY), "inf B");
    }
}
