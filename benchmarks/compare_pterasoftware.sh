#!/usr/bin/env bash
# Side-by-side flapping-wing benchmark: papilio vs PteraSoftware 5.1, one after the other.
#
#   benchmarks/compare_pterasoftware.sh [NC NS STEPS]        (default 8 32 200)
#
# Runs benchmarks/flapping_wing.py with papilio's venv, then
# benchmarks/pterasoftware_flapping_wing.py with the peer's venv (outside this repo), prints
# both result lines and a final line
#
#   ratio peer_wall/papilio_wall=<x> CL_mean_rel_diff=<y> peer_cpu/papilio_cpu=<z>
#
# where CL_mean_rel_diff = (CL_peer - CL_papilio) / |CL_papilio| (signed) and the CPU ratio
# compares the CPU seconds of the two timed runs, all threads (robust to the machine's load
# only where neither program spins: see OMP_WAIT_POLICY below). Each result line carries the
# one-minute load average before and after its run: a wall ratio is valid only where the two
# are alike.
#
# Environment:
#   PTERA_PYTHON         the peer's python (default /work/ptera-venv/bin/python)
#   PAPILIO_PYTHON       papilio's python (default <repo>/.venv/bin/python)
#   PTERA_NUMBA_THREADS  NUMBA_NUM_THREADS for the peer only (default 3: its best setting on
#                        a 2-core machine, where its kernels use 3/4 of the Numba pool)
#   PTERA_WAKE           the peer's wake, free (default) or prescribed
#   PAPILIO_WAKE         papilio's wake, free (default) or rigid
#   PAPILIO_PRECISION    papilio's wake-convection arithmetic, double (default) or mixed
#   PAPILIO_SYMMETRY     none (default: both halves computed, as PteraSoftware does) or mirror
#                        (papilio computes the right half and reflects it)
#   PTERA_HISTORY        if set, the peer also writes t, CL, CDi of every step to this file
#   OMP_WAIT_POLICY      passed to both as set by the caller. papilio sets PASSIVE for itself
#                        when unset (papilio.threads: idle OpenMP workers sleep instead of
#                        spinning); the peer's Numba workers spin unless it is exported, which
#                        costs it much of its wall time on a loaded machine. Export
#                        OMP_WAIT_POLICY=PASSIVE for a like-for-like run on a shared machine.
# The peer's venv:
#   python3 -m venv /work/ptera-venv && /work/ptera-venv/bin/pip install pterasoftware==5.1.0
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/.." && pwd)"
nc="${1:-8}"
ns="${2:-32}"
steps="${3:-200}"
papilio_python="${PAPILIO_PYTHON:-$repo/.venv/bin/python}"
ptera_python="${PTERA_PYTHON:-/work/ptera-venv/bin/python}"
ptera_threads="${PTERA_NUMBA_THREADS:-3}"
ptera_wake="${PTERA_WAKE:-free}"
papilio_wake="${PAPILIO_WAKE:-free}"
papilio_precision="${PAPILIO_PRECISION:-double}"
papilio_symmetry="${PAPILIO_SYMMETRY:-none}"
ptera_extra=()
if [[ -n "${PTERA_HISTORY:-}" ]]; then
    ptera_extra=(--history "$PTERA_HISTORY")
fi

if [[ ! -x "$ptera_python" ]] || ! "$ptera_python" -c "import pterasoftware" 2>/dev/null; then
    cat >&2 <<EOF
compare_pterasoftware.sh: no PteraSoftware at PTERA_PYTHON=$ptera_python
Create its venv (outside this repository) with:
    python3 -m venv /work/ptera-venv && /work/ptera-venv/bin/pip install pterasoftware==5.1.0
or point PTERA_PYTHON at a python that has pterasoftware==5.1.0.
EOF
    exit 2
fi
if [[ ! -x "$papilio_python" ]]; then
    echo "compare_pterasoftware.sh: no papilio python at $papilio_python" >&2
    exit 2
fi

echo "# NC=$nc NS=$ns STEPS=$steps; peer NUMBA_NUM_THREADS=$ptera_threads," \
    "wakes papilio=$papilio_wake peer=$ptera_wake" >&2

ours="$("$papilio_python" "$here/flapping_wing.py" "$nc" "$ns" "$steps" --wake "$papilio_wake" \
    --precision "$papilio_precision" --symmetry "$papilio_symmetry" | tail -n 1)"
echo "$ours"
peer="$(NUMBA_NUM_THREADS="$ptera_threads" "$ptera_python" "$here/pterasoftware_flapping_wing.py" \
    "$nc" "$ns" "$steps" --wake "$ptera_wake" "${ptera_extra[@]}" | tail -n 1)"
echo "$peer"

field() { # field NAME LINE -> the value of NAME=... in LINE
    sed -n "s/.*[[:space:]]$1=\([^[:space:]]*\).*/\1/p" <<<"$2"
}
awk -v wp="$(field wall_s "$peer")" -v wo="$(field wall_s "$ours")" \
    -v cp="$(field CL_mean "$peer")" -v co="$(field CL_mean "$ours")" \
    -v up="$(field cpu_s "$peer")" -v uo="$(field cpu_s "$ours")" 'BEGIN {
    if (wo == "" || wp == "" || co == "" || cp == "") { print "compare_pterasoftware.sh: could not parse the result lines" > "/dev/stderr"; exit 1 }
    d = co < 0 ? -co : co
    cpu = (up != "" && uo != "" && uo > 0) ? sprintf(" peer_cpu/papilio_cpu=%.2f", up / uo) : ""
    printf "ratio peer_wall/papilio_wall=%.2f CL_mean_rel_diff=%+.4f%s\n", wp / wo, (cp - co) / d, cpu
}'
