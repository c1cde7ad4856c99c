#!/usr/bin/env bash
# Usage: scripts/sweep.sh KEY DEFAULT [CASE...]
#
# Runs `airwater validate --quick` with the case key KEY at half and at twice DEFAULT (for every
# case, by --set), into out/sweep/KEY=VALUE/, and prints one table: each check's measured value
# and result at ½× and 2×. The default's own figures are `airwater validate --quick`'s.
# Example: scripts/sweep.sh physics.interface_epsilon 0.04
# Set AIRWATER to a built binary to skip the build (default: cargo build --release), and
# SWEEP_REUSE=1 to join the tables an earlier sweep left instead of running again.
set -euo pipefail
if [ $# -lt 2 ]; then
    sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'
    exit 2
fi
key=$1
default=$2
shift 2
cd "$(dirname "$0")/.."
if [ -z "${AIRWATER:-}" ]; then
    cargo build --release --quiet --bin airwater
    AIRWATER=target/release/airwater
fi
half=$(awk -v d="$default" 'BEGIN { printf "%.6g", d / 2 }')
double=$(awk -v d="$default" 'BEGIN { printf "%.6g", d * 2 }')
tables=()
for value in "$half" "$double"; do
    out="out/sweep/$key=$value"
    mkdir -p "$out"
    if [ -n "${SWEEP_REUSE:-}" ] && [ -s "$out/table.md" ]; then
        echo "sweep: $key = $value: the table in $out" >&2
    else
        echo "sweep: $key = $value -> $out" >&2
        # validate exits 1 when a check fails: the table is still wanted.
        "$AIRWATER" validate --quick --quiet --set "$key=$value" --out "$out" "$@" \
            > "$out/table.md" || true
    fi
    tables+=("$out/table.md")
done
echo "| case | quantity | $key = $half | result | $key = $double | result |"
echo "|---|---|---|---|---|---|"
# Join the two tables on (case, quantity up to a colon); columns: | case | quantity | measured |
# theory | tolerance | result |.
awk -F' \\| ' '
    FNR == 1 { file++ }
    /^\| / && $1 != "| case" && $1 !~ /^\|---/ {
        q = $2
        sub(/:.*/, "", q)
        k = $1 " | " q
        sub(/ \|$/, "", $6)
        if (file == 1) { order[++n] = k; m1[k] = $3; r1[k] = $6 }
        else { m2[k] = $3; r2[k] = $6 }
    }
    END {
        for (i = 1; i <= n; i++) {
            k = order[i]
            printf "%s | %s | %s | %s | %s |\n", k, m1[k], r1[k], m2[k], r2[k]
        }
    }
' "${tables[@]}"
