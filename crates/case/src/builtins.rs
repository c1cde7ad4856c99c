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
        name: "still-tank-3d",
        description: "3D: 0.24 m of water under air at rest in a closed box: stays at rest, hydrostatic pressure",
        toml: include_str!("../../../cases/still-tank-3d.toml"),
    },
    Builtin {
        name: "cone-entry",
        description: "3D: a 30° cone driven into water at 1 m/s, without air: force against von Kármán and Wagner",
        toml: include_str!("../../../cases/cone-entry.toml"),
    },
    Builtin {
        name: "cone-entry-air",
        description: "3D: the 30° cone of cone-entry driven into water at 1 m/s, with air: force against von Kármán and Wagner",
        toml: include_str!("../../../cases/cone-entry-air.toml"),
    },
    Builtin {
        name: "cone-drop",
        description: "3D: a 30° cone of 1.57 kg dropped into water at 2 m/s, without air: speed against von Kármán and Wagner",
        toml: include_str!("../../../cases/cone-drop.toml"),
    },
    Builtin {
        name: "sphere-entry",
        description: "3D: a sphere (R = 0.2 m) driven into water at 1 m/s, without air: force against von Kármán and Wagner",
        toml: include_str!("../../../cases/sphere-entry.toml"),
    },
    Builtin {
        name: "sphere-drop",
        description: "3D: a sphere (R = 0.2 m) of 2.68 kg dropped from 2 cm above the water at 1 m/s, without air: speed against von Kármán and Wagner",
        toml: include_str!("../../../cases/sphere-drop.toml"),
    },
    Builtin {
        name: "bubble-3d",
        description: "3D: a spherical air bubble (R = 0.1 m) rising from rest in a closed 0.5 m water tank",
        toml: include_str!("../../../cases/bubble-3d.toml"),
    },
    Builtin {
        name: "piston-3d",
        description: "3D: a 1 kg piston thrown down at 2 m/s onto 0.5 m of air in a 0.1 m square duct: period 117 ms",
        toml: include_str!("../../../cases/piston-3d.toml"),
    },
    Builtin {
        name: "dam-break-3d",
        description: "3D: collapse of a 1 m × 1 m × 0.5 m water column in a 3 m × 1 m × 1 m tank, no air",
        toml: include_str!("../../../cases/dam-break-3d.toml"),
    },
    Builtin {
        name: "dam-break-extruded",
        description: "3D: the 2D dam break as a slab periodic along y; reproduces the 2D surge",
        toml: include_str!("../../../cases/dam-break-extruded.toml"),
    },
    Builtin {
        name: "catamaran-extruded",
        description: "3D: the catamaran section dropped at 4 m/s, trapping air, extruded along a periodic y: force per metre against the 2D",
        toml: include_str!("../../../cases/catamaran-extruded.toml"),
    },
    Builtin {
        name: "wedge-extruded",
        description: "3D: the wedge at a prescribed 6.15 m/s, without air, extruded along a periodic y: force per metre against the 2D",
        toml: include_str!("../../../cases/wedge-extruded.toml"),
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
    Builtin {
        name: "bubble",
        description: "A circular air bubble (R = 0.1 m) rising from rest in a closed 1 m water tank",
        toml: include_str!("../../../cases/bubble.toml"),
    },
    Builtin {
        name: "piston",
        description: "A 10 kg/m piston thrown down at 2 m/s onto 0.5 m of air in a 0.1 m tube: period 117 ms",
        toml: include_str!("../../../cases/piston.toml"),
    },
    Builtin {
        name: "wedge",
        description: "Zhao, Faltinsen & Aarsnes (1997) 30° wedge, 241 kg/m, dropped into water at 6.15 m/s, with air",
        toml: include_str!("../../../cases/wedge.toml"),
    },
    Builtin {
        name: "wedge-no-air",
        description: "The `wedge` drop without air: 30° wedge, 241 kg/m, into water at 6.15 m/s",
        toml: include_str!("../../../cases/wedge-no-air.toml"),
    },
    Builtin {
        name: "wedge-constant-speed",
        description: "The `wedge` at a prescribed 6.15 m/s, with air: F/(ρV³t) against von Kármán (9.42) and Wagner (23.25)",
        toml: include_str!("../../../cases/wedge-constant-speed.toml"),
    },
    Builtin {
        name: "wedge-constant-speed-no-air",
        description: "The `wedge` at a prescribed 6.15 m/s, without air",
        toml: include_str!("../../../cases/wedge-constant-speed-no-air.toml"),
    },
    Builtin {
        name: "catamaran",
        description: "A catamaran section (beam 0.6 m, 100 kg/m) dropped at 4 m/s into water, trapping air under its wet deck",
        toml: include_str!("../../../cases/catamaran.toml"),
    },
    Builtin {
        name: "catamaran-no-air",
        description: "The `catamaran` drop without air: the wet deck slams the water directly",
        toml: include_str!("../../../cases/catamaran-no-air.toml"),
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
