#!/usr/bin/env bash
# Peer comparison: PySPH vs undex on the 1D Sod shock tube (N = 2880, 1500 steps).
#
# What it does:
#   1. makes a throwaway Python 3.11 virtual environment (default
#      ${TMPDIR:-/tmp}/undex-pysph-venv, reused if already there; PYSPH_VENV overrides)
#      and DOWNLOADS AND BUILDS PySPH 1.0b2 from PyPI into it (about 3 minutes of
#      C++ compilation on 2 cores), with the pins below;
#   2. runs bench/peers/pysph_sod.py (classic SPH equations, see that file) serially
#      and with OpenMP on 2 threads; PySPH's generated code is compiled and cached
#      under the venv (HOME is pointed there), so nothing lands in ~/.pysph;
#   3. builds undex (cargo build --release) and runs
#      `target/release/undex bench sod --steps 1500 --threads 2 --json`;
#   4. prints both throughputs (particle-steps/s) and the ratio undex/PySPH.
#
# Not used by CI. Needs network access to PyPI, gcc/g++, python3.11, cargo.
#
# PYSPH_ARGS picks the PySPH variant (default below). With the paper's continuity
# density, PySPH's run collapses at the contact within 14 to 54 steps for
# hdx = 1.5 (first right particle's density goes below 0), so the default uses
# summation density with h = 1.5 x local spacing, which has undex's neighbour
# count at t = 0 and runs all 1500 steps. Example:
#   PYSPH_ARGS="--h-mode local --hdx 1.2" bench/peers/run_pysph_sod.sh
#
# Usage: bench/peers/run_pysph_sod.sh        (from anywhere; run time ~5 min first time)
set -euo pipefail

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
VENV="${PYSPH_VENV:-${TMPDIR:-/tmp}/undex-pysph-venv}"
PYTHON="${PYTHON:-python3.11}"
PYSPH_ARGS="${PYSPH_ARGS:---h-mode local --hdx 1.5 --density summation}"

# Pins that build PySPH 1.0b2 on Python 3.11 (Debian 12, gcc 12). PySPH's sdist
# cimports cyarray and Cython-compiles at metadata time, so its build needs these
# already installed, hence --no-build-isolation.
PINS=(setuptools==65.5.0 wheel cython==3.0.12 numpy==2.2.6 mako==1.4.3
      Beaker==1.14.1 pytools==2026.1.1 cyarray==1.2 compyle==0.9.1)

if ! command -v "$PYTHON" >/dev/null; then
    echo "error: $PYTHON not found (PySPH 1.0b2 was checked with Python 3.11)" >&2
    exit 1
fi

if [ ! -x "$VENV/bin/python" ] || ! "$VENV/bin/python" -c "import pysph" 2>/dev/null; then
    echo "== creating $VENV and building PySPH 1.0b2 (downloads from PyPI)"
    "$PYTHON" -m venv "$VENV"
    "$VENV/bin/pip" install -q "${PINS[@]}"
    "$VENV/bin/pip" install -q --no-build-isolation pysph==1.0b2
fi
"$VENV/bin/python" -c "import pysph; print('PySPH', pysph.__version__)"

mkdir -p "$VENV/home"
run_pysph() { # $1 = threads; prints the run's output, returns its status
    local omp=()
    [ "$1" -gt 1 ] && omp=(--openmp)
    # shellcheck disable=SC2086  # PYSPH_ARGS is a list of options
    HOME="$VENV/home" OMP_NUM_THREADS="$1" \
        "$VENV/bin/python" "$HERE/pysph_sod.py" $PYSPH_ARGS "${omp[@]}" 2>&1 |
        grep -v -e '^\*\*\*' -e 'Domain size has increased' -e 'Particles are probably'
}
rate_of() { sed -n 's/.*particle_steps_per_s = \([0-9.eE+-]*\).*/\1/p' <<<"$1"; }

# Best of REPEATS runs: on a small shared machine another process taking a core
# makes OpenMP's spinning barriers up to 10x slower (seen on a 2-core box).
best_rate() { # $1 = threads; sets BEST and ALL_OUT
    local out r; BEST=""; ALL_OUT=""
    for _ in $(seq "${REPEATS:-3}"); do
        out="$(run_pysph "$1" || true)"; ALL_OUT+="$out"$'\n'
        r="$(rate_of "$out")"
        echo "  run: $(grep -o 'wall_time_s.*' <<<"$out") $(grep -o 'L1.*' <<<"$out")"
        if [ -n "$r" ] && { [ -z "$BEST" ] || awk -v a="$r" -v b="$BEST" 'BEGIN { exit !(a > b) }'; }; then
            BEST="$r"
        fi
    done
    grep -v -e 'wall_time_s' <<<"$out"   # the last run's other lines (L1, stability)
}

echo "== PySPH, 1 thread (serial build), best of ${REPEATS:-3}"
best_rate 1; P1="$BEST"; OUTS="$ALL_OUT"
echo "== PySPH, 2 threads (OpenMP), best of ${REPEATS:-3}"
best_rate 2; P2="$BEST"; OUTS+="$ALL_OUT"
if grep -q "stable = False" <<<"$OUTS"; then
    echo "warning: a PySPH run went unstable and stopped early; its rate covers only" \
         "the steps it ran" >&2
fi

echo "== undex"
U=""
UNDEX="${CARGO_TARGET_DIR:-$ROOT/target}/release/undex"
if (cd "$ROOT" && cargo build --release -q); then
    if UJSON="$(cd "$ROOT" && "$UNDEX" bench sod --steps 1500 --threads 2 --json 2>/dev/null)"; then
        echo "$UJSON"
        U="$("$VENV/bin/python" -c '
import json, sys
d = json.loads(sys.stdin.read().strip().splitlines()[-1])
for k in ("particles", "steps", "wall_time_s", "particle_steps_per_s"):
    assert k in d, "missing key %s" % k
print("%.4e" % d["particle_steps_per_s"])' <<<"$UJSON" 2>/dev/null || true)"
        [ -n "$U" ] || echo "undex bench printed no usable JSON object (need keys" \
            "particles, steps, wall_time_s, particle_steps_per_s)" >&2
    else
        echo "undex has no working 'bench sod' subcommand yet" \
             "(target/release/undex bench sod --steps 1500 --threads 2 --json failed)" >&2
    fi
else
    echo "cargo build --release failed; skipping undex" >&2
fi

echo "== summary (particle-steps/s, N = 2880, 1500 steps; PySPH args: $PYSPH_ARGS)"
printf '  PySPH 1 thread : %s\n  PySPH 2 threads: %s\n  undex 2 threads: %s\n' \
    "${P1:-n/a}" "${P2:-n/a}" "${U:-n/a}"
if [ -n "$U" ]; then
    "$VENV/bin/python" - "$U" "${P1:-0}" "${P2:-0}" <<'EOF'
import sys
u, p1, p2 = (float(a) for a in sys.argv[1:])
for name, p in (("PySPH 2 threads", p2), ("PySPH 1 thread", p1)):
    if p > 0:
        print("  undex / %-15s = %.2f" % (name, u / p))
EOF
fi
