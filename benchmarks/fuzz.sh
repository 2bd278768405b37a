#!/usr/bin/env bash
# Coverage-guided fuzzing (atheris, through the Python bindings) for N inputs of the
# scenario parser, the waypoint readers and the evaluation, and of the flight side: vehicle
# profiles and their flights, flight options, LCM messages and the simulator server, the
# exports, the bench options (tests/fuzz/harness.py). Prints inputs tried, crashes, hangs
# (> 5 s) and the coverage gained over the seed corpus (tests/fuzz/corpus/). Findings are
# kept in build/fuzz/findings/; copy real ones to tests/fuzz/crashes/, where they become
# regression tests. Exit 1 when anything was found.
#
#   bash benchmarks/fuzz.sh 1000000            # about an hour on one core
#   nice -n 19 bash benchmarks/fuzz.sh 100000 --seed 7
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 1 ] || { echo "usage: benchmarks/fuzz.sh N [--seed S] [--json]" >&2; exit 2; }
PY=${PYTHON:-.venv/bin/python}
exec "$PY" tests/fuzz/run_fuzz.py "$@"
