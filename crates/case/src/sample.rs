//! Case-file text for tests and benches: the tables most small cases share, written once. Numbers
//! are written with `{:?}` (always with a decimal point or an exponent), so they read back exactly.
//! Each piece ends with a newline and leaves its table open, so that more keys can follow it. And
//! the triangle meshes of a box and a sphere, for the mesh tests.

use glam::DVec3;
use std::collections::HashMap;

/// `version`, `name`, a domain from the origin to `max`, the spacing `dx` and the `[run]` table with
/// its end time and output interval \[s\].
pub fn head(name: &str, max: [f64; 2], dx: f64, end_time: f64, output_interval: f64) -> String {
    format!(
        "version = 1\nname = \"{name}\"\n[domain]\nmin = [0.0, 0.0]\nmax = [{:?}, {:?}]\n\
         [resolution]\ndx = {dx:?}\n[run]\nend_time = {end_time:?}\noutput_interval = {output_interval:?}\n",
        max[0], max[1]
    )
}

/// A `[[fluid]]` of Tait water, ρ0 = 1000 kg/m³, with the sound speed `c` \[m/s\].
pub fn water(c: f64) -> String {
    format!("[[fluid]]\nname = \"water\"\neos = \"tait\"\nrho0 = 1000.0\nsound_speed = {c:?}\n")
}

/// A `[[fluid]]` of adiabatic air, ρ0 = 1.2 kg/m³.
pub const AIR: &str = "[[fluid]]\nname = \"air\"\neos = \"adiabatic\"\nrho0 = 1.2\n";

/// A `[[region]]` of `fluid` filling the rectangle from `min` to `max` \[m\].
pub fn region(fluid: &str, min: [f64; 2], max: [f64; 2]) -> String {
    format!(
        "[[region]]\nfluid = \"{fluid}\"\nrectangle = {{ min = [{:?}, {:?}], max = [{:?}, {:?}] }}\n",
        min[0], min[1], max[0], max[1]
    )
}

/// A `[[wall]]` box from the origin to `max` \[m\].
pub fn walls(max: [f64; 2]) -> String {
    format!(
        "[[wall]]\nbox = {{ min = [0.0, 0.0], max = [{:?}, {:?}] }}\n",
        max[0], max[1]
    )
}

/// A `[[body]]` named `name`, of the shape `shape` (a key and its value, such as
/// `circle = { radius = 0.1 }`), at `position` \[m\] (its mass or density to follow).
pub fn body(name: &str, shape: &str, position: [f64; 2]) -> String {
    format!(
        "[[body]]\nname = \"{name}\"\n{shape}\nposition = [{:?}, {:?}]\n",
        position[0], position[1]
    )
}

/// The motion of a body held in place.
pub const HELD: &str = "motion = { x = \"fixed\", y = \"fixed\", rotation = \"fixed\" }\n";

/// A 0.2 × 0.1 m block named `block`, of density 500 kg/m³, held in place at `position` \[m\].
pub fn held_block(position: [f64; 2]) -> String {
    body(
        "block",
        "rectangle = { width = 0.2, height = 0.1 }",
        position,
    ) + "density = 500.0\n"
        + HELD
}

/// A 3D case: a body `ball` of `shape` (a shape key of `[[body]]` and its table), density 1000
/// kg/m³, held with its reference point at mid-depth of 0.2 m of still water in a closed
/// 0.24 × 0.24 × 0.26 m tank at dx = 1 cm; 0.1 s of settling, then 0.1 s.
pub fn held_3d(shape: &str) -> String {
    format!(
        r#"version = 1
name = "held-sphere"
[domain]
min = [0.0, 0.0, 0.0]
max = [0.24, 0.24, 0.26]
[resolution]
dx = 0.01
[run]
end_time = 0.1
output_interval = 0.1
settle_time = 0.1
[[fluid]]
name = "water"
eos = "tait"
rho0 = 1000.0
sound_speed = 20.0
[[region]]
fluid = "water"
box = {{ min = [0.0, 0.0, 0.0], max = [0.24, 0.24, 0.2] }}
[[wall]]
box = {{ min = [0.0, 0.0, 0.0], max = [0.24, 0.24, 0.26] }}
[[body]]
name = "ball"
{shape}
position = [0.12, 0.12, 0.1]
density = 1000.0
motion = {{ x = "fixed", y = "fixed", z = "fixed", rotation = "fixed" }}
"#
    )
}

/// An axis-aligned box from `lo` to `hi`, outward.
pub fn cuboid(lo: DVec3, hi: DVec3) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let v: Vec<DVec3> = (0..8)
        .map(|i| {
            DVec3::new(
                if i & 1 == 0 { lo.x } else { hi.x },
                if i & 2 == 0 { lo.y } else { hi.y },
                if i & 4 == 0 { lo.z } else { hi.z },
            )
        })
        .collect();
    let quads = [
        [0, 2, 3, 1],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 4, 6, 2],
        [1, 3, 7, 5],
    ];
    let t = quads
        .iter()
        .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
        .collect();
    (v, t)
}

/// A sphere of radius `r` at `centre`: an icosahedron subdivided `levels` times, projected.
pub fn icosphere(centre: DVec3, r: f64, levels: usize) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let g = (1.0 + 5f64.sqrt()) / 2.0;
    let mut v: Vec<DVec3> = [
        (-1.0, g, 0.0),
        (1.0, g, 0.0),
        (-1.0, -g, 0.0),
        (1.0, -g, 0.0),
        (0.0, -1.0, g),
        (0.0, 1.0, g),
        (0.0, -1.0, -g),
        (0.0, 1.0, -g),
        (g, 0.0, -1.0),
        (g, 0.0, 1.0),
        (-g, 0.0, -1.0),
        (-g, 0.0, 1.0),
    ]
    .iter()
    .map(|&(x, y, z)| DVec3::new(x, y, z).normalize())
    .collect();
    let mut t: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..levels {
        let mut mid: HashMap<(u32, u32), u32> = HashMap::new();
        let mut half = |a: u32, b: u32, v: &mut Vec<DVec3>| {
            *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                v.push(((v[a as usize] + v[b as usize]) / 2.0).normalize());
                (v.len() - 1) as u32
            })
        };
        let mut next = Vec::new();
        for [a, b, c] in t {
            let (ab, bc, ca) = (half(a, b, &mut v), half(b, c, &mut v), half(c, a, &mut v));
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        t = next;
    }
    (v.into_iter().map(|p| centre + r * p).collect(), t)
}
