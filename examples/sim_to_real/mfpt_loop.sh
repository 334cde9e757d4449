#!/bin/bash
# Sim-to-real on the MFPT rig, the whole loop from one command (docs/realism.md):
#   1. hertz sweep of the rig's twin (preset mfpt): 64 labelled inner/outer cases;
#   2. a classifier trained on them alone labels the 14 measured recordings: confusion matrix;
#   3. each recording against its simulated twin: the feature table, the factor-2 agreement and
#      the overlaid envelope spectra (docs/figures/realism_mfpt_envelopes.png).
#   examples/sim_to_real/mfpt_loop.sh [BUILD_DIR] [OUT_DIR]
# The recordings are read from ../shared/data/mfpt (relative to the repository); never copied.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
out=${2:-$root/out/mfpt}
py=/usr/bin/python3 # Debian's, with python3-numpy, -scipy, -h5py, -matplotlib (and -sklearn)
data="$root/../shared/data/mfpt"
if [ ! -d "$data" ]; then
  echo "mfpt_loop: no MFPT recordings at $data (docs/realism.md says where they come from)" >&2
  exit 2
fi
mkdir -p "$out"
[ -f "$build/python/hertz/realism.py" ] || make -C "$root" python BUILD="$build" >/dev/null
"$build/hertz" sweep "$here/mfpt_sweep.yaml" --out "$out/sweep" --jobs 2
PYTHONPATH="$build/python" "$py" "$here/mfpt_classify.py" "$out/sweep" --data "$data" --json "$out/classify.json"
PYTHONPATH="$build/python" "$py" "$here/realism.py" --data "$data" --build "$build" --json "$out/twins.json" \
  --figure "$root/docs/figures/realism_mfpt_envelopes.png" | tee "$out/twins.txt"
