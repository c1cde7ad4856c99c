//! Two neighbours per step in the two lanes of an SSE2 register (`wide::f64x2`), for the fluid pair
//! loops: `lanes!` gathers a field of two neighbours, `for_lane_pairs!` walks a neighbour list
//! two at a time, [`Lanes`] is a vector of two lanes ([`VecX2`] in 2D, [`VecX3`] in 3D). Each lane of a term's two-lane form is its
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

/// Two vectors in two lanes: the arithmetic of a pair loop.
pub trait LaneOps: Copy + std::fmt::Debug + std::ops::Sub<Output = Self> {
    /// Zero in both lanes.
    const ZERO: Self;
    /// The scalar product lane by lane, summed in component order (as `glam`'s scalar `dot`).
    fn dot(self, o: Self) -> f64x2;
    /// `self + s r` lane by lane: the update of a sum over pairs.
    fn add_scaled(self, s: f64x2, r: Self) -> Self;
}

/// Two vectors of the solver's space `V` in two lanes: to and from the particles' fields.
pub trait Lanes<V>: LaneOps {
    /// The same vector in both lanes.
    fn splat(v: V) -> Self;
    /// `v[b0]` and `v[b1]` in the two lanes.
    fn gather(v: &[V], b0: usize, b1: usize) -> Self;
    /// The sum of the two lanes.
    fn reduce(self) -> V;
}

/// A 2D vector in each of two lanes.
#[derive(Clone, Copy, Debug)]
pub struct VecX2 {
    /// The x components.
    pub x: f64x2,
    /// The y components.
    pub y: f64x2,
}

impl LaneOps for VecX2 {
    const ZERO: Self = Self {
        x: f64x2::ZERO,
        y: f64x2::ZERO,
    };
    #[inline(always)]
    fn dot(self, o: Self) -> f64x2 {
        self.x * o.x + self.y * o.y
    }
    #[inline(always)]
    fn add_scaled(self, s: f64x2, r: Self) -> Self {
        Self {
            x: self.x + s * r.x,
            y: self.y + s * r.y,
        }
    }
}

impl Lanes<crate::math::Vec2> for VecX2 {
    #[inline(always)]
    fn splat(v: crate::math::Vec2) -> Self {
        Self {
            x: f64x2::splat(v.x),
            y: f64x2::splat(v.y),
        }
    }
    #[inline(always)]
    fn gather(v: &[crate::math::Vec2], b0: usize, b1: usize) -> Self {
        Self {
            x: f64x2::new([v[b0].x, v[b1].x]),
            y: f64x2::new([v[b0].y, v[b1].y]),
        }
    }
    #[inline(always)]
    fn reduce(self) -> crate::math::Vec2 {
        crate::math::Vec2::new(self.x.reduce_add(), self.y.reduce_add())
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

/// A 3D vector in each of two lanes.
#[derive(Clone, Copy, Debug)]
pub struct VecX3 {
    /// The x components.
    pub x: f64x2,
    /// The y components.
    pub y: f64x2,
    /// The z components.
    pub z: f64x2,
}

impl LaneOps for VecX3 {
    const ZERO: Self = Self {
        x: f64x2::ZERO,
        y: f64x2::ZERO,
        z: f64x2::ZERO,
    };
    #[inline(always)]
    fn dot(self, o: Self) -> f64x2 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    #[inline(always)]
    fn add_scaled(self, s: f64x2, r: Self) -> Self {
        Self {
            x: self.x + s * r.x,
            y: self.y + s * r.y,
            z: self.z + s * r.z,
        }
    }
}

impl Lanes<crate::math::Vec3> for VecX3 {
    #[inline(always)]
    fn splat(v: crate::math::Vec3) -> Self {
        Self {
            x: f64x2::splat(v.x),
            y: f64x2::splat(v.y),
            z: f64x2::splat(v.z),
        }
    }
    #[inline(always)]
    fn gather(v: &[crate::math::Vec3], b0: usize, b1: usize) -> Self {
        Self {
            x: f64x2::new([v[b0].x, v[b1].x]),
            y: f64x2::new([v[b0].y, v[b1].y]),
            z: f64x2::new([v[b0].z, v[b1].z]),
        }
    }
    #[inline(always)]
    fn reduce(self) -> crate::math::Vec3 {
        crate::math::Vec3::new(
            self.x.reduce_add(),
            self.y.reduce_add(),
            self.z.reduce_add(),
        )
    }
}

impl std::ops::Sub for VecX3 {
    type Output = VecX3;
    #[inline(always)]
    fn sub(self, o: VecX3) -> VecX3 {
        VecX3 {
            x: self.x - o.x,
            y: self.y - o.y,
            z: self.z - o.z,
        }
    }
}
