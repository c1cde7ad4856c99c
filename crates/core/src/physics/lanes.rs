//! Two neighbours per step in the two lanes of an SSE2 register (`wide::f64x2`), for the fluid pair
//! loops: `lanes!` gathers a field of two neighbours, `for_lane_pairs!` walks a neighbour list
//! two at a time, [`VecX2`] is a vector of two lanes. Each lane of a term's two-lane form is its
//! scalar form operation for operation; only the sums are split in two.

use wide::f64x2;

/// `f64x2` of an expression in `b` for the neighbours `b0` and `b1`.
macro_rules! lanes {
    ($b0:expr, $b1:expr, |$b:ident| $e:expr) => {
        wide::f64x2::new([
            {
                let $b = $b0;
                $e
            },
            {
                let $b = $b1;
                $e
            },
        ])
    };
}
pub(super) use lanes;

/// Runs `body` with `b0, b1` over the neighbours `list` of particle `a` two at a time, for the
/// two-lane loops; an odd last one is paired with `a` itself, whose terms are exactly zero
/// (`r_aa = 0`). A loop over the pairs, then the body once more for the odd one: chained as one
/// iterator the two cost an `Option` test per pair (6 % of all instructions), and as a closure
/// the sums left their registers (+50 %).
macro_rules! for_lane_pairs {
    ($list:expr, $a:expr, |$b0:ident, $b1:ident| $body:block) => {{
        let pairs = $list.chunks_exact(2);
        let last = pairs.remainder();
        for two in pairs {
            let ($b0, $b1) = (two[0] as usize, two[1] as usize);
            $body
        }
        if let [b] = *last {
            let ($b0, $b1) = (b as usize, $a);
            $body
        }
    }};
}
pub(super) use for_lane_pairs;

/// A vector in each of two lanes.
#[derive(Clone, Copy, Debug)]
pub struct VecX2 {
    /// The x components.
    pub x: f64x2,
    /// The y components.
    pub y: f64x2,
}

impl VecX2 {
    /// `x₁ x₂ + y₁ y₂` lane by lane, in that order (as `glam`'s scalar `dot`).
    #[inline(always)]
    pub fn dot(self, o: VecX2) -> f64x2 {
        self.x * o.x + self.y * o.y
    }

    /// The same vector in both lanes.
    #[inline(always)]
    pub fn splat(v: crate::math::Vector) -> Self {
        Self {
            x: f64x2::splat(v.x),
            y: f64x2::splat(v.y),
        }
    }
}

impl VecX2 {
    /// `v[b0]` and `v[b1]` in the two lanes.
    #[inline(always)]
    pub fn gather(v: &[crate::math::Vector], b0: usize, b1: usize) -> Self {
        Self {
            x: f64x2::new([v[b0].x, v[b1].x]),
            y: f64x2::new([v[b0].y, v[b1].y]),
        }
    }
}

impl std::ops::Sub for VecX2 {
    type Output = VecX2;
    #[inline(always)]
    fn sub(self, o: VecX2) -> VecX2 {
        VecX2 {
            x: self.x - o.x,
            y: self.y - o.y,
        }
    }
}
