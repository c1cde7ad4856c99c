//! `--set dotted.path=value` overrides, applied to the resolved case as a TOML table.
//!
//! The value is parsed as a TOML value (`60`, `[0.0, -9.81]`, `"csv"`, `{ center = [0, 0], omega = 1 }`),
//! else taken as a string (`csv`). Arrays of tables are addressed by index (`fluid.0.sound_speed`) or by
//! `name` (`fluid.water.sound_speed`). The path must exist in the resolved case, except that the last
//! key may be an optional key of the schema that the case leaves out (`output.body_interval`).

use crate::error::CaseError;
use crate::schema::Case;
use toml::{Table, Value};

/// What one override did: its path with array elements as indices, and whether it added a key.
pub(crate) struct Applied {
    pub path: Vec<String>,
    pub inserted: bool,
}

impl Applied {
    /// An override applied at `path` (its array elements where `is_index`), added or replaced.
    fn at(path: Vec<String>, inserted: bool, is_index: Vec<bool>) -> (Self, Vec<bool>) {
        (Self { path, inserted }, is_index)
    }
}

/// Parses `text` as a TOML value, else returns it as a string.
fn parse_value(text: &str) -> Value {
    let doc = format!("v = {text}");
    match doc.parse::<Table>() {
        Ok(mut t) if t.len() == 1 => t
            .remove("v")
            .unwrap_or_else(|| Value::String(text.to_owned())),
        _ => Value::String(text.to_owned()),
    }
}

fn keys_of(t: &Table) -> String {
    t.keys().cloned().collect::<Vec<_>>().join(", ")
}

fn where_(prefix: &[String]) -> String {
    if prefix.is_empty() {
        "top-level keys are".to_owned()
    } else {
        format!("keys of `{}` are", prefix.join("."))
    }
}

/// The path in serde_path_to_error's notation (`fluid[0].name`), given which segments are indices.
pub(crate) fn serde_path(path: &[String], index: &[bool]) -> String {
    let mut s = String::new();
    for (seg, &is_index) in path.iter().zip(index) {
        if is_index {
            s.push_str(&format!("[{seg}]"));
        } else {
            if !s.is_empty() {
                s.push('.');
            }
            s.push_str(seg);
        }
    }
    s
}

/// Applies one override `path=value` to `root`.
pub(crate) fn apply(
    root: &mut Table,
    ov: &str,
    origin: &str,
) -> Result<(Applied, Vec<bool>), CaseError> {
    let err = |msg: String| CaseError::whole(origin, format!("--set {ov}: {msg}"));
    let Some((path, value)) = ov.split_once('=') else {
        return Err(err("expected `dotted.key=value`".into()));
    };
    let segs: Vec<&str> = path.trim().split('.').map(str::trim).collect();
    if segs.iter().any(|s| s.is_empty()) {
        return Err(err(format!("`{}` is not a dotted key path", path.trim())));
    }
    let value = parse_value(value.trim());
    let mut done: Vec<String> = Vec::new();
    let mut is_index: Vec<bool> = Vec::new();
    let mut table: &mut Table = root;
    let mut k = 0;
    loop {
        let seg = segs[k];
        let last = k + 1 == segs.len();
        if !table.contains_key(seg) {
            if last {
                // Perhaps an optional key the case leaves out; the caller checks the schema takes it.
                done.push(seg.to_owned());
                is_index.push(false);
                table.insert(seg.to_owned(), value);
                return Ok(Applied::at(done, true, is_index));
            }
            let full = segs[..=k].join(".");
            return Err(err(format!(
                "no key `{full}` in the case; {}: {}",
                where_(&done),
                keys_of(table)
            )));
        }
        done.push(seg.to_owned());
        is_index.push(false);
        if last {
            table.insert(seg.to_owned(), value);
            return Ok(Applied::at(done, false, is_index));
        }
        k += 1;
        let here = done.join(".");
        let mut slot = table.get_mut(seg).expect("checked above");
        // Walk through arrays (of tables by index or name, of values by index).
        loop {
            match slot {
                Value::Table(_) => break,
                Value::Array(items) => {
                    let sub = segs[k];
                    let found = sub
                        .parse::<usize>()
                        .ok()
                        .filter(|&i| i < items.len())
                        .or_else(|| {
                            items
                                .iter()
                                .position(|e| e.get("name").and_then(Value::as_str) == Some(sub))
                        });
                    let Some(i) = found else {
                        let list: Vec<String> = items
                            .iter()
                            .enumerate()
                            .map(|(i, e)| match e.get("name").and_then(Value::as_str) {
                                Some(n) => format!("{i} ({n})"),
                                None => i.to_string(),
                            })
                            .collect();
                        return Err(err(format!(
                            "no element `{sub}` in `{here}` (by index or name); its elements are: {}",
                            if list.is_empty() {
                                "none".to_owned()
                            } else {
                                list.join(", ")
                            }
                        )));
                    };
                    done.push(i.to_string());
                    is_index.push(true);
                    if k + 1 == segs.len() {
                        items[i] = value;
                        return Ok(Applied::at(done, false, is_index));
                    }
                    k += 1;
                    slot = &mut items[i];
                }
                _ => {
                    return Err(err(format!(
                        "`{}` is a value, not a table: no key `{}` below it",
                        serde_path(&done, &is_index),
                        segs[k]
                    )));
                }
            }
        }
        let Value::Table(t) = slot else {
            unreachable!("the loop breaks on tables only")
        };
        table = t;
    }
}

/// Deserializes a case table, errors with key paths.
pub(crate) fn from_table(
    table: Table,
) -> Result<Case, serde_path_to_error::Error<toml::de::Error>> {
    serde_path_to_error::deserialize(Value::Table(table))
}
