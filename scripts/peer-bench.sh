#!/bin/sh
# airwater beside a peer code, PySPH 1.0b2, in the same sitting: the 2D dam break of
# `airwater bench dam-break` (1 m x 2 m column in a 4 m x 3 m tank, dx = 0.01 m, about 20,000 water
# particles, h = 1.6 dx, Wendland C2 of support 2h, c0 = 60 m/s) against the same case on PySPH's
# WCSPHScheme (scripts/peer/pysph_dam_break.py), 5 runs each, interleaved A B A B ..., on one thread,
# then on 2 threads (PySPH with OpenMP). Prints each run's JSON line, then per thread count the
# medians and ranges of particle-steps per second (fluid particles x steps / loop seconds) and the
# ratio airwater / PySPH of the medians.
# PySPH goes into a scratch virtual environment, made once and reused: $PEER_VENV, default
# ${TMPDIR:-/tmp}/airwater-peer-venv (builds from source: needs a C/C++ compiler and about 6
# CPU-minutes); its generated modules are compiled under that folder too (HOME points there for
# PySPH only).
# OpenMP threads wait passively (OMP_WAIT_POLICY=passive unless set): on a loaded machine spinning
# ones made PySPH's 2-thread runs 3x slower than its serial ones.
# Usage: scripts/peer-bench.sh [path/to/airwater]   (default target/release/airwater)
#   RUNS=5 (runs per code and thread count), THREADS="1 2", PYSPH_STEPS=100, PYTHON=python3
set -eu

aw=${1:-target/release/airwater}
runs=${RUNS:-5}
threads=${THREADS:-1 2}
steps=${PYSPH_STEPS:-100}
py=${PYTHON:-python3}
venv=${PEER_VENV:-${TMPDIR:-/tmp}/airwater-peer-venv}
here=$(cd "$(dirname "$0")" && pwd)
peer=$here/peer/pysph_dam_break.py

[ -x "$aw" ] || { echo "peer-bench: no airwater binary at $aw (cargo build --release)" >&2; exit 2; }

# PySPH 1.0b2 is an sdist whose build imports numpy, Cython, mako, compyle and cyarray: those go in
# first, as wheels, then PySPH without build isolation, against them. Pinned to what was measured.
if ! "$venv/bin/python" -c 'import sys, pysph; sys.exit(pysph.__version__ != "1.0b2")' 2>/dev/null; then
  echo "peer-bench: installing PySPH 1.0b2 into $venv" >&2
  start=$(date +%s)
  "$py" -m venv "$venv"
  "$venv/bin/pip" install -q --disable-pip-version-check --upgrade pip setuptools==84.2.1 wheel
  "$venv/bin/pip" install -q --disable-pip-version-check numpy==2.4.6 cython==3.3.2 mako==1.4.3 \
    beaker==1.14.1 pytools==2026.1.1 compyle==0.9.1 cyarray==1.2
  "$venv/bin/pip" install -q --disable-pip-version-check --no-build-isolation 'pysph==1.0b2'
  echo "peer-bench: installed in $(( $(date +%s) - start )) s" >&2
fi
mkdir -p "$venv/home"

tmp=$(mktemp -d "${TMPDIR:-/tmp}/peer-bench.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
trap 'exit 130' INT TERM

pysph() { # $1: threads, then the script's options; one thread is PySPH's serial build
  n=$1
  shift
  [ "$n" = 1 ] || set -- --openmp "$@"
  HOME="$venv/home" OMP_NUM_THREADS=$n OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive} \
    "$venv/bin/python" "$peer" "$@"
}

last() { # $1: file to append the last line of $tmp/out to, echoed
  tail -1 "$tmp/out" | tee -a "$1"
}

# The first PySPH run of each kind compiles its generated extension (cached under $venv/home):
# one short untimed run each first, so that no timed run pays for it.
for t in $threads; do
  echo "peer-bench: compiling PySPH's dam break for $t thread(s) (untimed)" >&2
  pysph "$t" --steps 1 --warmup 1 >/dev/null
done

grep -m1 'model name' /proc/cpuinfo | sed 's/^.*: */peer-bench: CPU /' >&2
echo "peer-bench: load average before: $(cut -d' ' -f1-3 /proc/loadavg) on $(nproc) cores" >&2
for t in $threads; do
  i=1
  while [ "$i" -le "$runs" ]; do
    "$aw" bench dam-break --threads "$t" --json >"$tmp/out" 2>"$tmp/err" || { cat "$tmp/err" >&2; exit 1; }
    last "$tmp/a$t"
    pysph "$t" --steps "$steps" >"$tmp/out" || exit 1
    last "$tmp/b$t"
    i=$((i + 1))
  done
done

echo "peer-bench: load average after: $(cut -d' ' -f1-3 /proc/loadavg)" >&2

# Medians, ranges and the ratio, from the JSON lines (the venv's Python reads them); the same per
# CPU-second of the process (all its threads), which other load on the machine distorts less.
# shellcheck disable=SC2086
"$venv/bin/python" - "$tmp" $threads <<'EOF'
import json, statistics, sys
tmp, threads = sys.argv[1], sys.argv[2:]
def load(name):
    with open(f"{tmp}/{name}") as f:
        return [json.loads(line) for line in f if line.strip()]
print()
for t in threads:
    a, b = load(f"a{t}"), load(f"b{t}")
    print(f"{t} thread(s), {len(a)} runs each, M particle-steps (fluid particles x steps) per second"
          f" [per CPU-second]:")
    ratios = []
    for name, runs, wall in (("airwater", a, "neighbours_boundary_mean"),
                             ("PySPH", b, "neighbours_solid_mean")):
        r = [x["particle_steps_per_second"] / 1e6 for x in runs]
        c = [x["particle_steps_per_cpu_second"] / 1e6 for x in runs]
        m, mc = statistics.median(r), statistics.median(c)
        ratios.append((m, mc))
        x = runs[0]
        print(f"  {name:9} median {m:.3f}  range {min(r):.3f} - {max(r):.3f}"
              f"  [median {mc:.3f}  range {min(c):.3f} - {max(c):.3f}]"
              f"  {x['particles']} fluid, {x['steps']} steps,"
              f" {x['neighbours_fluid_mean']:.1f} fluid + {x[wall]:.2f} wall neighbours")
    (ma, mca), (mb, mcb) = ratios
    print(f"  airwater / PySPH = {ma / mb:.2f}  [{mca / mcb:.2f}]")
EOF
