//! The defaults that depend on other keys ([`Case::resolved`]) and the core's fluids from the case's.

use crate::balance::default_settling;
use crate::schema::{Case, EosKind, FluidSpec};
use airwater_core::math::P_ATM;
use airwater_core::{Eos, Fluid, Real};

impl FluidSpec {
    /// The resolved EOS exponent γ.
    pub fn gamma(&self) -> Real {
        self.gamma.unwrap_or(match self.eos {
            EosKind::Tait => 7.0,
            EosKind::Adiabatic => 1.4,
        })
    }

    /// The core equation of state (NaN sound speed when a Tait fluid lacks one).
    pub fn core_eos(&self) -> Eos {
        match self.eos {
            EosKind::Tait => Eos::Tait {
                c0: self.sound_speed.unwrap_or(Real::NAN),
                gamma: self.gamma(),
            },
            EosKind::Adiabatic => Eos::Adiabatic {
                p_ref: self.reference_pressure.unwrap_or(P_ATM),
                gamma: self.gamma(),
            },
        }
    }

    /// The core fluid with background pressure `p_bg` \[Pa\].
    pub fn to_fluid(&self, p_bg: Real) -> Fluid {
        let mut f = Fluid {
            name: self.name.clone(),
            rho0: self.rho0,
            eos: self.core_eos(),
            p_bg,
            k_wall: 0.0,
            k_core: 0.0,
        };
        let c0 = f.c0();
        f.k_wall = self.wall_strength.unwrap_or(c0 * c0);
        f.k_core = self
            .wall_core_strength
            .unwrap_or(airwater_core::physics::boundary_force::default_core_strength(c0));
        f
    }
}

impl Case {
    /// The background pressure \[Pa\]: the given number, or for `"auto"` [`P_ATM`] when any fluid is
    /// adiabatic and 0 otherwise.
    pub fn background_pressure(&self) -> Real {
        self.physics.background_pressure.unwrap_or_else(|| {
            if self.fluids.iter().any(|f| f.eos == EosKind::Adiabatic) {
                P_ATM
            } else {
                0.0
            }
        })
    }

    /// The defaults of a 3D case's coordinates where the file leaves them out (`table` is the file
    /// as written): gravity `[0, 0, −9.81]`, region and body velocities `[0, 0, 0]`; a 2D case
    /// keeps its `[0, −9.81]` and `[0, 0]`.
    pub(crate) fn dimension_defaults(&mut self, table: &toml::Table) {
        if self.dimension() != 3 {
            return;
        }
        let physics = table.get("physics").and_then(|p| p.as_table());
        if physics.is_none_or(|p| !p.contains_key("gravity")) {
            self.physics.gravity = [0.0, 0.0, -airwater_core::math::G].into();
        }
        // Whether the `i`-th table of the array `array` gives a velocity.
        let given = |array: &str, i: usize| {
            table
                .get(array)
                .and_then(|r| r.as_array())
                .and_then(|a| a.get(i))
                .and_then(|t| t.as_table())
                .is_some_and(|t| t.contains_key("velocity"))
        };
        let zero = || [0.0, 0.0, 0.0].into();
        for (i, r) in self.regions.iter_mut().enumerate() {
            if !given("region", i) {
                r.velocity = zero();
            }
        }
        for (i, b) in self.bodies.iter_mut().enumerate() {
            if !given("body", i) {
                b.velocity = zero();
            }
        }
    }

    /// The default boundary-force strength K of a fluid [m²/s²]
    /// ([`airwater_core::physics::boundary_force::default_wall_strength`]): zero with the wall
    /// pressure model (`physics.wall_pressure`, default); without it the K that holds the first
    /// lattice layer 1.0 dx from the wall at the fluid's reference pressure `P_bg + ρ0 |g| H`
    /// (H the height of its regions).
    pub fn default_wall_strength(&self, f: &FluidSpec) -> Real {
        use airwater_core::physics::boundary_force::{WallSetting, default_wall_strength};
        let height = self
            .regions
            .iter()
            .filter(|r| r.fluid == f.name)
            .map(|r| {
                if self.dimension() == 3 {
                    let solid = crate::validate::region_solid(r).ok();
                    solid.map_or(0.0, |s| s.bounds().1.z - s.bounds().0.z)
                } else {
                    let (lo, hi) = crate::shapes::Shape::of(r).bbox();
                    hi.y - lo.y
                }
            })
            .fold(0.0, Real::max);
        let gravity = &self.physics.gravity;
        let g = if gravity.len() == 3 {
            gravity.iter().map(|c| c * c).sum::<Real>().sqrt()
        } else {
            gravity[0].hypot(gravity[1])
        };
        default_wall_strength(&WallSetting {
            wall_pressure: self.physics.wall_pressure,
            dx: self.resolution.dx,
            h_over_dx: self.resolution.h_over_dx,
            beta: self.resolution.boundary_ratio,
            rho0: f.rho0,
            rho_max: self.fluids.iter().map(|f| f.rho0).fold(0.0, Real::max),
            p_ref: self.background_pressure() + f.rho0 * g * height,
            c0: f.to_fluid(0.0).c0(),
        })
    }

    /// The case with every context-dependent default filled in (see the module doc).
    pub fn resolved(&self) -> Case {
        let mut c = self.clone();
        c.physics.background_pressure = Some(self.background_pressure());
        c.physics.density_diffusion = Some(self.physics.density_diffusion());
        for f in &mut c.fluids {
            f.gamma = Some(f.gamma());
            if f.eos == EosKind::Adiabatic && f.reference_pressure.is_none() {
                f.reference_pressure = Some(P_ATM);
            }
            // A Tait fluid without a sound speed is reported by validation; leave K open then.
            if f.eos == EosKind::Adiabatic || f.sound_speed.is_some() {
                if f.wall_strength.is_none() {
                    f.wall_strength = Some(self.default_wall_strength(f));
                }
                if f.wall_core_strength.is_none() {
                    f.wall_core_strength = Some(f.to_fluid(0.0).k_core);
                }
            }
        }
        let (time, damping) = default_settling(self);
        c.run.settle_time = Some(self.run.settle_time.unwrap_or(time));
        c.run.settle_damping = Some(self.run.settle_damping.unwrap_or(damping));
        c
    }

    /// The resolved case as TOML with every default filled in; it parses back to an identical case.
    pub fn to_toml(&self) -> String {
        let body = toml::to_string(&self.resolved())
            .unwrap_or_else(|e| format!("# this case could not be written as TOML: {e}\n"));
        format!(
            "# The case `{}` with every default filled in, as airwater ran it.\n# Run it again with `airwater run case.toml`.\n{body}",
            self.name
                .chars()
                .filter(|c| !c.is_control())
                .collect::<String>()
        )
    }
}
