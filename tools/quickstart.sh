#!/usr/bin/env bash
# The README's main job: installs the Debian dependencies if missing, builds, runs the small
# default study studies/quick.json on the CPU (minutes) and draws its figures.
# Output: results/quick.h5 and results/quick_plots/. Re-running resumes (nothing is recomputed).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/deps.sh
bash tools/build.sh
mkdir -p results
run_quick() { ./build/troutsweep run studies/quick.json --backend cpu --out results/quick.h5 2> >(tee results/.quick_stderr >&2); }
if ! run_quick; then
  sleep 0.2  # let tee finish
  # results of an older studies/quick.json or troutsweep version: keep them aside
  # under a dated name and start over, instead of failing or overwriting them
  if grep -q -E "holds the results of a different study|was started by troutsweep" results/.quick_stderr; then
    stamp="$(date +%Y%m%d-%H%M%S)"
    for f in results/quick.h5 results/quick.h5.journal; do
      [ -e "$f" ] && mv "$f" "results/quick.previous-$stamp${f#results/quick}"
    done
    echo "quickstart: results/quick.h5 came from an older studies/quick.json or troutsweep; moved to results/quick.previous-$stamp.h5, starting over" >&2
    run_quick
  else
    exit 1
  fi
fi
rm -f results/.quick_stderr
./build/troutsweep status results/quick.h5
# the study asks for its figures (outputs/plots): results/quick_plots/, drawn at the end of the run
