//! Case-file text for tests and benches: the tables most small cases share, written once. Numbers
//! are written with `{:?}` (always with a decimal point or an exponent), so they read back exactly.
//! Each piece ends with a newline and leaves its table open, so that more keys can follow it.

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
