#!/bin/sh
# The figures of README "Performance": `airwater bench` on dam-break (about 20,000 particles), median
# of 5 runs on 1 and 2 threads, the same at h = 1.3 dx (about 20 neighbours, the usual neighbour count of
# peer codes), and the scaling to 1,000,000 particles. Prints one JSON line per run.
# Usage: scripts/bench-table.sh [path/to/airwater]   (build first: cargo build --release)
set -eu
aw=${1:-target/release/airwater}
for set in "" "--set resolution.h_over_dx=1.3"; do
  for t in 1 2; do
    for i in 1 2 3 4 5; do
      # shellcheck disable=SC2086
      "$aw" bench dam-break --threads "$t" $set --json 2>/dev/null | tail -1
    done
  done
done
for n in 20000 100000 1000000; do
  for t in 1 2; do
    "$aw" bench dam-break --particles "$n" --threads "$t" --steps $((200000000 / n / 10 + 5)) --json 2>/dev/null | tail -1
  done
done
