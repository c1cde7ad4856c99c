//! One snapshot of the fluid particles as CSV: header `x,y,vx,vy,rho,p,fluid`, one row per fluid
//! particle in id order; position \[m\], velocity [m/s], density [kg/m³], gauge pressure `P − P_bg`
//! \[Pa\] and the fluid's name. Numbers use Rust's shortest round-trip form of `f64`.

use crate::error::IoError;
use crate::fsutil::{csv_field, write_atomically};
use airwater_core::Simulation;
use std::io::{self, Write};
use std::path::Path;

/// The header line of a CSV snapshot.
pub const CSV_SNAPSHOT_HEADER: &str = "x,y,vx,vy,rho,p,fluid";

/// Writes the CSV snapshot of `sim` to `path`, atomically.
pub fn write_csv_snapshot(path: &Path, sim: &Simulation) -> Result<(), IoError> {
    write_atomically(path, |w| write_csv_snapshot_to(w, sim))
}

/// Writes the CSV snapshot of `sim` to `w`.
pub fn write_csv_snapshot_to<W: Write>(w: &mut W, sim: &Simulation) -> io::Result<()> {
    let fp = &sim.particles;
    let names: Vec<_> = sim.fluids.iter().map(|f| csv_field(&f.name)).collect();
    writeln!(w, "{CSV_SNAPSHOT_HEADER}")?;
    for i in sim.id_order() {
        let i = i as usize;
        let (x, v) = (fp.pos[i], fp.vel[i]);
        writeln!(
            w,
            "{},{},{},{},{},{},{}",
            x.x,
            x.y,
            v.x,
            v.y,
            fp.rho[i],
            sim.gauge_pressure(i),
            names[fp.fluid[i] as usize]
        )?;
    }
    Ok(())
}
