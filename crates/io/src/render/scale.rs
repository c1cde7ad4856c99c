//! Field scaling: a field's colour range, map and display unit, the value a particle shows,
//! the quantiles that set a range, and the round ticks of a colour bar.

use super::Field;
use crate::colour::{ColourMap, Rgb};
use crate::snapshot_read::{Kind, Snapshot};

/// A field's colours: its range, map and display unit.
#[derive(Clone, Debug, PartialEq)]
pub struct FieldScale {
    /// Low end of the range, SI units.
    pub lo: f64,
    /// High end of the range, SI units.
    pub hi: f64,
    /// The colour map.
    pub map: ColourMap,
    /// Display value = SI value × `factor` (e.g. 1e-3 for kPa).
    pub factor: f64,
    /// The quantity (e.g. "gauge pressure", "density of water").
    pub quantity: String,
    /// The display unit (e.g. "kPa").
    pub unit: &'static str,
    lut: Vec<Rgb>,
}

impl FieldScale {
    pub(super) fn new(field: Field, lo: f64, hi: f64, density_fluid: &str) -> Self {
        let (mut lo, mut hi) = (lo, hi);
        if !(lo.is_finite() && hi.is_finite()) {
            (lo, hi) = (0.0, 1.0);
        }
        let (map, quantity) = match field {
            Field::Pressure => {
                let m = lo.abs().max(hi.abs()).max(1e-3);
                (lo, hi) = (-m, m);
                (ColourMap::CoolWarm, "gauge pressure".to_string())
            }
            Field::Speed => {
                (lo, hi) = (0.0, hi.max(1e-6));
                (ColourMap::Viridis, "speed".to_string())
            }
            Field::Density | Field::Fluid => {
                if hi - lo < 1e-9 * hi.abs().max(1e-9) {
                    let d = (1e-3 * hi.abs()).max(1e-9);
                    (lo, hi) = (lo - d, hi + d);
                }
                (ColourMap::Viridis, format!("density of {density_fluid}"))
            }
        };
        let big = lo.abs().max(hi.abs());
        let (factor, unit) = match field {
            Field::Pressure if big >= 1e7 => (1e-6, "MPa"),
            Field::Pressure if big >= 1e4 => (1e-3, "kPa"),
            Field::Pressure => (1.0, "Pa"),
            Field::Speed => (1.0, "m/s"),
            Field::Density | Field::Fluid => (1.0, "kg/m³"),
        };
        Self {
            lo,
            hi,
            map,
            factor,
            quantity,
            unit,
            lut: map.samples(256),
        }
    }

    /// The colour of value `v` (SI units).
    #[inline]
    pub fn colour(&self, v: f64) -> Rgb {
        let t = (v - self.lo) / (self.hi - self.lo);
        let i = if t.is_nan() {
            0
        } else {
            (t * 255.0).round().clamp(0.0, 255.0) as usize
        };
        self.lut[i]
    }
}

/// The value of `field` at particle `i`, `None` where the particle keeps its fluid colour.
#[inline]
pub(super) fn field_value(
    field: Field,
    density_fluid: Option<usize>,
    snap: &Snapshot,
    i: usize,
) -> Option<f64> {
    if snap.kind[i] != Kind::Fluid {
        return None;
    }
    let v = match field {
        Field::Fluid => return None,
        Field::Pressure => snap.p[i],
        Field::Speed => snap.speed(i),
        Field::Density => {
            if density_fluid != Some(snap.fluid[i].max(0) as usize) {
                return None;
            }
            snap.rho[i]
        }
    };
    v.is_finite().then_some(v)
}

/// The `lo` and `hi` quantiles of `values` (reordered), `None` when empty.
pub(super) fn quantiles(values: &mut [f64], lo: f64, hi: f64) -> Option<(f64, f64)> {
    if values.is_empty() {
        return None;
    }
    let n = values.len();
    let at = |q: f64| ((q * (n - 1) as f64).round() as usize).min(n - 1);
    let (i, j) = (at(lo), at(hi));
    let a = *values.select_nth_unstable_by(i, f64::total_cmp).1;
    let b = *values.select_nth_unstable_by(j, f64::total_cmp).1;
    Some((a, b))
}

/// Round tick values within \[`lo`, `hi`\], at most about `n` of them.
pub(super) fn nice_ticks(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    if hi <= lo || !lo.is_finite() || !hi.is_finite() {
        return vec![lo];
    }
    let raw = (hi - lo) / n.max(1) as f64;
    let e = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * e)
        .find(|&s| s >= raw * (1.0 - 1e-9))
        .unwrap_or(10.0 * e);
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    (first..=last)
        .map(|k| {
            let v = k as f64 * step;
            if v.abs() < 1e-12 * step { 0.0 } else { v }
        })
        .collect()
}

/// Decimals that tell the ticks apart.
pub(super) fn tick_decimals(ticks: &[f64]) -> usize {
    if ticks.len() < 2 {
        return 2;
    }
    let step = (ticks[1] - ticks[0]).abs();
    ((-step.log10() + 1e-9).ceil().max(0.0) as usize).min(9)
}
