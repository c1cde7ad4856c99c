//! One snapshot of the fluid particles as CSV: header `x,y,vx,vy,rho,p,fluid` (3D:
//! `x,y,z,vx,vy,vz,rho,p,fluid`), one row per fluid particle in id order; position \[m\], velocity [m/s], density [kg/m³], gauge pressure `P − P_bg`
//! \[Pa\] and the fluid's name. Numbers use Rust's shortest round-trip form of `f64`.

use crate::error::IoError;
use crate::fsutil::{csv_field, write_atomically};
use airwater_core::{Simulation, Vector};
use std::io::{self, Write};
use std::path::Path;

/// The header line of a CSV snapshot.
pub const CSV_SNAPSHOT_HEADER: &str = "x,y,vx,vy,rho,p,fluid";
/// The header line of a 3D CSV snapshot.
pub const CSV_SNAPSHOT_HEADER_3D: &str = "x,y,z,vx,vy,vz,rho,p,fluid";

/// Writes the CSV snapshot of `sim` to `path`, atomically.
pub fn write_csv_snapshot<V: Vector>(path: &Path, sim: &Simulation<V>) -> Result<(), IoError> {
    write_atomically(path, |w| write_csv_snapshot_to(w, sim))
}

/// Writes the CSV snapshot of `sim` to `w`.
pub fn write_csv_snapshot_to<W: Write, V: Vector>(
    w: &mut W,
    sim: &Simulation<V>,
) -> io::Result<()> {
    let fp = &sim.particles;
    let names: Vec<_> = sim.fluids.iter().map(|f| csv_field(&f.name)).collect();
    if V::DIM == 3 {
        writeln!(w, "{CSV_SNAPSHOT_HEADER_3D}")?;
    } else {
        writeln!(w, "{CSV_SNAPSHOT_HEADER}")?;
    }
    for i in sim.id_order() {
        let i = i as usize;
        let (x, v) = (fp.pos[i], fp.vel[i]);
        for d in 0..V::DIM {
            write!(w, "{},", x.axis(d))?;
        }
        for d in 0..V::DIM {
            write!(w, "{},", v.axis(d))?;
        }
        writeln!(
            w,
            "{},{},{}",
            fp.rho[i],
            sim.gauge_pressure(i),
            names[fp.fluid[i] as usize]
        )?;
    }
    Ok(())
}
