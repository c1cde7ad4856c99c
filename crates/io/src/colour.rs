//! The colours of pictures and plots, in one place: the background, the fluids (water blue, air a
//! light blue-grey that stays visible on the white background), walls (dark grey), bodies (one
//! warm colour each), the two colour maps of field pictures and the line colours of plots.
//!
//! Colour maps are piecewise linear through nine samples: `viridis` (van der Walt & Smith,
//! matplotlib), perceptually uniform, for speed and density; `coolwarm` (Moreland 2009), diverging
//! about a neutral grey, for gauge pressure with 0 at its centre.

/// An 8-bit sRGB colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    /// The colour `t` of the way from `self` to `other` (`t` in \[0, 1\]).
    pub fn lerp(self, other: Rgb, t: f64) -> Rgb {
        let t = t.clamp(0.0, 1.0);
        let mix = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * t).round() as u8;
        Rgb(
            mix(self.0, other.0),
            mix(self.1, other.1),
            mix(self.2, other.2),
        )
    }

    /// As plotters' colour.
    pub fn to_plotters(self) -> plotters::style::RGBColor {
        plotters::style::RGBColor(self.0, self.1, self.2)
    }
}

/// The background of pictures and plots: white.
pub const BACKGROUND: Rgb = Rgb(255, 255, 255);
/// Text, axes and the scale bar.
pub const INK: Rgb = Rgb(25, 25, 25);
/// Water particles.
pub const WATER: Rgb = Rgb(30, 100, 200);
/// Air particles: light, but visible on [`BACKGROUND`].
pub const AIR: Rgb = Rgb(200, 211, 224);
/// Wall (boundary) particles.
pub const WALL: Rgb = Rgb(70, 70, 70);
/// Body particles, by body index (cycled).
pub const BODIES: [Rgb; 4] = [
    Rgb(214, 96, 24),
    Rgb(170, 40, 120),
    Rgb(40, 140, 60),
    Rgb(150, 110, 30),
];
/// Fluids that are neither water nor air, by fluid index (cycled).
pub const OTHER_FLUIDS: [Rgb; 4] = [
    Rgb(0, 150, 150),
    Rgb(120, 80, 180),
    Rgb(200, 160, 0),
    Rgb(120, 160, 60),
];
/// Line colours of plots, in order (Tableau 10).
pub const LINES: [Rgb; 8] = [
    Rgb(31, 119, 180),
    Rgb(255, 127, 14),
    Rgb(44, 160, 44),
    Rgb(214, 39, 40),
    Rgb(148, 103, 189),
    Rgb(140, 86, 75),
    Rgb(227, 119, 194),
    Rgb(127, 127, 127),
];

/// The colour of body `index`.
pub fn body_colour(index: i32) -> Rgb {
    BODIES[index.max(0) as usize % BODIES.len()]
}

/// The colour of fluid `index` named `name` with reference density `rho0` [kg/m³] (NaN when
/// unknown): water blue and air light by name; otherwise a liquid (`rho0` ≥ 100) blue and a gas
/// light, and without a density one of [`OTHER_FLUIDS`].
pub fn fluid_colour(index: usize, name: &str, rho0: f64) -> Rgb {
    let lower = name.to_ascii_lowercase();
    if lower.contains("water") {
        WATER
    } else if lower.contains("air") {
        AIR
    } else if rho0 >= 100.0 {
        OTHER_FLUIDS[index % OTHER_FLUIDS.len()]
    } else if rho0 > 0.0 {
        AIR.lerp(OTHER_FLUIDS[index % OTHER_FLUIDS.len()], 0.3)
    } else {
        OTHER_FLUIDS[index % OTHER_FLUIDS.len()]
    }
}

/// A colour map: `t` in \[0, 1\] to a colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColourMap {
    /// Sequential, dark violet to yellow.
    Viridis,
    /// Diverging, blue through grey to red.
    CoolWarm,
}

const VIRIDIS: [Rgb; 9] = [
    Rgb(68, 1, 84),
    Rgb(71, 44, 122),
    Rgb(59, 81, 139),
    Rgb(44, 113, 142),
    Rgb(33, 144, 141),
    Rgb(39, 173, 129),
    Rgb(92, 200, 99),
    Rgb(170, 220, 50),
    Rgb(253, 231, 37),
];

const COOLWARM: [Rgb; 9] = [
    Rgb(59, 76, 192),
    Rgb(98, 130, 234),
    Rgb(141, 176, 254),
    Rgb(184, 208, 249),
    Rgb(221, 221, 221),
    Rgb(245, 196, 173),
    Rgb(244, 154, 123),
    Rgb(222, 96, 77),
    Rgb(180, 4, 38),
];

impl ColourMap {
    /// The colour at `t` (clamped to \[0, 1\]; NaN gives the low end).
    pub fn at(self, t: f64) -> Rgb {
        let samples = match self {
            ColourMap::Viridis => &VIRIDIS,
            ColourMap::CoolWarm => &COOLWARM,
        };
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
        let s = t * (samples.len() - 1) as f64;
        let i = (s.floor() as usize).min(samples.len() - 2);
        samples[i].lerp(samples[i + 1], s - i as f64)
    }

    /// `n` colours evenly spread over the map.
    pub fn samples(self, n: usize) -> Vec<Rgb> {
        (0..n)
            .map(|i| self.at(i as f64 / (n.max(2) - 1) as f64))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn maps_and_fluids() {
        assert_eq!(ColourMap::Viridis.at(0.0), VIRIDIS[0]);
        assert_eq!(ColourMap::Viridis.at(1.0), VIRIDIS[8]);
        assert_eq!(ColourMap::CoolWarm.at(0.5), Rgb(221, 221, 221));
        assert_eq!(ColourMap::CoolWarm.at(f64::NAN), COOLWARM[0]);
        assert_eq!(ColourMap::Viridis.at(2.0), VIRIDIS[8]);
        assert_eq!(fluid_colour(0, "water", 1000.0), WATER);
        assert_eq!(fluid_colour(1, "Air", 1.2), AIR);
        assert_ne!(fluid_colour(2, "oil", 900.0), WATER);
        assert_ne!(AIR, BACKGROUND);
    }
}
