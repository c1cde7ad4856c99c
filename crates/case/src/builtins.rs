//! The built-in cases: the TOML files under `cases/`, embedded in the binary.

/// A built-in case.
#[derive(Clone, Copy, Debug)]
pub struct Builtin {
    /// Name (also the case's `name` key).
    pub name: &'static str,
    /// One line (also the case's `description` key).
    pub description: &'static str,
    /// The case file.
    pub toml: &'static str,
}

const BUILTINS: &[Builtin] = &[
    Builtin {
        name: "still-tank",
        description: "0.6 m of water under 0.4 m of air at rest in a closed 1 m box: stays at rest, hydrostatic pressure",
        toml: include_str!("../../../cases/still-tank.toml"),
    },
    Builtin {
        name: "still-tank-water",
        description: "0.6 m of water at rest in a closed 1 m box, no air: stays at rest, hydrostatic pressure",
        toml: include_str!("../../../cases/still-tank-water.toml"),
    },
    Builtin {
        name: "elliptical-drop",
        description: "Monaghan & Rafiee (2013) elliptical drop: a stretching drop under a central force, a ≈ 1.93 m at t ≈ 1.21 s",
        toml: include_str!("../../../cases/elliptical-drop.toml"),
    },
    Builtin {
        name: "dam-break",
        description: "Collapse of a 1 m × 2 m water column in a 4 m × 3 m tank, no air",
        toml: include_str!("../../../cases/dam-break.toml"),
    },
    Builtin {
        name: "dam-break-air",
        description: "Collapse of a 1 m × 2 m water column in a 4 m × 3 m tank filled with air",
        toml: include_str!("../../../cases/dam-break-air.toml"),
    },
];

/// Every built-in case.
pub fn builtins() -> &'static [Builtin] {
    BUILTINS
}

/// The built-in case of this name.
pub fn builtin(name: &str) -> Option<&'static Builtin> {
    BUILTINS.iter().find(|b| b.name == name)
}
