//! airwater-case: case files (TOML, `version = 1`) and the geometry that turns a case into an
//! [`airwater_core::Simulation`].
//!
//! - [`load`] / [`parse`]: text → [`Case`], with `--set` overrides, every default filled in, validated;
//!   errors name the origin, the key path and what is allowed ([`CaseError`]).
//! - [`Case::to_toml`]: the resolved case, which parses back to an identical [`Case`].
//! - [`Case::build`]: the lattice, hydrostatic start, walls and setback → [`Built`].
//! - [`builtins`]: the cases under `cases/`, embedded.

#![warn(missing_docs)]

pub mod balance;
mod body;
mod build;
mod builtins;
pub mod coarse;
mod contact;
mod coords;
mod defaults;
mod error;
pub mod extrude;
pub mod hulls;
mod limits;
pub mod memory;
pub mod mesh;
pub mod mesh_solid;
mod overrides;
#[doc(hidden)]
pub mod sample;
mod schema;
pub mod shapes;
pub mod solids;
mod validate;

pub use balance::default_settling;
pub use body::{
    BodyCircle, BodyRectangle, BodyShape, BodySpec, CatamaranSpec, DofMode, DofMotion, ExtrudeSpec,
    MeshSpec, MotionSpec, Prescribed, Sine, WedgeSpec,
};
pub use build::{Built, Stage};
pub use builtins::{Builtin, builtin, builtins};
pub use error::CaseError;
pub use limits::{
    MAX_CASE_BYTES, MAX_CELLS, MAX_DESCRIPTION_BYTES, MAX_NAME_CHARS, MAX_OVERRIDE_BYTES,
    MAX_PARTICLES, MAX_SPAN, MAX_STEPS,
};
pub use memory::{Estimate, available_memory};
pub use schema::{
    Case, CentralForce, Circle, Domain, EosKind, FluidSpec, Output, Paraboloid, Physics, Probe,
    Rect, Region, Resolution, Run, Snapshots, VERSION, ViscosityPairs, Wall,
};

use error::line_column;
use std::path::Path;

/// Loads a case: `source` is a built-in case name or a path to a TOML file (a regular file of at
/// most [`MAX_CASE_BYTES`]); `overrides` are `dotted.path=value` strings (`--set`).
pub fn load(source: &str, overrides: &[String]) -> Result<Case, CaseError> {
    if let Some(b) = builtin(source) {
        return parse(b.toml, &format!("built-in case \"{}\"", b.name), overrides);
    }
    let path = Path::new(source);
    let text = read_case_file(path).map_err(|m| CaseError::whole(source, m))?;
    parse_in(&text, source, path.parent(), overrides)
}

/// The text of a case file: a regular file (not a stream such as a FIFO or `/dev/zero`), read up to
/// [`MAX_CASE_BYTES`] and refused beyond.
fn read_case_file(path: &Path) -> Result<String, String> {
    use std::io::Read;
    let meta = match std::fs::metadata(path) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            let names: Vec<_> = builtins().iter().map(|b| b.name).collect();
            return Err(format!(
                "no built-in case of this name and no such file; the built-in cases are: {}",
                names.join(", ")
            ));
        }
        Err(e) => return Err(format!("cannot read the case file: {e}")),
    };
    if !meta.is_file() {
        return Err(
            "not a regular file: a case file is read only from a regular file (not a directory, device, FIFO or socket)"
                .to_owned(),
        );
    }
    let too_big = || {
        format!(
            "the case file is larger than {} MiB ({MAX_CASE_BYTES} bytes), the most a case file may be",
            MAX_CASE_BYTES >> 20
        )
    };
    if meta.len() > MAX_CASE_BYTES {
        return Err(too_big());
    }
    let file = std::fs::File::open(path).map_err(|e| format!("cannot read the case file: {e}"))?;
    // The file may grow after the check: read one byte past the limit at most.
    let mut bytes = Vec::new();
    file.take(MAX_CASE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| format!("cannot read the case file: {e}"))?;
    if bytes.len() as u64 > MAX_CASE_BYTES {
        return Err(too_big());
    }
    String::from_utf8(bytes)
        .map_err(|e| format!("cannot read the case file: it is not UTF-8 text ({e})"))
}

/// A field of the case whose default depends on other keys (see [`Case::resolved`]).
#[derive(Clone, Copy)]
enum Derived {
    Background,
    DensityDiffusion,
    SettleTime,
    SettleDamping,
    Gamma(usize),
    ReferencePressure(usize),
    WallStrength(usize),
    WallCoreStrength(usize),
}

impl Derived {
    fn of(case: &Case) -> Vec<Derived> {
        let mut out = Vec::new();
        if case.physics.background_pressure.is_none() {
            out.push(Derived::Background);
        }
        if case.physics.density_diffusion.is_none() {
            out.push(Derived::DensityDiffusion);
        }
        if case.run.settle_time.is_none() {
            out.push(Derived::SettleTime);
        }
        if case.run.settle_damping.is_none() {
            out.push(Derived::SettleDamping);
        }
        for (i, f) in case.fluids.iter().enumerate() {
            if f.gamma.is_none() {
                out.push(Derived::Gamma(i));
            }
            if f.reference_pressure.is_none() {
                out.push(Derived::ReferencePressure(i));
            }
            if f.wall_strength.is_none() {
                out.push(Derived::WallStrength(i));
            }
            if f.wall_core_strength.is_none() {
                out.push(Derived::WallCoreStrength(i));
            }
        }
        out
    }

    fn path(self) -> Vec<String> {
        let p = |s: &[&str]| s.iter().map(|s| s.to_string()).collect();
        match self {
            Derived::Background => p(&["physics", "background_pressure"]),
            Derived::DensityDiffusion => p(&["physics", "density_diffusion"]),
            Derived::SettleTime => p(&["run", "settle_time"]),
            Derived::SettleDamping => p(&["run", "settle_damping"]),
            Derived::Gamma(i) => p(&["fluid", &i.to_string(), "gamma"]),
            Derived::ReferencePressure(i) => p(&["fluid", &i.to_string(), "reference_pressure"]),
            Derived::WallStrength(i) => p(&["fluid", &i.to_string(), "wall_strength"]),
            Derived::WallCoreStrength(i) => p(&["fluid", &i.to_string(), "wall_core_strength"]),
        }
    }

    /// Forgets the filled-in value, so it is derived again from the overridden keys.
    fn clear(self, case: &mut Case) {
        match self {
            Derived::Background => case.physics.background_pressure = None,
            Derived::DensityDiffusion => case.physics.density_diffusion = None,
            Derived::SettleTime => case.run.settle_time = None,
            Derived::SettleDamping => case.run.settle_damping = None,
            Derived::Gamma(i) => clear_fluid(case, i, |f| &mut f.gamma),
            Derived::ReferencePressure(i) => clear_fluid(case, i, |f| &mut f.reference_pressure),
            Derived::WallStrength(i) => clear_fluid(case, i, |f| &mut f.wall_strength),
            Derived::WallCoreStrength(i) => clear_fluid(case, i, |f| &mut f.wall_core_strength),
        }
    }
}

/// Forgets the filled-in value `field` of fluid `i` (if there is one).
fn clear_fluid(case: &mut Case, i: usize, field: impl FnOnce(&mut FluidSpec) -> &mut Option<f64>) {
    if let Some(f) = case.fluids.get_mut(i) {
        *field(f) = None;
    }
}

fn de_error(
    origin: &str,
    (text, table): (Option<&str>, &toml::Table),
    e: serde_path_to_error::Error<toml::de::Error>,
) -> CaseError {
    let path = e.path().to_string();
    let inner = e.inner();
    let mut message = error::plain_words(inner.message());
    // A word key given another kind of value: serde's message does not list the words.
    if (message.contains("wanted string or table") || message.contains("unit variant"))
        && let Some(words) = allowed_words(table, &path)
    {
        message = format!("expected a string, one of {words}");
    }
    let mut key = if path == "." { None } else { Some(path) };
    // Name the missing key itself: `resolution.dx`, not `resolution`.
    if let Some(field) = message
        .strip_prefix("missing field `")
        .and_then(|m| m.strip_suffix('`'))
    {
        key = Some(match key {
            Some(k) => format!("{k}.{field}"),
            None => field.to_owned(),
        });
        message = "missing: this key is required".to_owned();
    }
    if let (Some(text), Some(span)) = (text, inner.span()) {
        let (line, column) = line_column(text, span.start);
        message = format!("{message} (line {line}, column {column})");
    }
    match key {
        Some(k) => CaseError::at(origin, k, message),
        None => CaseError::whole(origin, message),
    }
}

/// The words a key of an enum type allows, as serde lists them (`` `none` or `gas` ``): the case
/// `table` deserialized again with the value at the serde `path` (`fluid[0].eos`) replaced by a
/// word no key allows.
fn allowed_words(table: &toml::Table, path: &str) -> Option<String> {
    let mut probe = table.clone();
    let mut value: Option<&mut toml::Value> = None;
    for seg in path.split('.') {
        let (name, indices) = match seg.find('[') {
            Some(i) => (&seg[..i], &seg[i..]),
            None => (seg, ""),
        };
        let mut v = match value {
            None => probe.get_mut(name)?,
            Some(toml::Value::Table(t)) => t.get_mut(name)?,
            Some(_) => return None,
        };
        for index in indices.split(['[', ']']).filter(|s| !s.is_empty()) {
            v = v.as_array_mut()?.get_mut(index.parse::<usize>().ok()?)?;
        }
        value = Some(v);
    }
    *value? = toml::Value::String("\u{1}".into());
    let e = overrides::from_table(probe).err()?;
    let message = e.inner().message();
    message
        .strip_prefix("unknown variant `\u{1}`, expected ")
        .map(|m| m.replace("one of ", ""))
}

/// The table at `path` (array elements by index).
fn table_at<'a>(root: &'a toml::Table, path: &[String]) -> Option<&'a toml::Table> {
    let mut value: Option<&toml::Value> = None;
    for seg in path {
        value = match value {
            None => root.get(seg.as_str()),
            Some(toml::Value::Table(t)) => t.get(seg.as_str()),
            Some(toml::Value::Array(a)) => seg.parse::<usize>().ok().and_then(|i| a.get(i)),
            Some(_) => None,
        };
        value?;
    }
    match value {
        None => Some(root),
        Some(v) => v.as_table(),
    }
}

/// Parses a case from `text`; `origin` names it in errors (a file path or `built-in case "NAME"`);
/// `overrides` are `dotted.path=value` strings applied after the defaults are filled in. A relative
/// `body.mesh.file` is refused: [`load`] a case file to resolve one against its directory.
pub fn parse(text: &str, origin: &str, overrides: &[String]) -> Result<Case, CaseError> {
    parse_in(text, origin, None, overrides)
}

/// [`parse`], the mesh files read with relative paths resolved against `dir`.
fn parse_in(
    text: &str,
    origin: &str,
    dir: Option<&Path>,
    overrides: &[String],
) -> Result<Case, CaseError> {
    let table: toml::Table = text.parse().map_err(|e: toml::de::Error| {
        let at = e.span().map(|s| line_column(text, s.start));
        let message = match at {
            Some((line, column)) => format!(
                "TOML syntax error at line {line}, column {column}: {}",
                e.message()
            ),
            None => format!("TOML syntax error: {}", e.message()),
        };
        CaseError::whole(origin, message)
    })?;
    match table.get("version") {
        None => {
            return Err(CaseError::at(
                origin,
                "version",
                format!("missing: a case file starts with `version = {VERSION}`"),
            ));
        }
        Some(toml::Value::Integer(VERSION)) => {}
        Some(v) => {
            return Err(CaseError::at(
                origin,
                "version",
                format!("unsupported version {v}; this airwater reads version = {VERSION}"),
            ));
        }
    }
    let de = toml::Deserializer::parse(text)
        .map_err(|e| CaseError::whole(origin, e.message().to_owned()))?;
    let mut written: Case = serde_path_to_error::deserialize(de)
        .map_err(|e| de_error(origin, (Some(text), &table), e))?;
    written.dimension_defaults(&table);
    let mut case = written.resolved();
    if overrides.is_empty() {
        body::read_meshes(&mut case, origin, dir)?;
        case.validate(origin)?;
        return Ok(case);
    }

    if let Some(ov) = overrides.iter().find(|o| o.len() > MAX_OVERRIDE_BYTES) {
        let head: String = ov.chars().take(40).collect();
        return Err(CaseError::whole(
            origin,
            format!(
                "--set {head}…: the override is {} bytes long; at most {MAX_OVERRIDE_BYTES}",
                ov.len()
            ),
        ));
    }
    let origin = format!("{origin} (with --set {})", overrides.join(", --set "));
    let mut table = toml::Table::try_from(&case)
        .map_err(|e| CaseError::whole(&origin, format!("cannot apply the overrides: {e}")))?;
    let mut applied = Vec::new();
    for ov in overrides {
        let before = table.clone();
        let (a, is_index) = overrides::apply(&mut table, ov, &origin)?;
        if a.inserted {
            // A key the case leaves out: fine if the schema has it.
            if let Err(e) = overrides::from_table(table.clone()) {
                let at = overrides::serde_path(&a.path, &is_index);
                if e.inner().message().starts_with("unknown field") && e.path().to_string() == at {
                    let full = a.path.join(".");
                    let keys = table_at(&before, &a.path[..a.path.len() - 1])
                        .map(|t| t.keys().cloned().collect::<Vec<_>>().join(", "))
                        .unwrap_or_default();
                    let parent_name = a.path[..a.path.len() - 1].join(".");
                    let which = if parent_name.is_empty() {
                        "top-level keys are".to_owned()
                    } else {
                        format!("keys of `{parent_name}` are")
                    };
                    return Err(CaseError::whole(
                        &origin,
                        format!("--set {ov}: no key `{full}` in the case; {which}: {keys}"),
                    ));
                }
            }
        }
        applied.push(a.path);
    }
    let mut case =
        overrides::from_table(table.clone()).map_err(|e| de_error(&origin, (None, &table), e))?;
    // Defaults that depend on other keys follow the overrides, unless an override set them.
    for d in Derived::of(&written) {
        let path = d.path();
        if !applied.iter().any(|a| path.starts_with(a)) {
            d.clear(&mut case);
        }
    }
    let mut case = case.resolved();
    body::read_meshes(&mut case, &origin, dir)?;
    case.validate(&origin)?;
    Ok(case)
}
