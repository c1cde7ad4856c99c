//! Time series as CSV, one row per output time, each row flushed as soon as it is written so that a
//! crash loses nothing:
//!
//! - [`DiagnosticsWriter`]: `DIR/diagnostics.csv`, the global [`Diagnostics`];
//! - [`ProbesWriter`]: `DIR/probes.csv`, gauge pressure at named points;
//! - [`BodiesWriter`]: `DIR/bodies.csv`, the state of rigid bodies.
//!
//! Numbers use Rust's shortest round-trip form of `f64` (`{}`), so they parse back exactly.
//!
//! A resumed run reopens each file with `resume(…, len)`: the file is cut back to the `len` bytes
//! it had at the checkpoint (rows written after it are dropped, to be written again identically)
//! and appended to; `len()` is the length to record in a checkpoint.

use crate::error::IoError;
use crate::fsutil::{append_at, create, csv_field, open_to_resume, resume_error};
use airwater_core::{Diagnostics, Vector};
use std::fmt::Write as _;
use std::fs::File;
use std::io::{self, BufRead, BufReader, BufWriter, Read, Write};
use std::path::{Path, PathBuf};

/// The fixed leading columns of `diagnostics.csv`.
pub const DIAGNOSTICS_COLUMNS: &str = "time,step,dt,kinetic_energy,potential_energy,internal_energy,max_speed,momentum_x,momentum_y,angular_momentum,crossings";

/// The header of `bodies.csv`.
pub const BODIES_HEADER: &str = "time,body,x,y,theta,vx,vy,omega,ax,ay,fx,fy,torque";
/// The header of a 3D run's `bodies.csv` (the quaternion turns the body frame into the world's).
pub const BODIES_HEADER_3D: &str = "time,body,x,y,z,qw,qx,qy,qz,vx,vy,vz,omega_x,omega_y,omega_z,ax,ay,az,fx,fy,fz,torque_x,torque_y,torque_z";

/// A writer of a series file, for the run's outputs.
pub(crate) trait SeriesFile {
    /// The file name in the output directory.
    const FILE: &'static str;
    /// Cuts the file back to its length at the checkpoint (after `reopen`).
    fn cut(&mut self) -> Result<(), IoError>;
    /// The file's length so far \[bytes\].
    fn len(&self) -> u64;
}

/// How a writer opens its file: created (truncated), or kept for a resume after its first `len`
/// bytes, cut there at once ([`Series::resume`]) or later ([`Series::reopen`]).
#[derive(Clone, Copy)]
enum Open {
    Create,
    Resume(u64),
    Reopen(u64),
}

/// A writer of a series (the struct, with the doc comments given) and the methods every one has:
/// its file name, opening, path and length. With a
/// `$count` field, the writer opens with the names of its columns: `header(names)` gives its
/// header and `$count` their number.
macro_rules! series_writer {
    ($(#[$doc:meta])* $writer:ident, $file:literal) => {
        $(#[$doc])*
        #[derive(Debug)]
        pub struct $writer {
            series: Series,
        }

        impl $writer {
            #[doc = concat!("Creates (truncates) `dir/", $file, "` with its header.")]
            pub fn new(dir: &Path) -> Result<Self, IoError> {
                Self::open(dir, Open::Create)
            }

            #[doc = concat!("Reopens `dir/", $file, "` of a resumed run, cut back to its first `len` bytes.")]
            pub fn resume(dir: &Path, len: u64) -> Result<Self, IoError> {
                Self::open(dir, Open::Resume(len))
            }

            #[doc = concat!("Checks `dir/", $file, "` for a resume like `resume`, but cuts nothing until [`Self::cut`].")]
            #[allow(dead_code, reason = "a writer whose header depends on the dimension reopens by its `open_in`")]
            pub(crate) fn reopen(dir: &Path, len: u64) -> Result<Self, IoError> {
                Self::open(dir, Open::Reopen(len))
            }
        }
        series_writer!(@common $writer, $file);
    };
    ($(#[$doc:meta])* $writer:ident, $file:literal, $count:ident) => {
        $(#[$doc])*
        #[derive(Debug)]
        pub struct $writer {
            series: Series,
            $count: usize,
        }

        impl $writer {
            #[doc = concat!("Creates (truncates) `dir/", $file, "` with the header for the columns `names`.")]
            pub fn new<I, S>(dir: &Path, names: I) -> Result<Self, IoError>
            where
                I: IntoIterator<Item = S>,
                S: AsRef<str>,
            {
                Self::open(dir, names, Open::Create)
            }

            #[doc = concat!("Reopens `dir/", $file, "` of a resumed run, cut back to its first `len` bytes.")]
            pub fn resume<I, S>(dir: &Path, names: I, len: u64) -> Result<Self, IoError>
            where
                I: IntoIterator<Item = S>,
                S: AsRef<str>,
            {
                Self::open(dir, names, Open::Resume(len))
            }

            #[doc = concat!("Checks `dir/", $file, "` for a resume like `resume`, but cuts nothing until [`Self::cut`].")]
            #[allow(dead_code, reason = "a writer whose header depends on the dimension reopens by its `open_in`")]
            pub(crate) fn reopen<I, S>(dir: &Path, names: I, len: u64) -> Result<Self, IoError>
            where
                I: IntoIterator<Item = S>,
                S: AsRef<str>,
            {
                Self::open(dir, names, Open::Reopen(len))
            }

            fn open<I, S>(dir: &Path, names: I, how: Open) -> Result<Self, IoError>
            where
                I: IntoIterator<Item = S>,
                S: AsRef<str>,
            {
                let names: Vec<String> = names.into_iter().map(|s| s.as_ref().to_owned()).collect();
                Ok(Self {
                    series: Series::open(dir.join(Self::FILE), &Self::header(&names), how)?,
                    $count: names.len(),
                })
            }
        }
        series_writer!(@common $writer, $file);
    };
    (@common $writer:ident, $file:literal) => {
        impl SeriesFile for $writer {
            const FILE: &'static str = $file;

            fn cut(&mut self) -> Result<(), IoError> {
                self.series.cut()
            }

            fn len(&self) -> u64 {
                self.series.len
            }
        }

        impl $writer {
            /// The file name in the output directory.
            pub const FILE: &str = $file;

            /// The file's path.
            pub fn path(&self) -> &Path {
                &self.series.path
            }

            /// The file's length so far \[bytes\].
            pub fn len(&self) -> u64 {
                self.series.len
            }

            /// True before the header is written (never, for a writer that was created).
            pub fn is_empty(&self) -> bool {
                self.series.len == 0
            }
        }
    };
}

/// A CSV file written row by row, flushed after each.
#[derive(Debug)]
struct Series {
    w: BufWriter<File>,
    path: PathBuf,
    line: String,
    /// Bytes in the file (all flushed).
    len: u64,
}

impl Series {
    fn create(path: PathBuf, header: &str) -> Result<Self, IoError> {
        let w = create(&path)?;
        let mut s = Self {
            w,
            path,
            line: String::with_capacity(256),
            len: 0,
        };
        s.line.push_str(header);
        s.emit()?;
        Ok(s)
    }

    /// Reopens `path` to append after its first `len` bytes, which must start with `header` and a
    /// newline; anything after them is cut off.
    fn resume(path: PathBuf, header: &str, len: u64) -> Result<Self, IoError> {
        let mut s = Self::reopen(path, header, len)?;
        s.cut()?;
        Ok(s)
    }

    /// [`Series::resume`] without the cut: checks the file and keeps it as it is until [`Series::cut`],
    /// so that a resume refused later leaves it untouched.
    fn reopen(path: PathBuf, header: &str, len: u64) -> Result<Self, IoError> {
        let file = open_to_resume(&path, len)?;
        let mut first = String::new();
        BufReader::new((&file).take(header.len() as u64 + 1))
            .read_line(&mut first)
            .map_err(|e| IoError::new("read", &path, e))?;
        if first.strip_suffix('\n') != Some(header) || (first.len() as u64) > len {
            return Err(resume_error(
                &path,
                format!("its first line is not the header this run writes ({header})"),
            ));
        }
        Ok(Self {
            w: BufWriter::new(file),
            path,
            line: String::with_capacity(256),
            len,
        })
    }

    /// Cuts the file back to `len` bytes and appends from there.
    fn cut(&mut self) -> Result<(), IoError> {
        let file = self
            .w
            .get_ref()
            .try_clone()
            .map_err(|e| IoError::new("open", &self.path, e))?;
        self.w = append_at(file, &self.path, self.len)?;
        Ok(())
    }

    /// Writes `self.line` plus a newline, flushes, and empties the line.
    fn emit(&mut self) -> Result<(), IoError> {
        self.line.push('\n');
        let r = self
            .w
            .write_all(self.line.as_bytes())
            .and_then(|()| self.w.flush());
        if r.is_ok() {
            self.len += self.line.len() as u64;
        }
        self.line.clear();
        r.map_err(|e| IoError::new("write", &self.path, e))
    }

    fn open(path: PathBuf, header: &str, how: Open) -> Result<Self, IoError> {
        match how {
            Open::Create => Self::create(path, header),
            Open::Resume(len) => Self::resume(path, header, len),
            Open::Reopen(len) => Self::reopen(path, header, len),
        }
    }

    fn mismatch(&mut self, what: String) -> IoError {
        self.line.clear();
        IoError::new(
            "write",
            &self.path,
            io::Error::new(io::ErrorKind::InvalidInput, what),
        )
    }
}

series_writer!(
    /// Writes `DIR/diagnostics.csv`: `time` \[s\], `step`, `dt` \[s\], `kinetic_energy`,
    /// `potential_energy`, `internal_energy` [J/m], `max_speed` [m/s], `momentum_x`, `momentum_y`
    /// [kg/s], `angular_momentum` [kg m/s], `crossings`, then per fluid `mass_NAME` [kg/m],
    /// `rho_min_NAME`, `rho_max_NAME` [kg/m³], `count_NAME`, then in 3D
    /// [`DIAGNOSTICS_COLUMNS_3D`], and last [`PEAK_SPEED_COLUMN`].
    DiagnosticsWriter,
    "diagnostics.csv",
    fluids
);

/// The columns a 3D run's `diagnostics.csv` adds after every 2D one: the z component of the momentum
/// and the x and y components of the angular momentum (whose z component is `angular_momentum`).
pub const DIAGNOSTICS_COLUMNS_3D: &str = "momentum_z,angular_momentum_x,angular_momentum_y";

/// The last column of `diagnostics.csv`: the largest fluid speed at any step since t = 0, up to
/// this row [m/s] (during the settling, since it began). `max_speed` is the speed at the row's
/// time; a check of rest reads this one, which sees a peak between two output times.
pub const PEAK_SPEED_COLUMN: &str = "peak_speed";

impl DiagnosticsWriter {
    /// Creates (truncates) `dir/diagnostics.csv` of a run in `dim` dimensions (2 or 3, which adds
    /// [`DIAGNOSTICS_COLUMNS_3D`] before the last column) for the fluids `names`; for a resume,
    /// `len` bytes are checked and kept (cut when the run starts).
    pub fn open_in(
        dim: usize,
        dir: &Path,
        names: &[&str],
        len: Option<u64>,
    ) -> Result<Self, IoError> {
        let names: Vec<String> = names.iter().map(|s| s.to_string()).collect();
        let header = Self::header_in(dim, &names);
        let how = len.map_or(Open::Create, Open::Reopen);
        Ok(Self {
            series: Series::open(dir.join(Self::FILE), &header, how)?,
            fluids: names.len(),
        })
    }

    fn header(fluid_names: &[String]) -> String {
        Self::header_in(2, fluid_names)
    }

    /// The columns in `dim` dimensions: the fixed ones, each fluid's, the 3D ones, the peak speed.
    fn header_in(dim: usize, fluid_names: &[String]) -> String {
        let mut header = String::from(DIAGNOSTICS_COLUMNS);
        for name in fluid_names {
            for column in ["mass", "rho_min", "rho_max", "count"] {
                header.push(',');
                header.push_str(&csv_field(&format!("{column}_{name}")));
            }
        }
        if dim == 3 {
            header.push(',');
            header.push_str(DIAGNOSTICS_COLUMNS_3D);
        }
        header.push(',');
        header.push_str(PEAK_SPEED_COLUMN);
        header
    }

    /// Appends one row and flushes it. Fails (naming the file) when `d` has another number of fluids
    /// than the header.
    pub fn row<V: Vector>(&mut self, d: &Diagnostics<V>) -> Result<(), IoError> {
        if d.fluids.len() != self.fluids {
            let what = format!(
                "diagnostics of {} fluids for a header of {}",
                d.fluids.len(),
                self.fluids
            );
            return Err(self.series.mismatch(what));
        }
        let line = &mut self.series.line;
        let _ = write!(
            line,
            "{},{},{},{},{},{},{},{},{},{},{}",
            d.time,
            d.step,
            d.dt,
            d.kinetic_energy,
            d.potential_energy,
            d.internal_energy,
            d.max_speed,
            d.momentum.axis(0),
            d.momentum.axis(1),
            V::spin_axis(d.angular_momentum, 2),
            d.crossings
        );
        for f in &d.fluids {
            let _ = write!(line, ",{},{},{},{}", f.mass, f.rho_min, f.rho_max, f.count);
        }
        if V::DIM == 3 {
            let l = d.angular_momentum;
            let (lx, ly) = (V::spin_axis(l, 0), V::spin_axis(l, 1));
            let _ = write!(line, ",{},{lx},{ly}", d.momentum.axis(2));
        }
        let _ = write!(line, ",{}", d.peak_speed);
        self.series.emit()
    }
}

series_writer!(
    /// Writes `DIR/probes.csv`: `time` \[s\], then one column of gauge pressure \[Pa\] per probe; an empty
    /// cell where a probe had no fluid around it.
    ProbesWriter,
    "probes.csv",
    probes
);

impl ProbesWriter {
    fn header(probe_names: &[String]) -> String {
        let mut header = String::from("time");
        for name in probe_names {
            header.push(',');
            header.push_str(&csv_field(name));
        }
        header
    }

    /// Appends the values at `time` \[s\] (one per probe, in header order) and flushes.
    pub fn row(&mut self, time: f64, values: &[Option<f64>]) -> Result<(), IoError> {
        if values.len() != self.probes {
            let what = format!(
                "{} probe values for a header of {}",
                values.len(),
                self.probes
            );
            return Err(self.series.mismatch(what));
        }
        let line = &mut self.series.line;
        let _ = write!(line, "{time}");
        for v in values {
            line.push(',');
            if let Some(v) = v {
                let _ = write!(line, "{v}");
            }
        }
        self.series.emit()
    }
}

series_writer!(
    /// Writes `DIR/bodies.csv` with header [`BODIES_HEADER`]: `time` \[s\], `body` (name), centre of mass
    /// `x`, `y` \[m\], angle `theta` \[rad\], `vx`, `vy` [m/s], `omega` [rad/s], `ax`, `ay` [m/s²], force
    /// `fx`, `fy` [N/m] and `torque` \[N\] (per unit depth).
    BodiesWriter,
    "bodies.csv"
);

impl BodiesWriter {
    fn open(dir: &Path, how: Open) -> Result<Self, IoError> {
        Self::open_header(dir, BODIES_HEADER, how)
    }

    fn open_header(dir: &Path, header: &str, how: Open) -> Result<Self, IoError> {
        Ok(Self {
            series: Series::open(dir.join(Self::FILE), header, how)?,
        })
    }

    /// `bodies.csv` of a run in `dim` dimensions ([`BODIES_HEADER`] or [`BODIES_HEADER_3D`]),
    /// created, or for a resume checked with its first `len` bytes kept.
    pub fn open_in(dim: usize, dir: &Path, len: Option<u64>) -> Result<Self, IoError> {
        let header = if dim == 3 {
            BODIES_HEADER_3D
        } else {
            BODIES_HEADER
        };
        Self::open_header(dir, header, len.map_or(Open::Create, Open::Reopen))
    }

    /// Appends the state of body `name` at `time` \[s\]: `values` are `x, y, theta, vx, vy, omega,
    /// ax, ay, fx, fy, torque` in the units of the header. Flushes.
    pub fn row(&mut self, time: f64, name: &str, values: &[f64]) -> Result<(), IoError> {
        let line = &mut self.series.line;
        let _ = write!(line, "{time},{}", csv_field(name));
        for v in values {
            let _ = write!(line, ",{v}");
        }
        self.series.emit()
    }
}
