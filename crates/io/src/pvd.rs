//! A ParaView `.pvd` collection: the list of snapshot files with their times, rewritten whole (and
//! atomically) after every snapshot so ParaView can open a run while it is going on.

use crate::error::IoError;
use crate::fsutil::{write_atomically, xml_escape};
use std::io::{self, Write};
use std::path::Path;

/// Writes the collection `path` listing `entries`: (simulated time \[s\], snapshot file path relative
/// to the directory of `path`, with `/` separators).
pub fn write_pvd(path: &Path, entries: &[(f64, String)]) -> Result<(), IoError> {
    write_atomically(path, |w| write_pvd_to(w, entries))
}

/// Writes the `.pvd` document listing `entries` to `w`.
pub fn write_pvd_to<W: Write>(w: &mut W, entries: &[(f64, String)]) -> io::Result<()> {
    writeln!(w, "<?xml version=\"1.0\"?>")?;
    writeln!(
        w,
        "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">"
    )?;
    writeln!(w, "  <Collection>")?;
    for (time, file) in entries {
        writeln!(
            w,
            "    <DataSet timestep=\"{time}\" group=\"\" part=\"0\" file=\"{}\"/>",
            xml_escape(file)
        )?;
    }
    writeln!(w, "  </Collection>")?;
    writeln!(w, "</VTKFile>")
}
