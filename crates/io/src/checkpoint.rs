//! `DIR/checkpoint.bin`: everything needed to continue a run exactly where it stopped.
//!
//! Layout (all integers little-endian):
//!
//! | bytes | what |
//! |---|---|
//! | 8 | magic `AIRWCKPT` |
//! | 4 | format version ([`FORMAT_VERSION`], `u32`) |
//! | 8 | payload length (`u64`) |
//! | 8 | FNV-1a 64 hash of the payload (`u64`) |
//! | … | payload: a [`Checkpoint`] in postcard |
//!
//! The payload holds the resolved case TOML (so a resume rebuilds geometry and fluids from it), the
//! simulation's dynamic state ([`airwater_core::SimState`]) and the run loop's state
//! ([`RunState`]: next output time, snapshot list, the byte length of every series file at the
//! checkpoint). It is written whole to a temporary sibling and renamed into place, so `checkpoint.bin`
//! is always a complete checkpoint — the previous one until the new one is whole — whatever happens
//! to the process. It is not synced to disk (nor are the series): after a power cut a resume may
//! find the files shorter than the checkpoint says and refuse, saying so.
//!
//! Reading checks the magic, the version, the length and the hash before decoding, and decoding
//! never trusts a length prefix for an allocation (serde's vectors grow as elements arrive), so a
//! damaged or foreign file is an error that says so, never a panic or a huge allocation.
//!
//! Bump [`FORMAT_VERSION`] whenever [`Checkpoint`], [`RunState`] or `SimState` change shape:
//! postcard is not self-describing, an old file would not decode (version 5: `SimState` records
//! the peak speed since t = 0).

use crate::error::IoError;
use crate::fsutil::write_atomically;
use airwater_core::{SimState, Vec2, Vector};
use serde::{Deserialize, Serialize};
use std::io::{self, Write};
use std::path::Path;

/// First bytes of a checkpoint file.
pub const MAGIC: [u8; 8] = *b"AIRWCKPT";
/// The checkpoint format this build writes and reads.
pub const FORMAT_VERSION: u32 = 5;
/// The file name inside the output directory.
pub const CHECKPOINT_FILE: &str = "checkpoint.bin";

const HEADER: usize = 8 + 4 + 8 + 8;

/// The length of one series file at the checkpoint.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct SeriesMark {
    /// Path relative to the output directory, `/`-separated (`diagnostics.csv`,
    /// `particles/times.csv`).
    pub file: String,
    /// Its length in bytes: header and the rows up to the checkpoint.
    pub len: u64,
}

/// The run loop's state at a checkpoint.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RunState {
    /// Index of the next output (series rows and snapshot); its time is `index × output_interval`.
    pub output_index: u64,
    /// Index of the next `bodies.csv` row; its time is `index × output.body_interval`.
    pub body_index: u64,
    /// Simulated time of the next periodic checkpoint \[s\].
    pub next_checkpoint: f64,
    /// The snapshots written so far: (time \[s\], path relative to the output directory).
    pub snapshots: Vec<(f64, String)>,
    /// Every series file and its length at the checkpoint.
    pub series: Vec<SeriesMark>,
    /// Wall-clock seconds spent on the run before this checkpoint, over all its sessions.
    pub wall_seconds: f64,
    /// How many times the run was resumed before.
    pub resumes: u32,
    /// Simulated time of the last series row and snapshot written \[s\] (`None` before the first):
    /// the end time that is not on the output grid gets its row once, not again on a resume.
    pub last_output: Option<f64>,
    /// Simulated time of the last `bodies.csv` rows written \[s\].
    pub last_body: Option<f64>,
}

impl RunState {
    /// The recorded length of series `file`.
    pub fn series_len(&self, file: &str) -> Option<u64> {
        self.series.iter().find(|m| m.file == file).map(|m| m.len)
    }
}

/// A checkpoint: the case, the simulation state and the run loop's state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct Checkpoint<V: Vector = Vec2> {
    /// The program that wrote it (`airwater 0.1.0`), for messages.
    pub writer: String,
    /// The resolved case as TOML (what `case.toml` holds).
    pub case_toml: String,
    /// The simulation's dynamic state.
    pub sim: SimState<V>,
    /// The run loop's state.
    pub run: RunState,
}

/// FNV-1a, 64 bits.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The bytes of a checkpoint file.
pub fn encode<V: Vector>(c: &Checkpoint<V>) -> Result<Vec<u8>, String> {
    let payload = postcard::to_allocvec(c).map_err(|e| format!("cannot encode: {e}"))?;
    let mut out = Vec::with_capacity(HEADER + payload.len());
    out.extend_from_slice(&MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&fnv1a(&payload).to_le_bytes());
    out.extend_from_slice(&payload);
    Ok(out)
}

/// Decodes the bytes of a checkpoint file; the error says what is wrong with them.
pub fn decode<V: Vector>(bytes: &[u8]) -> Result<Checkpoint<V>, String> {
    if bytes.len() < 8 || bytes[..8] != MAGIC {
        return Err("not an airwater checkpoint (no AIRWCKPT header)".into());
    }
    if bytes.len() < HEADER {
        return Err(format!(
            "truncated: {} bytes, shorter than the header",
            bytes.len()
        ));
    }
    let word = |at: usize| u64::from_le_bytes(bytes[at..at + 8].try_into().unwrap_or([0; 8]));
    let version = u32::from_le_bytes(bytes[8..12].try_into().unwrap_or([0; 4]));
    if version != FORMAT_VERSION {
        return Err(format!(
            "checkpoint format version {version}; this airwater reads version {FORMAT_VERSION}"
        ));
    }
    let (len, hash) = (word(12), word(20));
    let payload = &bytes[HEADER..];
    if payload.len() as u64 != len {
        return Err(format!(
            "truncated or padded: {} bytes of payload, the header says {len}",
            payload.len()
        ));
    }
    if fnv1a(payload) != hash {
        return Err("damaged: the payload does not match its hash".into());
    }
    let (c, rest) = postcard::take_from_bytes::<Checkpoint<V>>(payload)
        .map_err(|e| format!("cannot decode the payload: {e}"))?;
    if !rest.is_empty() {
        return Err(format!("{} bytes left over after the payload", rest.len()));
    }
    Ok(c)
}

/// Writes `dir/checkpoint.bin` atomically (temporary sibling, renamed).
pub fn write_checkpoint<V: Vector>(dir: &Path, c: &Checkpoint<V>) -> Result<(), IoError> {
    let path = dir.join(CHECKPOINT_FILE);
    let bytes = encode(c).map_err(|m| {
        IoError::new(
            "write",
            &path,
            io::Error::new(io::ErrorKind::InvalidData, m),
        )
    })?;
    write_atomically(&path, |w| w.write_all(&bytes))
}

/// Reads `dir/checkpoint.bin`.
pub fn read_checkpoint<V: Vector>(dir: &Path) -> Result<Checkpoint<V>, IoError> {
    let path = dir.join(CHECKPOINT_FILE);
    let bytes = std::fs::read(&path).map_err(|e| IoError::new("read", &path, e))?;
    decode(&bytes).map_err(|m| {
        IoError::new(
            "read the checkpoint",
            &path,
            io::Error::new(io::ErrorKind::InvalidData, m),
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use airwater_core::{ParticleState, Vec2};

    fn sample() -> Checkpoint {
        Checkpoint {
            writer: "test".into(),
            case_toml: "version = 1\n".into(),
            sim: SimState {
                time: 0.125,
                step_count: 7,
                dt: 1e-4,
                fluids: 1,
                particles: ParticleState {
                    pos: vec![Vec2::new(0.1, f64::MIN_POSITIVE), Vec2::new(-0.0, 1e300)],
                    rho: vec![1000.0, f64::NAN],
                    id: vec![1, 0],
                    ..Default::default()
                },
                ..Default::default()
            },
            run: RunState {
                output_index: 3,
                snapshots: vec![(0.0, "particles/particles_000000.vtu".into())],
                series: vec![SeriesMark {
                    file: "diagnostics.csv".into(),
                    len: 1234,
                }],
                ..Default::default()
            },
        }
    }

    #[test]
    fn round_trips_bit_for_bit_and_refuses_damage() {
        let c = sample();
        let bytes = encode(&c).unwrap();
        let back: Checkpoint = decode(&bytes).unwrap();
        assert_eq!(back.run, c.run);
        assert_eq!(back.sim.particles.pos, c.sim.particles.pos);
        assert!(back.sim.particles.rho[1].is_nan());
        assert_eq!(
            back.sim.particles.pos[1].x.to_bits(),
            (-0.0f64).to_bits(),
            "the sign of zero survives"
        );
        assert!(
            decode::<Vec2>(b"hello")
                .unwrap_err()
                .contains("not an airwater")
        );
        assert!(
            decode::<Vec2>(&bytes[..bytes.len() - 1])
                .unwrap_err()
                .contains("truncated")
        );
        assert!(
            decode::<Vec2>(&bytes[..20])
                .unwrap_err()
                .contains("truncated")
        );
        let mut bad = bytes.clone();
        *bad.last_mut().unwrap() ^= 1;
        assert!(decode::<Vec2>(&bad).unwrap_err().contains("damaged"));
        let mut old = bytes.clone();
        old[8] = 9;
        assert!(decode::<Vec2>(&old).unwrap_err().contains("version 9"));
        // A payload that claims a huge vector, with a matching header: an error, no allocation.
        let mut payload = vec![4, b't', b'e', b's', b't'];
        payload.extend_from_slice(&[0xff, 0xff, 0xff, 0xff, 0x0f]);
        let mut forged = Vec::new();
        forged.extend_from_slice(&MAGIC);
        forged.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        forged.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        forged.extend_from_slice(&fnv1a(&payload).to_le_bytes());
        forged.extend_from_slice(&payload);
        assert!(
            decode::<Vec2>(&forged)
                .unwrap_err()
                .contains("cannot decode")
        );
    }
}
