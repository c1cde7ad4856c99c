//! Keeping the cell sort and the neighbour lists valid for the current positions.

use super::{Place, Simulation, StepError};
use crate::bodies::RigidBody;
use crate::math::Vector;
use crate::neighbours::permute;
use rayon::prelude::*;

impl<V: Vector> Simulation<V> {
    /// Keeps the cell sort and the neighbour lists valid for the current positions (see
    /// [`crate::neighbours`], "Verlet lists"): checks that every fluid particle is inside the domain,
    /// sorts the fluid by cell again (reordering every field) and lists the neighbours within the
    /// support plus the skin when a particle has moved more than half the skin since the last sort,
    /// updates the volumes and bins the boundary particles at their current positions.
    pub(crate) fn sort(&mut self) -> Result<(), StepError> {
        self.update_neighbours(false)
    }

    /// As [`Simulation::sort`], but always sorts, by the positions of the last sort
    /// (`build_pos`, which a restored state brings): the grid and the lists are then those the
    /// saved run had.
    pub(crate) fn sort_at_build(&mut self) -> Result<(), StepError> {
        self.update_neighbours(true)
    }

    fn update_neighbours(&mut self, at_build: bool) -> Result<(), StepError> {
        // The owned particles (the halos move with them).
        let n = self.halos.owned;
        let build = &self.build_pos[..n.min(self.build_pos.len())];
        let moved2 = match self.grid.check_fluid(&self.particles.pos[..n], build) {
            Ok(d2) => d2,
            Err(e) => {
                let fp = &self.particles;
                let fluid = &self.fluids[fp.fluid[e.index] as usize].name;
                return Err(StepError::LeftDomain {
                    time: self.time,
                    step: self.step_count,
                    what: format!("fluid particle {} ({fluid})", fp.id[e.index]),
                    at: Place::of(e.pos),
                });
            }
        };
        // Half the skin, a millionth less for the round-off of the distances.
        let half_skin = 0.5 * self.skin * (1.0 - 1e-6);
        // Build positions that do not cover the current ones (none, or a state not saved by a run)
        // are not sorted by: the sort starts afresh.
        let at_build = at_build && moved2 <= half_skin * half_skin;
        if at_build || moved2 > half_skin * half_skin {
            if self.halos.any() {
                // The owned sorted first, then their halos made in that order and sorted among
                // themselves: the halos' order depends on the owned particles' order alone, so a
                // restored run lists them as the saved run did.
                self.drop_fluid_halos(at_build);
                self.sort_by_cell(at_build);
                self.add_fluid_halos(at_build);
                self.sort_by_cell(at_build);
                self.remap_fluid_halos();
            } else {
                self.sort_by_cell(at_build);
            }
            self.neighbours.build_for(
                &self.grid,
                &self.build_pos,
                n,
                self.kernel.support() + self.skin,
            );
            self.neighbour_builds += 1;
        }
        // What the sort set before the lists were kept: the equation of state keeps the volumes too,
        // but a restored state or a quiet start's end must not depend on that.
        let (mass, rho) = (&self.particles.mass, &self.particles.rho);
        self.volume
            .par_iter_mut()
            .enumerate()
            .for_each(|(i, v)| *v = mass[i] / rho[i]);
        if self.halos.any() {
            self.sync_fluid_halos();
        }
        if let Err(e) = self.grid.bin_boundary(&self.boundary.pos) {
            return Err(StepError::LeftDomain {
                time: self.time,
                step: self.step_count,
                what: match self.bodies.get(self.boundary.owner[e.index] as usize) {
                    Some(b) => format!("body \"{}\" (its boundary particle {})", b.name(), e.index),
                    None => format!("boundary particle {}", e.index),
                },
                at: Place::of(e.pos),
            });
        }
        Ok(())
    }

    /// Sorts the fluid by cell at the current positions, or at those of the last sort
    /// (`at_build`), every field that the sort moves reordered; the positions of the sort kept.
    fn sort_by_cell(&mut self, at_build: bool) {
        let n = self.halos.owned;
        let key = if at_build {
            &self.build_pos
        } else {
            &self.particles.pos
        };
        // Inside the domain, checked before: the sort cannot fail.
        let sorted = self.grid.sort_fluid_with_halos(key, n);
        debug_assert!(sorted.is_ok());
        let perm = &self.grid.perm;
        let fp = &mut self.particles;
        if at_build {
            // The only sort outside a step (a restore): it may allocate.
            let mut scratch = Vec::new();
            permute(&mut self.build_pos, perm, &mut scratch);
            permute(&mut fp.pos, perm, &mut scratch);
            permute(&mut fp.vel, perm, &mut scratch);
        } else {
            // The last build's positions are spent: their buffer is the scratch.
            permute(&mut fp.pos, perm, &mut self.build_pos);
            permute(&mut fp.vel, perm, &mut self.build_pos);
            self.build_pos.clear();
            self.build_pos.extend_from_slice(&fp.pos);
        }
        permute(&mut fp.rho, perm, &mut self.scratch_real);
        permute(&mut fp.mass, perm, &mut self.scratch_real);
        permute(&mut fp.fluid, perm, &mut self.scratch_u16);
        permute(&mut fp.id, perm, &mut self.scratch_u32);
    }
}
