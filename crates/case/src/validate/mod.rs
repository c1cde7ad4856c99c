//! Checks of a resolved case, each naming the key path and what is allowed, so that building never
//! meets a value it cannot use: every number finite and in range, regions, walls and bodies inside
//! the domain, fluids named uniquely and known, texts of bounded length, no shape crossing itself,
//! no body across a wall or another body, and the case small enough to allocate (at most
//! [`crate::limits::MAX_PARTICLES`] fluid and boundary particles, estimated from areas and lengths before
//! allocating). One function a table: here the scalars; `geometry.rs` the regions and walls,
//! `bodies.rs` the bodies.

mod bodies;
mod check;
mod dimension;
mod geometry;

pub(crate) use dimension::{body_solid, region_solid};

use crate::error::CaseError;
use crate::limits::MAX_STEPS;
use crate::schema::{Case, EosKind, VERSION};
use airwater_core::Real;
use check::{Check, fmt_point, inside, num};

impl Case {
    /// Checks a resolved case; `origin` names it in the error.
    pub(crate) fn validate(&self, origin: &str) -> Result<(), CaseError> {
        let c = Check { origin };
        self.validate_header(&c)?;
        if !(2..=3).contains(&self.dimension()) {
            return Err(c.err(
                "domain.min",
                "must hold 2 numbers (a 2D case) or 3 (a 3D case)",
            ));
        }
        self.validate_dimension(&c)?;
        self.validate_domain(&c)?;
        self.validate_run(&c)?;
        self.validate_physics(&c)?;
        self.validate_fluids(&c)?;
        if self.dimension() == 3 {
            self.validate_solids(&c)?;
            self.validate_bodies_3d(&c)?;
        } else {
            self.validate_regions(&c)?;
            self.validate_walls(&c)?;
            self.validate_bodies(&c)?;
        }
        self.validate_probes(&c)?;
        self.validate_steps(&c)
    }

    fn validate_header(&self, c: &Check) -> Result<(), CaseError> {
        if self.version != VERSION {
            return Err(c.err(
                "version",
                format!(
                    "unsupported version {}; this airwater reads version = {VERSION}",
                    self.version
                ),
            ));
        }
        c.name("name", &self.name)?;
        c.text("description", &self.description)
    }

    /// `[domain]` and `[resolution]`.
    fn validate_domain(&self, c: &Check) -> Result<(), CaseError> {
        let (lo, hi) = (self.domain.min, self.domain.max);
        c.point("domain.min", lo)?;
        c.point("domain.max", hi)?;
        if !(0..lo.len()).all(|i| lo[i] < hi[i]) {
            return Err(c.err(
                "domain",
                format!(
                    "`min` must lie below and left of `max`, got min = {} and max = {}",
                    fmt_point(lo),
                    fmt_point(hi)
                ),
            ));
        }
        let r = &self.resolution;
        c.positive("resolution.dx", r.dx)?;
        c.range(
            "resolution.h_over_dx",
            r.h_over_dx,
            Real::MIN_POSITIVE,
            10.0,
            "in (0, 10]",
        )?;
        c.range(
            "resolution.boundary_ratio",
            r.boundary_ratio,
            1.0,
            10.0,
            "between 1 and 10 (β ≥ 1)",
        )?;
        self.validate_periodic(c)
    }

    /// `domain.periodic`: axes of the case's dimension, each once, along which the domain spans
    /// a whole number of spacings (so the lattice closes across the seam) and at least the
    /// kernel's support with the neighbour lists' skin (a particle's images lie outside its
    /// support).
    fn validate_periodic(&self, c: &Check) -> Result<(), CaseError> {
        const NAMES: [&str; 3] = ["x", "y", "z"];
        let (lo, hi) = (self.domain.min, self.domain.max);
        let dims = self.dimension();
        let dx = self.resolution.dx;
        let reach = (2.0 + airwater_core::neighbours::SKIN_OVER_H) * self.resolution.h_over_dx * dx;
        for (k, a) in self.domain.periodic.iter().enumerate() {
            let (i, name) = (a.index(), NAMES[a.index()]);
            if i >= dims {
                return Err(c.err(
                    "domain.periodic",
                    format!(
                        "`{name}` is not an axis of a {dims}D case (its axes are {})",
                        NAMES[..dims].join(", ")
                    ),
                ));
            }
            if self.domain.periodic[..k].contains(a) {
                return Err(c.err("domain.periodic", format!("`{name}` is listed twice")));
            }
            let span = hi[i] - lo[i];
            let spacings = span / dx;
            if (spacings - spacings.round()).abs() > 1e-6 * spacings.max(1.0) {
                return Err(c.err(
                    "domain.periodic",
                    format!(
                        "the domain spans {} m along {name}, {} spacings of dx = {} m: a periodic axis needs a whole number, so that the lattice closes across the seam (say {} m)",
                        num(span),
                        num(spacings),
                        num(dx),
                        num(spacings.round().max(1.0) * dx)
                    ),
                ));
            }
            if span < reach {
                return Err(c.err(
                    "domain.periodic",
                    format!(
                        "the domain spans {} m along {name}, less than the kernel's support and the neighbour skin ({} m at h/dx = {}): a particle would meet its own copy",
                        num(span),
                        num(reach),
                        num(self.resolution.h_over_dx)
                    ),
                ));
            }
        }
        Ok(())
    }

    /// `[run]` and `[output]`.
    fn validate_run(&self, c: &Check) -> Result<(), CaseError> {
        let run = &self.run;
        c.positive("run.end_time", run.end_time)?;
        c.positive("run.output_interval", run.output_interval)?;
        c.range("run.cfl", run.cfl, Real::MIN_POSITIVE, 1.0, "in (0, 1]")?;
        if let Some(t) = run.settle_time {
            c.non_negative("run.settle_time", t)?;
        }
        if let Some(d) = run.settle_damping {
            c.non_negative("run.settle_damping", d)?;
        }
        if !(run.dt_floor_fraction >= 0.0 && run.dt_floor_fraction < 1.0) {
            return Err(c.err(
                "run.dt_floor_fraction",
                format!("must be in [0, 1), got {}", num(run.dt_floor_fraction)),
            ));
        }
        c.non_negative("run.checkpoint_interval", run.checkpoint_interval)?;
        if let Some(b) = self.output.body_interval {
            c.positive("output.body_interval", b)?;
        }
        Ok(())
    }

    /// `[physics]`.
    fn validate_physics(&self, c: &Check) -> Result<(), CaseError> {
        let ph = &self.physics;
        c.point("physics.gravity", ph.gravity)?;
        if let Some(p) = ph.background_pressure {
            c.finite("physics.background_pressure", p)?;
        }
        c.non_negative("physics.viscosity_alpha", ph.viscosity_alpha)?;
        c.non_negative("physics.interface_epsilon", ph.interface_epsilon)?;
        c.non_negative("physics.shifting", ph.shifting)?;
        c.range(
            "physics.wall_viscosity",
            ph.wall_viscosity,
            0.0,
            10.0,
            "from 0 (none) to 10",
        )?;
        c.range(
            "physics.void_closure",
            ph.void_closure,
            0.0,
            4.0,
            "from 0 (none) to 4",
        )?;
        c.range(
            "physics.tension_margin",
            ph.tension_margin,
            0.0,
            1.0,
            "from 0 to 1 (a fraction of the background pressure)",
        )?;
        if let Some(d) = ph.density_diffusion {
            c.non_negative("physics.density_diffusion", d)?;
        }
        if let Some(cf) = &ph.central_force {
            c.point("physics.central_force.center", cf.center)?;
            c.finite("physics.central_force.omega", cf.omega)?;
        }
        Ok(())
    }

    /// `[[fluid]]`.
    fn validate_fluids(&self, c: &Check) -> Result<(), CaseError> {
        if self.fluids.is_empty() {
            return Err(c.err("fluid", "the case needs at least one [[fluid]]"));
        }
        if self.fluids.len() > u16::MAX as usize {
            return Err(c.err(
                "fluid",
                format!("{} fluids; at most {}", self.fluids.len(), u16::MAX),
            ));
        }
        for (i, f) in self.fluids.iter().enumerate() {
            let key = |k: &str| format!("fluid[{i}].{k}");
            let earlier = self.fluids[..i].iter().map(|g| g.name.as_str());
            c.unique_name("fluid", i, &f.name, earlier)?;
            c.positive(&key("rho0"), f.rho0)?;
            match f.eos {
                EosKind::Tait => {
                    match f.sound_speed {
                        Some(s) => c.positive(&key("sound_speed"), s)?,
                        None => {
                            return Err(c.err(
                                key("sound_speed"),
                                "missing: a fluid with eos = \"tait\" needs a sound speed [m/s]",
                            ));
                        }
                    }
                    if f.reference_pressure.is_some() {
                        return Err(c.err(
                            key("reference_pressure"),
                            "only for eos = \"adiabatic\"; a Tait fluid's stiffness is ρ0 c0²/γ from `sound_speed`",
                        ));
                    }
                }
                EosKind::Adiabatic => {
                    if f.sound_speed.is_some() {
                        return Err(c.err(
                            key("sound_speed"),
                            "not allowed for eos = \"adiabatic\": the sound speed √(γ p_ref/ρ0) follows from `reference_pressure` and `gamma`",
                        ));
                    }
                    if let Some(p) = f.reference_pressure {
                        c.positive(&key("reference_pressure"), p)?;
                    }
                }
            }
            if let Some(g) = f.gamma {
                c.positive(&key("gamma"), g)?;
            }
            if let Some(k) = f.wall_core_strength {
                c.non_negative(&key("wall_core_strength"), k)?;
            }
            if let Some(k) = f.wall_strength {
                c.non_negative(&key("wall_strength"), k)?;
            }
        }
        Ok(())
    }

    /// `[[probe]]`.
    fn validate_probes(&self, c: &Check) -> Result<(), CaseError> {
        let (lo, hi) = (self.domain.min, self.domain.max);
        for (i, p) in self.probes.iter().enumerate() {
            c.name(&format!("probe[{i}].name"), &p.name)?;
            if let Some(j) = self.probes[..i].iter().position(|q| q.name == p.name) {
                return Err(c.err(
                    format!("probe[{i}].name"),
                    format!("duplicate probe name `{}` (also probe[{j}])", p.name),
                ));
            }
            c.point(&format!("probe[{i}].position"), p.position)?;
            if !inside(p.position, lo, hi) {
                return Err(c.err(
                    format!("probe[{i}].position"),
                    format!(
                        "{} is outside the domain {}–{}",
                        fmt_point(p.position),
                        fmt_point(lo),
                        fmt_point(hi)
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The number of steps, from the sound-speed limit alone (accelerations only add to it): a
    /// case that would never finish is refused rather than run for ages.
    fn validate_steps(&self, c: &Check) -> Result<(), CaseError> {
        let (r, run) = (&self.resolution, &self.run);
        let c_max = self
            .fluids
            .iter()
            .map(|f| f.to_fluid(0.0).c0())
            .fold(0.0, Real::max);
        let steps = (run.end_time + run.settle_time.unwrap_or(0.0)) * c_max
            / (run.cfl * r.h_over_dx * r.dx);
        if steps.is_nan() || steps > MAX_STEPS {
            return Err(c.err(
                "run.end_time",
                format!(
                    "the run would take more than {steps:.3e} time steps (sound speed up to {c_max:.3e} m/s at dx = {} m, cfl = {}); at most {MAX_STEPS:e}",
                    num(r.dx),
                    num(run.cfl)
                ),
            ));
        }
        Ok(())
    }
}
