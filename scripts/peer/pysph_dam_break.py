"""PySPH's side of scripts/peer-bench.sh: the 2D dam break of `airwater bench dam-break`, built on
PySPH's API (not its shipped example, whose particle mass does not follow --dx), timed like the
bench: set-up, compilation and the first steps untimed, then a fixed number of fixed time steps.

Geometry: a 1 m x 2 m water column at the left of a closed 4 m x 3 m tank, fluid on the lattice
(i + 1/2) dx, mass rho0 dx^2, hydrostatic start; walls are PySPH solid particles, `--layers` lattice
layers behind each wall line (the first 0.5 dx behind it, 1.0 dx from the first fluid layer).
Physics: PySPH's WCSPHScheme (Tait EOS, gamma 7, c0 = 60 m/s, continuity on fluid and solids,
momentum with Monaghan's artificial viscosity, XSPH), WendlandQuintic kernel (Wendland C2 in 2D,
support 2h), h = 1.6 dx, its default PEC integrator (one force evaluation a step), fixed h.

Not matched by design (each code's own method): airwater adds density diffusion (delta = 0.1) and
has no XSPH, this scheme the reverse (--delta-sph: its delta-SPH with gradient correction, several
times slower); airwater's walls are repulsive boundary particles with a mirrored pressure band;
airwater's dt is adaptive (Courant 0.25), this one fixed at 0.25 h / c0; PySPH rebinds its cells
every step, airwater reuses neighbour lists with a skin.

Prints one JSON object on stdout: fluid particles x timed steps / loop seconds (and / the process's
CPU seconds in the loop, all threads), and the mean number of neighbours per fluid particle from
PySPH's nnps (within the support, the particle itself excluded, as airwater counts them).

Usage: python pysph_dam_break.py [--dx 0.01] [--steps N] [--warmup N] [--openmp] ...
"""

import argparse
import json
import os
import sys
import time

import numpy as np


def lattice(x0, x1, y0, y1, dx):
    """Points (i + 1/2) dx of the lattice anchored at the origin inside [x0, x1] x [y0, y1]."""
    xs = np.arange(round(x0 / dx), round(x1 / dx)) * dx + 0.5 * dx
    ys = np.arange(round(y0 / dx), round(y1 / dx)) * dx + 0.5 * dx
    x, y = np.meshgrid(xs, ys, indexing="ij")
    return x.ravel(), y.ravel()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--dx", type=float, default=0.01, help="lattice spacing [m] (default 0.01)")
    ap.add_argument("--hdx", type=float, default=1.6, help="h / dx (default 1.6)")
    ap.add_argument("--c0", type=float, default=60.0, help="sound speed [m/s] (default 60)")
    ap.add_argument("--alpha", type=float, default=0.05,
                    help="artificial viscosity alpha (default 0.05, airwater's)")
    ap.add_argument("--delta-sph", action="store_true",
                    help="WCSPHScheme's delta-SPH density diffusion (with its gradient correction)")
    ap.add_argument("--cfl", type=float, default=0.25,
                    help="fixed dt = cfl h / c0 (default 0.25, airwater's Courant number)")
    ap.add_argument("--layers", type=int, default=3, help="solid layers behind each wall (default 3)")
    ap.add_argument("--steps", type=int, default=100, help="timed steps (default 100)")
    ap.add_argument("--warmup", type=int, default=5, help="untimed steps first (default 5)")
    ap.add_argument("--openmp", action="store_true", help="compile with OpenMP (OMP_NUM_THREADS)")
    args = ap.parse_args()

    from compyle.config import get_config
    get_config().use_openmp = args.openmp

    from pysph.base.kernels import WendlandQuintic
    from pysph.base.nnps import LinkedListNNPS
    from pysph.base.utils import get_particle_array
    from cyarray.carray import UIntArray
    from pysph.sph.scheme import WCSPHScheme

    t_setup = time.perf_counter()
    dx, rho0, c0, gamma, g = args.dx, 1000.0, args.c0, 7.0, 9.81
    h = args.hdx * dx
    width, height, tank_w, tank_h = 1.0, 2.0, 4.0, 3.0

    # Fluid, hydrostatic: p = rho0 g (H - y), rho from the inverted Tait EOS.
    xf, yf = lattice(0.0, width, 0.0, height, dx)
    b = rho0 * c0 * c0 / gamma
    rhof = rho0 * (1.0 + rho0 * g * (height - yf) / b) ** (1.0 / gamma)
    fluid = get_particle_array(name="fluid", x=xf, y=yf, m=rho0 * dx * dx, rho=rhof, h=h)

    # Solid walls: the lattice layers outside the tank, `layers` deep, corners filled.
    d = args.layers * dx
    xs, ys = lattice(-d, tank_w + d, -d, tank_h + d, dx)
    outside = (xs < 0) | (xs > tank_w) | (ys < 0) | (ys > tank_h)
    xs, ys = xs[outside], ys[outside]
    solid = get_particle_array(name="solid", x=xs, y=ys, m=rho0 * dx * dx, rho=rho0, h=h)

    scheme = WCSPHScheme(["fluid"], ["solid"], dim=2, rho0=rho0, c0=c0, h0=h, hdx=args.hdx,
                         gamma=gamma, gy=-g, alpha=args.alpha, beta=0.0,
                         delta_sph=args.delta_sph)
    particles = [fluid, solid]
    scheme.setup_properties(particles)
    kernel = WendlandQuintic(dim=2)
    dt = args.cfl * h / c0
    scheme.configure_solver(kernel=kernel, dt=dt, tf=1e9, fixed_h=True)
    solver = scheme.solver
    nnps = LinkedListNNPS(dim=2, particles=particles, radius_scale=kernel.radius_scale,
                          fixed_h=True, cache=False)
    solver.set_parallel_manager(None)  # serial, as Application sets it
    solver.setup(particles, scheme.get_equations(), nnps, kernel, fixed_h=True)
    integrator = solver.integrator

    t = 0.0
    for _ in range(args.warmup):
        integrator.step(t, dt)
        t += dt
    setup_seconds = time.perf_counter() - t_setup

    t0, c0_cpu = time.perf_counter(), time.process_time()
    for _ in range(args.steps):
        integrator.step(t, dt)
        t += dt
    seconds = time.perf_counter() - t0
    cpu_seconds = time.process_time() - c0_cpu

    # Neighbours of each fluid particle at the end, from the nnps as the equations see them.
    nnps.update()
    nbrs = UIntArray()
    n = fluid.get_number_of_particles()
    counts = []
    for src in (0, 1):
        total = 0
        for i in range(n):
            nnps.get_nearest_particles(src, 0, i, nbrs)
            total += nbrs.length
        counts.append((total - (n if src == 0 else 0)) / n)
    finite = bool(np.all(np.isfinite(fluid.x)) and np.all(np.isfinite(fluid.rho)))

    steps = args.steps
    print(json.dumps({
        "code": "pysph",
        "scheme": "WCSPHScheme" + (" delta-SPH" if args.delta_sph else ""),
        "integrator": type(integrator).__name__,
        "kernel": type(kernel).__name__,
        "nnps": type(nnps).__name__,
        "openmp": args.openmp,
        "threads": int(os.environ.get("OMP_NUM_THREADS", "0") or 0) if args.openmp else 1,
        "dx": dx,
        "h_over_dx": args.hdx,
        "alpha": args.alpha,
        "dt": dt,
        "particles": n,
        "solid_particles": solid.get_number_of_particles(),
        "steps": steps,
        "warmup": args.warmup,
        "simulated_time": t,
        "seconds": seconds,
        "cpu_seconds": cpu_seconds,
        "setup_seconds": setup_seconds,
        "particle_steps": n * steps,
        "particle_steps_per_second": n * steps / seconds,
        "particle_steps_per_cpu_second": n * steps / cpu_seconds,
        "neighbours_fluid_mean": counts[0],
        "neighbours_solid_mean": counts[1],
        "finite": finite,
    }))
    return 0 if finite else 1


if __name__ == "__main__":
    sys.exit(main())
