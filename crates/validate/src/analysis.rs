//! Small numeric tools for sampled series, measured or computed: what `airwater validate` needs to turn
//! a run's output into numbers to compare with [`crate::theory`].
//!
//! - [`fit_polynomial`]: least-squares polynomial of degree ≤ 2, e.g. `y = y0 + v0 t + a t²/2` over a
//!   window to get a bubble's initial acceleration. Solved by the normal equations in a centred and
//!   scaled variable `u = (t − t̄)/s`, which keeps them well conditioned, then expanded in powers of t.
//! - [`interpolate`]: linear interpolation of a series at a time.
//! - [`oscillation`]: the period of an oscillating series as the mean interval between successive upward
//!   crossings of its time-mean (crossing times by linear interpolation, an optional hysteresis band
//!   against noise), and the amplitude (half the peak-to-peak) of each full cycle, hence its decay.
//! - [`fit_circle`]: the algebraic circle fit of Kåsa (1976), least squares on
//!   `x² + y² + D x + E y + F = 0`, for the radius of curvature of a bubble's nose.
//! - [`clusters`]: the connected groups of a point set, two points joined when closer than a link
//!   length (union–find over a hash of cells one link wide), e.g. a bubble's main body apart from
//!   the air it left behind.
//! - [`derivative`]: the derivative of a sampled series by the three-point Lagrange formula, centred in
//!   the interior and one-sided at the ends, second order on any grid.
//! - [`running_mean`] and [`force_noise`]: a centred moving average, and the rms of a load about its
//!   2 ms mean over 2–14 ms after contact over the peak of that mean (how much a load rings).
//!
//! These are kept apart from [`crate::theory`] because they know nothing of the physics: they work on
//! any series, the theory's as well as the solver's.

use airwater_core::math::{Real, Vec2};

/// A least-squares polynomial `y = c0 + c1 t + c2 t²` (degree ≤ 2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PolyFit {
    /// Coefficients in powers of t about t = 0 [y, y/s, y/s²]; those above the degree are 0.
    pub coeffs: [Real; 3],
    /// Degree of the fit (0, 1 or 2).
    pub degree: usize,
    /// Root-mean-square residual [y's unit].
    pub rms_residual: Real,
    /// Number of samples fitted.
    pub samples: usize,
}

impl PolyFit {
    /// The fitted value \[y\] at time `t` \[s\].
    pub fn eval(&self, t: Real) -> Real {
        let [c0, c1, c2] = self.coeffs;
        c0 + t * (c1 + t * c2)
    }

    /// The fitted slope `dy/dt` [y/s] at time `t` \[s\].
    pub fn slope(&self, t: Real) -> Real {
        self.coeffs[1] + 2.0 * self.coeffs[2] * t
    }

    /// The fitted second derivative `2 c2` [y/s²]: `a` in `y = y0 + v0 t + a t²/2`.
    pub fn acceleration(&self) -> Real {
        2.0 * self.coeffs[2]
    }
}

/// Solves the n×n system (n ≤ 3) `a x = b` by Gaussian elimination with partial pivoting; `None` when it
/// is singular to round-off.
fn solve_small(mut a: [[Real; 3]; 3], mut b: [Real; 3], n: usize) -> Option<[Real; 3]> {
    let scale = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .map(|(i, j)| a[i][j].abs())
        .fold(0.0, Real::max);
    if scale == 0.0 || !scale.is_finite() {
        return None;
    }
    for col in 0..n {
        let pivot = (col..n).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))?;
        if a[pivot][col].abs() <= 1e-12 * scale {
            return None;
        }
        a.swap(col, pivot);
        b.swap(col, pivot);
        for row in col + 1..n {
            let f = a[row][col] / a[col][col];
            for k in col..n {
                a[row][k] -= f * a[col][k];
            }
            b[row] -= f * b[col];
        }
    }
    let mut x = [0.0; 3];
    for row in (0..n).rev() {
        let s: Real = (row + 1..n).map(|k| a[row][k] * x[k]).sum();
        x[row] = (b[row] - s) / a[row][row];
    }
    Some(x)
}

/// The least-squares polynomial of degree `degree` (≤ 2) through the samples `(t[i], y[i])` [s, any];
/// `None` when there are fewer distinct times than coefficients, the degree exceeds 2, or the lengths
/// differ.
pub fn fit_polynomial(t: &[Real], y: &[Real], degree: usize) -> Option<PolyFit> {
    let n = degree + 1;
    if degree > 2 || t.len() != y.len() || t.len() < n {
        return None;
    }
    let count = t.len() as Real;
    let t_mean = t.iter().sum::<Real>() / count;
    let s = t.iter().map(|&ti| (ti - t_mean).abs()).fold(0.0, Real::max);
    let s = if s > 0.0 { s } else { 1.0 };
    // Normal equations for y ≈ Σ b_k u^k, u = (t − t̄)/s.
    let mut a = [[0.0; 3]; 3];
    let mut rhs = [0.0; 3];
    for (&ti, &yi) in t.iter().zip(y) {
        let u = (ti - t_mean) / s;
        let powers = [1.0, u, u * u];
        for i in 0..n {
            for j in 0..n {
                a[i][j] += powers[i] * powers[j];
            }
            rhs[i] += powers[i] * yi;
        }
    }
    let b = solve_small(a, rhs, n)?;
    // Σ b_k ((t − t̄)/s)^k expanded in powers of t.
    let (b0, b1, b2) = (b[0], b[1] / s, b[2] / (s * s));
    let coeffs = [
        b0 - b1 * t_mean + b2 * t_mean * t_mean,
        b1 - 2.0 * b2 * t_mean,
        b2,
    ];
    let mut fit = PolyFit {
        coeffs,
        degree,
        rms_residual: 0.0,
        samples: t.len(),
    };
    let ss: Real = t
        .iter()
        .zip(y)
        .map(|(&ti, &yi)| {
            let u = (ti - t_mean) / s;
            (yi - (b[0] + u * (b[1] + u * b[2]))).powi(2)
        })
        .sum();
    fit.rms_residual = (ss / count).sqrt();
    Some(fit)
}

/// [`fit_polynomial`] over the samples with `t_start ≤ t ≤ t_end` \[s\].
pub fn fit_polynomial_in_window(
    t: &[Real],
    y: &[Real],
    t_start: Real,
    t_end: Real,
    degree: usize,
) -> Option<PolyFit> {
    let (tw, yw) = window(t, y, t_start, t_end);
    fit_polynomial(&tw, &yw, degree)
}

/// The samples `(t, y)` with `t_start ≤ t ≤ t_end` \[s\].
pub fn window(t: &[Real], y: &[Real], t_start: Real, t_end: Real) -> (Vec<Real>, Vec<Real>) {
    t.iter()
        .zip(y)
        .filter(|&(&ti, _)| (t_start..=t_end).contains(&ti))
        .map(|(&ti, &yi)| (ti, yi))
        .unzip()
}

/// The series `(t, y)` (t ascending) linearly interpolated at `at` \[s\]; `None` outside `[t[0], t[n−1]]`.
pub fn interpolate(t: &[Real], y: &[Real], at: Real) -> Option<Real> {
    let n = t.len().min(y.len());
    if n == 0 || !(t[0]..=t[n - 1]).contains(&at) {
        return None;
    }
    // First index with t > at; the bracket is [i − 1, i].
    let i = t[..n].partition_point(|&ti| ti <= at);
    if i >= n {
        return Some(y[n - 1]);
    }
    let (t0, t1) = (t[i - 1], t[i]);
    let w = (at - t0) / (t1 - t0);
    Some(y[i - 1] + w * (y[i] - y[i - 1]))
}

/// The time average `(1/(t_n − t_0)) ∫ y dt` \[y\] of a series by the trapezoidal rule; the plain mean for
/// a single sample, `None` for none.
pub fn time_mean(t: &[Real], y: &[Real]) -> Option<Real> {
    let n = t.len().min(y.len());
    match n {
        0 => None,
        1 => Some(y[0]),
        _ => {
            let span = t[n - 1] - t[0];
            if span <= 0.0 {
                return Some(y[..n].iter().sum::<Real>() / n as Real);
            }
            let integral: Real = (1..n)
                .map(|i| 0.5 * (y[i] + y[i - 1]) * (t[i] - t[i - 1]))
                .sum();
            Some(integral / span)
        }
    }
}

/// The times \[s\] at which `y` crosses `level` upward, linearly interpolated between the two samples
/// that straddle it. With `hysteresis` > 0 a crossing counts only once `y` has been below
/// `level − hysteresis` since the last one, so noise about the level does not add crossings.
pub fn upward_crossings(t: &[Real], y: &[Real], level: Real, hysteresis: Real) -> Vec<Real> {
    let n = t.len().min(y.len());
    let mut out = Vec::new();
    let mut armed = false;
    for i in 0..n {
        if y[i] < level - hysteresis.max(0.0) {
            armed = true;
        }
        if i > 0 && armed && y[i - 1] < level && y[i] >= level {
            let w = (level - y[i - 1]) / (y[i] - y[i - 1]);
            out.push(t[i - 1] + w * (t[i] - t[i - 1]));
            armed = false;
        }
    }
    out
}

/// The extreme value near sample `i` \[y\], refined by the parabola through samples `i − 1, i, i + 1`.
fn refined_extremum(t: &[Real], y: &[Real], i: usize) -> Real {
    if i == 0 || i + 1 >= t.len().min(y.len()) {
        return y[i];
    }
    match fit_polynomial(&t[i - 1..=i + 1], &y[i - 1..=i + 1], 2) {
        Some(p) if p.coeffs[2] != 0.0 => {
            let t_ext = -p.coeffs[1] / (2.0 * p.coeffs[2]);
            if (t[i - 1]..=t[i + 1]).contains(&t_ext) {
                p.eval(t_ext)
            } else {
                y[i]
            }
        }
        _ => y[i],
    }
}

/// An oscillating series, measured cycle by cycle between upward crossings of a level.
#[derive(Clone, Debug, PartialEq)]
pub struct Oscillation {
    /// The level the crossings are taken at (the time mean for [`oscillation`]) \[y\].
    pub level: Real,
    /// Upward crossing times \[s\].
    pub crossings: Vec<Real>,
    /// Mean interval between successive crossings \[s\].
    pub period: Real,
    /// Half the peak-to-peak of each full cycle, between successive crossings \[y\].
    pub amplitudes: Vec<Real>,
}

impl Oscillation {
    /// The number of full cycles measured.
    pub fn cycles(&self) -> usize {
        self.amplitudes.len()
    }

    /// The amplitude after `n` cycles relative to the first, `A_n/A_0` [-]; `None` without `n + 1` cycles.
    pub fn decay_ratio(&self, n: usize) -> Option<Real> {
        Some(self.amplitudes.get(n)? / self.amplitudes.first()?)
    }

    /// The mean logarithmic decrement per cycle `ln(A_0/A_last)/(cycles − 1)` [-]; `None` with fewer than
    /// two cycles.
    pub fn log_decrement(&self) -> Option<Real> {
        let n = self.amplitudes.len();
        if n < 2 {
            return None;
        }
        Some((self.amplitudes[0] / self.amplitudes[n - 1]).ln() / (n - 1) as Real)
    }
}

/// The oscillation of `y(t)` about `level` \[y\]: crossings, period and amplitudes (see
/// [`upward_crossings`] for `hysteresis`); `None` with fewer than two upward crossings.
pub fn oscillation_about(
    t: &[Real],
    y: &[Real],
    level: Real,
    hysteresis: Real,
) -> Option<Oscillation> {
    let crossings = upward_crossings(t, y, level, hysteresis);
    if crossings.len() < 2 {
        return None;
    }
    let period = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as Real;
    let n = t.len().min(y.len());
    let amplitudes = crossings
        .windows(2)
        .filter_map(|c| {
            let first = t[..n].partition_point(|&ti| ti < c[0]);
            let last = t[..n].partition_point(|&ti| ti <= c[1]);
            let cycle = first..last;
            let i_max = cycle.clone().max_by(|&i, &j| y[i].total_cmp(&y[j]))?;
            let i_min = cycle.min_by(|&i, &j| y[i].total_cmp(&y[j]))?;
            Some(0.5 * (refined_extremum(t, y, i_max) - refined_extremum(t, y, i_min)))
        })
        .collect();
    Some(Oscillation {
        level,
        crossings,
        period,
        amplitudes,
    })
}

/// The oscillation of `y(t)` about its time mean (see [`oscillation_about`]).
pub fn oscillation(t: &[Real], y: &[Real], hysteresis: Real) -> Option<Oscillation> {
    oscillation_about(t, y, time_mean(t, y)?, hysteresis)
}

/// The mean period \[s\] of `y(t)` from its upward crossings of the time mean; `None` with fewer than two.
pub fn mean_period(t: &[Real], y: &[Real]) -> Option<Real> {
    oscillation(t, y, 0.0).map(|o| o.period)
}

/// The amplitude after `n_periods` cycles relative to the first, `A_n/A_0` [-], about the time mean.
pub fn amplitude_decay(t: &[Real], y: &[Real], n_periods: usize) -> Option<Real> {
    oscillation(t, y, 0.0)?.decay_ratio(n_periods)
}

/// A circle fitted to points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Circle {
    /// Centre \[m\].
    pub center: Vec2,
    /// Radius \[m\].
    pub radius: Real,
    /// Root-mean-square distance of the points from the circle \[m\].
    pub rms_residual: Real,
}

/// The algebraic (Kåsa 1976) least-squares circle through `points` \[m\]; `None` with fewer than three
/// points or when they are collinear.
pub fn fit_circle(points: &[Vec2]) -> Option<Circle> {
    if points.len() < 3 {
        return None;
    }
    let n = points.len() as Real;
    let centroid = points.iter().copied().sum::<Vec2>() / n;
    // Centre and scale the points so that the normal equations are well conditioned.
    let scale = (points
        .iter()
        .map(|&p| (p - centroid).length_squared())
        .sum::<Real>()
        / n)
        .sqrt();
    if scale == 0.0 {
        return None;
    }
    // Least squares on z + D x + E y + F = 0, z = x² + y².
    let mut a = [[0.0; 3]; 3];
    let mut rhs = [0.0; 3];
    for &p in points {
        let q = (p - centroid) / scale;
        let row = [q.x, q.y, 1.0];
        let z = q.length_squared();
        for i in 0..3 {
            for j in 0..3 {
                a[i][j] += row[i] * row[j];
            }
            rhs[i] -= row[i] * z;
        }
    }
    let [d, e, f] = solve_small(a, rhs, 3)?;
    let r2 = 0.25 * (d * d + e * e) - f;
    if r2.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        return None;
    }
    let center = centroid + scale * Vec2::new(-0.5 * d, -0.5 * e);
    let radius = scale * r2.sqrt();
    let rms_residual = (points
        .iter()
        .map(|&p| ((p - center).length() - radius).powi(2))
        .sum::<Real>()
        / n)
        .sqrt();
    Some(Circle {
        center,
        radius,
        rms_residual,
    })
}

/// `dy/dt` [y/s] at every sample of `(t, y)` (t strictly ascending), from the parabola through each
/// sample and its two neighbours (through the first or last three at the ends): second order on any
/// grid, exact for quadratics. Two samples give their slope; fewer give zeros.
pub fn derivative(t: &[Real], y: &[Real]) -> Vec<Real> {
    let n = t.len().min(y.len());
    match n {
        0 | 1 => vec![0.0; n],
        2 => vec![(y[1] - y[0]) / (t[1] - t[0]); 2],
        _ => (0..n)
            .map(|i| {
                let j = i.clamp(1, n - 2) - 1;
                lagrange3_derivative([t[j], t[j + 1], t[j + 2]], [y[j], y[j + 1], y[j + 2]], t[i])
            })
            .collect(),
    }
}

/// The derivative at `x` of the parabola through three points.
fn lagrange3_derivative(xs: [Real; 3], ys: [Real; 3], x: Real) -> Real {
    // L_j'(x) = Σ_{m≠j} Π_{l≠j,m} (x − x_l) / Π_{l≠j} (x_j − x_l); with three nodes the inner product has
    // a single factor.
    (0..3)
        .map(|j| {
            let others = [(j + 1) % 3, (j + 2) % 3];
            let denom: Real = others.iter().map(|&l| xs[j] - xs[l]).product();
            let numer = (x - xs[others[1]]) + (x - xs[others[0]]);
            ys[j] * numer / denom
        })
        .sum()
}

/// The centred running mean of `y`: at each sample, the plain mean of the samples with
/// `|t_j − t_i| ≤ half` \[s\] (both edges included; near the ends of the series the window is cut
/// short and holds fewer samples).
pub fn running_mean(t: &[Real], y: &[Real], half: Real) -> Vec<Real> {
    (0..t.len())
        .map(|i| {
            let (mut s, mut n) = (0.0, 0.0);
            for j in 0..t.len() {
                if (t[j] - t[i]).abs() <= half {
                    s += y[j];
                    n += 1.0;
                }
            }
            s / n
        })
        .collect()
}

/// How much a load rings: see [`force_noise`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Noise {
    /// The rms of `F − F̄` over the window \[F\].
    pub rms: Real,
    /// The peak of `F̄` over the window \[F\].
    pub peak: Real,
    /// Samples in the window.
    pub samples: usize,
}

impl Noise {
    /// `rms / peak`.
    pub fn ratio(&self) -> Real {
        self.rms / self.peak
    }
}

/// The width of the mean [`force_noise`] takes the noise about \[s\].
pub const NOISE_MEAN_WIDTH: Real = 2e-3;
/// The window of [`force_noise`], in time after contact \[s\].
pub const NOISE_WINDOW: (Real, Real) = (2e-3, 14e-3);

/// The noise of a load `f` sampled at `t` \[s\] after a contact at `t0` \[s\]: the rms of `F − F̄`,
/// `F̄` the centred [`running_mean`] over [`NOISE_MEAN_WIDTH`] (±1 ms), over the samples with
/// `2 ms ≤ t − t0 ≤ 14 ms` ([`NOISE_WINDOW`]), and the peak of `F̄` there. `None` when no sample
/// lies in the window or the peak is not positive.
pub fn force_noise(t: &[Real], f: &[Real], t0: Real) -> Option<Noise> {
    let n = t.len().min(f.len());
    let (t, f) = (&t[..n], &f[..n]);
    let mean = running_mean(t, f, 0.5 * NOISE_MEAN_WIDTH);
    let inside: Vec<usize> = (0..n)
        .filter(|&i| (NOISE_WINDOW.0..=NOISE_WINDOW.1).contains(&(t[i] - t0)))
        .collect();
    let peak = inside
        .iter()
        .map(|&i| mean[i])
        .fold(Real::NEG_INFINITY, Real::max);
    if inside.is_empty() || peak <= 0.0 {
        return None;
    }
    let square: Real = inside.iter().map(|&i| (f[i] - mean[i]).powi(2)).sum();
    Some(Noise {
        rms: (square / inside.len() as Real).sqrt(),
        peak,
        samples: inside.len(),
    })
}

/// The connected groups of `points` (2D or 3D): two points belong together when closer than `link` \[m\]
/// (directly or through others). Returns a group label per point, labels numbered from 0 in order
/// of decreasing group size (ties by first point), so label 0 is the largest group.
pub fn clusters<V: airwater_core::Vector>(points: &[V], link: Real) -> Vec<usize> {
    let n = points.len();
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    // Cells one link wide; the unused axes of a 2D point stay 0.
    let cell = |p: V| -> [i64; 3] {
        std::array::from_fn(|k| {
            if k < V::DIM {
                (p.axis(k) / link).floor() as i64
            } else {
                0
            }
        })
    };
    let mut cells: std::collections::HashMap<[i64; 3], Vec<usize>> = Default::default();
    for (i, &p) in points.iter().enumerate() {
        cells.entry(cell(p)).or_default().push(i);
    }
    let link2 = link * link;
    let reach = |k: usize| if k < V::DIM { -1..=1 } else { 0..=0 };
    for (i, &p) in points.iter().enumerate() {
        let c = cell(p);
        for dx in reach(0) {
            for dy in reach(1) {
                for dz in reach(2) {
                    let key = [c[0] + dx, c[1] + dy, c[2] + dz];
                    for &j in cells.get(&key).map_or(&[][..], |v| v) {
                        if j < i && (points[j] - p).length_squared() < link2 {
                            let (a, b) = (root(&mut parent, i), root(&mut parent, j));
                            parent[a.max(b)] = a.min(b);
                        }
                    }
                }
            }
        }
    }
    let roots: Vec<usize> = (0..n).map(|i| root(&mut parent, i)).collect();
    let mut size = vec![0usize; n];
    for &r in &roots {
        size[r] += 1;
    }
    let mut order: Vec<usize> = (0..n).filter(|&i| roots[i] == i).collect();
    order.sort_by_key(|&r| (std::cmp::Reverse(size[r]), r));
    let mut label = vec![0usize; n];
    for (k, &r) in order.iter().enumerate() {
        label[r] = k;
    }
    roots.iter().map(|&r| label[r]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn parabola_fit_recovers_a_free_fall() {
        // y = 0.3 + 0.1 t + 9.786/2 t² sampled over 0.02–0.12 s: a = 9.786 m/s², exactly, no residual.
        let t: Vec<Real> = (0..=100).map(|i| 0.001 * i as Real + 0.02).collect();
        let y: Vec<Real> = t.iter().map(|&t| 0.3 + 0.1 * t + 4.893 * t * t).collect();
        let fit = fit_polynomial(&t, &y, 2).unwrap();
        assert!((fit.acceleration() - 9.786).abs() < 1e-9, "{fit:?}");
        assert!((fit.coeffs[0] - 0.3).abs() < 1e-12 && (fit.coeffs[1] - 0.1).abs() < 1e-10);
        assert!(fit.rms_residual < 1e-13);
        assert!((fit.eval(0.5) - (0.3 + 0.05 + 4.893 * 0.25)).abs() < 1e-9);
        assert!((fit.slope(0.5) - (0.1 + 9.786 * 0.5)).abs() < 1e-9);
        // Only the window 0.05–0.07 s: 21 samples.
        let w = fit_polynomial_in_window(&t, &y, 0.05, 0.07 + 1e-12, 2).unwrap();
        assert_eq!(w.samples, 21);
        assert!((w.acceleration() - 9.786).abs() < 1e-6);
    }

    #[test]
    fn line_fit_of_symmetric_noise() {
        // y = 2 t + 1 plus ±0.1 alternating on t = 0, 1, 2, 3: the alternation (+,−,+,−) has mean 0 and
        // correlates with t as Σ t·e = 0.1(0 − 1 + 2 − 3) = −0.2; Σ(t − 1.5)² = 5, so the slope is
        // 2 − 0.2/5 = 1.96 and the intercept 1 + 0.04·1.5 = 1.06. Residual e.g. at t = 0: 0.1 − 0.06.
        let t = [0.0, 1.0, 2.0, 3.0];
        let y = [1.1, 2.9, 5.1, 6.9];
        let fit = fit_polynomial(&t, &y, 1).unwrap();
        assert!((fit.coeffs[1] - 1.96).abs() < 1e-12);
        assert!((fit.coeffs[0] - 1.06).abs() < 1e-12);
        assert_eq!(fit.coeffs[2], 0.0);
        // A constant fit is the mean, 4.0.
        assert!((fit_polynomial(&t, &y, 0).unwrap().coeffs[0] - 4.0).abs() < 1e-12);
        // Too few samples, a degree beyond 2, repeated times: no fit.
        assert!(fit_polynomial(&t[..2], &y[..2], 2).is_none());
        assert!(fit_polynomial(&t, &y, 3).is_none());
        assert!(fit_polynomial(&[1.0, 1.0, 1.0], &[1.0, 2.0, 3.0], 1).is_none());
    }

    #[test]
    fn linear_interpolation() {
        let t = [0.0, 1.0, 3.0];
        let y = [0.0, 10.0, 30.0 - 10.0];
        // At 2.0: halfway between 10 and 20.
        assert_eq!(interpolate(&t, &y, 2.0), Some(15.0));
        assert_eq!(interpolate(&t, &y, 0.25), Some(2.5));
        assert_eq!(interpolate(&t, &y, 0.0), Some(0.0));
        assert_eq!(interpolate(&t, &y, 3.0), Some(20.0));
        assert_eq!(interpolate(&t, &y, 3.5), None);
        assert_eq!(interpolate(&t, &y, -0.1), None);
        assert_eq!(interpolate(&[], &[], 0.0), None);
    }

    #[test]
    fn period_of_a_sampled_sine() {
        // y = 0.5 + 0.2 sin(2π t/T + 0.3), T = 0.117 s, 100 samples a period over 7.3 periods: the
        // period is T (the crossings of any level repeat every T; interpolation errors are O(dt²)
        // times the small curvature at the mean).
        let period = 0.117;
        let dt = period / 100.0;
        let t: Vec<Real> = (0..730).map(|i| i as Real * dt).collect();
        let y: Vec<Real> = t
            .iter()
            .map(|&t| 0.5 + 0.2 * (2.0 * PI * t / period + 0.3).sin())
            .collect();
        let osc = oscillation(&t, &y, 0.0).unwrap();
        assert!(
            (osc.period - period).abs() < 1e-6 * period,
            "{}",
            osc.period
        );
        assert_eq!(osc.crossings.len(), 7);
        assert!((mean_period(&t, &y).unwrap() - period).abs() < 1e-6 * period);
        // Each cycle's half peak-to-peak is 0.2 (parabolic refinement of the extremes).
        for a in &osc.amplitudes {
            assert!((a - 0.2).abs() < 1e-6, "{a}");
        }
        // The same with noise of ±0.01 and a hysteresis band of 0.05: still 7 crossings, period within
        // the timing error: at most 0.01/(0.2 · 2π/T) = 0.93 ms at each end, so 2 · 0.93/6 = 0.31 ms.
        let noisy: Vec<Real> = y
            .iter()
            .enumerate()
            .map(|(i, &y)| y + if i % 2 == 0 { 0.01 } else { -0.01 })
            .collect();
        assert!(upward_crossings(&t, &noisy, 0.5, 0.0).len() > 7);
        let osc = oscillation_about(&t, &noisy, 0.5, 0.05).unwrap();
        assert_eq!(osc.crossings.len(), 7);
        assert!((osc.period - period).abs() < 4e-4);
    }

    #[test]
    fn decay_of_a_damped_sine() {
        // y = e^(−λt) sin(ωt): the extremes repeat every T = 2π/ω, each e^(−λT) times the last, so
        // A_n/A_0 = e^(−λ n T); λ = 2, T = 0.1: A_3/A_0 = e^(−0.6) = 0.548812, decrement λT = 0.2.
        let (lambda, period) = (2.0, 0.1);
        let dt = period / 400.0;
        let t: Vec<Real> = (0..2400).map(|i| i as Real * dt + 0.013).collect();
        let y: Vec<Real> = t
            .iter()
            .map(|&t| (-lambda * t).exp() * (2.0 * PI * t / period).sin())
            .collect();
        let osc = oscillation_about(&t, &y, 0.0, 0.0).unwrap();
        assert!((osc.period - period).abs() < 1e-9);
        let ratio = osc.decay_ratio(3).unwrap();
        assert!((ratio - 0.548_812).abs() < 1e-5, "{ratio}");
        assert!((osc.log_decrement().unwrap() - 0.2).abs() < 1e-5);
        assert!((amplitude_decay(&t, &y, 3).unwrap() - 0.548_812).abs() < 1e-3);
        assert_eq!(osc.decay_ratio(osc.cycles()), None);
    }

    #[test]
    fn circle_through_an_arc() {
        // 25 points on 120° of the circle centre (1, 2), radius 0.3: exact.
        let c = Vec2::new(1.0, 2.0);
        let pts: Vec<Vec2> = (0..25)
            .map(|i| {
                let a = (30.0 + 5.0 * i as Real).to_radians();
                c + 0.3 * Vec2::new(a.cos(), a.sin())
            })
            .collect();
        let fit = fit_circle(&pts).unwrap();
        assert!((fit.radius - 0.3).abs() < 1e-12 && (fit.center - c).length() < 1e-12);
        assert!(fit.rms_residual < 1e-12);
        // Radial noise of ±0.1 mm (alternating): the radius within a fraction of it.
        let noisy: Vec<Vec2> = pts
            .iter()
            .enumerate()
            .map(|(i, &p)| p + (p - c).normalize() * if i % 2 == 0 { 1e-4 } else { -1e-4 })
            .collect();
        let fit = fit_circle(&noisy).unwrap();
        assert!((fit.radius - 0.3).abs() < 1e-4, "{fit:?}");
        assert!((fit.rms_residual - 1e-4).abs() < 2e-5);
        // Collinear points have no circle.
        let line: Vec<Vec2> = (0..5)
            .map(|i| Vec2::new(i as Real, 2.0 * i as Real))
            .collect();
        assert!(fit_circle(&line).is_none());
    }

    #[test]
    fn derivative_is_exact_for_quadratics() {
        // y = 3 − 2t + 5t² on an uneven grid: dy/dt = −2 + 10 t at every sample, ends included.
        let t = [0.0, 0.1, 0.25, 0.3, 0.7, 1.0];
        let y: Vec<Real> = t.iter().map(|&t| 3.0 - 2.0 * t + 5.0 * t * t).collect();
        for (ti, d) in t.iter().zip(derivative(&t, &y)) {
            assert!((d - (-2.0 + 10.0 * ti)).abs() < 1e-12, "t = {ti}: {d}");
        }
        // sin t on a uniform grid, h = 0.01: the centred error is h²/6 · |sin'''| ≤ 1.7e-5.
        let t: Vec<Real> = (0..200).map(|i| 0.01 * i as Real).collect();
        let y: Vec<Real> = t.iter().map(|t| t.sin()).collect();
        let d = derivative(&t, &y);
        for i in 1..199 {
            assert!((d[i] - t[i].cos()).abs() < 1.7e-5);
        }
        assert_eq!(derivative(&[0.0, 2.0], &[1.0, 5.0]), vec![2.0, 2.0]);
        assert!(derivative(&[], &[]).is_empty());
    }

    /// A ramp rising to 30 kN at 16 ms, sampled every 0.07 ms (no sample on a window edge), alone and
    /// with a sine of amplitude A = 600 N and period 0.5 ms: the ramp's 2 ms mean is the ramp (its
    /// noise ~0), and the noise is the sine's rms A/√2 over the peak of the mean. Its 2 ms window
    /// (29 samples, 1.96 ms) leaves a residual of the sine in the mean, the Dirichlet kernel
    /// `sin(29 x/2) / (29 sin(x/2))` = 1.5 % of A at `x = 2π·0.07/0.5`, and the sampled `sin²` averages
    /// ½ over the 171 samples of the window within 1 %: 3 % of the ratio covers both.
    #[test]
    fn force_noise_of_a_ramp_and_a_sine() {
        let t0 = 0.0025;
        let t: Vec<Real> = (0..400).map(|i| 0.07e-3 * i as Real).collect();
        let ramp: Vec<Real> = t.iter().map(|&t| 30e3 * (t - t0) / 16e-3).collect();
        let quiet = force_noise(&t, &ramp, t0).unwrap();
        let peak = 30e3 * (t[t.partition_point(|&t| t - t0 <= 14e-3) - 1] - t0) / 16e-3;
        assert!((quiet.peak / peak - 1.0).abs() < 1e-12, "{quiet:?}");
        assert!(quiet.ratio() < 1e-12, "{quiet:?}");
        let a = 600.0;
        let f: Vec<Real> = t
            .iter()
            .zip(&ramp)
            .map(|(&t, &r)| r + a * (2.0 * PI * t / 0.5e-3).sin())
            .collect();
        let noisy = force_noise(&t, &f, t0).unwrap();
        let expected = a / 2f64.sqrt() / peak;
        assert!(
            (noisy.ratio() / expected - 1.0).abs() < 0.03,
            "{noisy:?} against {expected}"
        );
        assert_eq!(noisy.samples, quiet.samples);
        assert!(force_noise(&t[..10], &f[..10], t0).is_none());
    }

    /// Two lattice patches 3 spacings apart and a lone point: three groups, the larger first;
    /// a chain joins whatever it links.
    #[test]
    fn clusters_by_link_length() {
        let mut pts = vec![];
        for i in 0..4 {
            for j in 0..3 {
                pts.push(Vec2::new(i as Real, j as Real) * 0.01);
            }
        }
        for i in 0..2 {
            pts.push(Vec2::new(0.07 + 0.01 * i as Real, 0.0));
        }
        pts.push(Vec2::new(0.5, 0.5));
        let l = clusters(&pts, 0.015);
        assert!(l[..12].iter().all(|&k| k == 0));
        assert_eq!(&l[12..], &[1, 1, 2]);
        // A link of 0.045 bridges the 0.04 gap between the patches.
        let l = clusters(&pts, 0.045);
        assert!(l[..14].iter().all(|&k| k == 0));
        assert_eq!(l[14], 1);
        assert!(clusters::<Vec2>(&[], 1.0).is_empty());
        // In 3D the same patches, a layer apart along z only, join through z; two apart they
        // do not (the cells reach one link along every axis).
        let lift = |p: &Vec2, z: Real| airwater_core::Vec3::new(p.x, p.y, z);
        let mut pts3: Vec<_> = pts[..12].iter().map(|p| lift(p, 0.0)).collect();
        pts3.extend(pts[..12].iter().map(|p| lift(p, 0.01)));
        pts3.extend(pts[..12].iter().map(|p| lift(p, 0.03)));
        let l = clusters(&pts3, 0.015);
        assert!(l[..24].iter().all(|&k| k == 0) && l[24..].iter().all(|&k| k == 1));
    }
}
