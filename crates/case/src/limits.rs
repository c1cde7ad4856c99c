//! The bounds a case must keep, shared by validation and the builders: sizes the case may ask for,
//! the depth of the boundary particles' band, and the lengths of the text a case may carry.

use airwater_core::Real;

/// The most fluid particles (and, separately, boundary particles) a case may ask for.
pub const MAX_PARTICLES: usize = 20_000_000;
/// The most neighbour-search cells the domain may span at the case's resolution (8 bytes each; cells
/// of side h since the neighbour search went to half-support cells, four times the 20 million of side 2h
/// allowed before, so the same cases are accepted).
pub const MAX_CELLS: usize = 80_000_000;
/// The most time steps a run may need (estimated from the largest sound speed).
pub const MAX_STEPS: Real = 1e9;
/// The most lattice spacings the domain may span along either axis.
pub const MAX_SPAN: Real = 1e6;

/// Depth of the band of boundary particles behind a wall line or inside a body's outline [dx]
/// ([`airwater_core::physics::boundary_force::BAND_DEPTH`]).
pub const WALL_DEPTH: Real = airwater_core::physics::boundary_force::BAND_DEPTH;

/// The largest case file \[bytes\]: a file is read up to this and refused beyond it.
pub const MAX_CASE_BYTES: u64 = 1 << 20;
/// The longest `--set` override \[bytes\].
pub const MAX_OVERRIDE_BYTES: usize = 64 << 10;
/// The longest name (the case's, a fluid's, a body's, a probe's) \[characters\].
pub const MAX_NAME_CHARS: usize = 64;
/// The longest `description` \[bytes\].
pub const MAX_DESCRIPTION_BYTES: usize = 4 << 10;
