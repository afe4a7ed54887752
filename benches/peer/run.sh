#!/usr/bin/env bash
# Peer, side by side: ipmc3d vs SciPy on the same exported implicit stage, and
# vs FiPy on the 1D eigenmode problem at equal error. See benches/peer/README.md.
#
#   bash benches/peer/run.sh            # everything (~10-15 min on 2 cores)
#   PEER_SKIP_FIPY=1 bash benches/peer/run.sh
#   PEER_FIPY_LONG=1 bash benches/peer/run.sh   # + the FiPy run that reaches 1e-4 (~6 min more)
#
# Writes results/peer/results.json and results/peer/README.md; the exported
# matrices (up to ~0.5 GB) stay in target/peer/data.
set -euo pipefail
cd "$(dirname "$0")/../.."
ROOT=$PWD
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$ROOT/target}"
VENV="$CARGO_TARGET_DIR/peer-venv"
DATA="$CARGO_TARGET_DIR/peer/data"
OUT="$ROOT/results/peer"
PY="${PEER_PYTHON:-python3.11}"
command -v "$PY" >/dev/null || PY=python3

if [ ! -x "$VENV/bin/python" ]; then
  "$PY" -m venv "$VENV"
fi
"$VENV/bin/pip" install -q --disable-pip-version-check -r benches/peer/requirements.txt

mkdir -p "$DATA" "$OUT"
LOAD_START=$(cut -d' ' -f1-3 /proc/loadavg)
cargo build --release --example peer_export
EXP="$CARGO_TARGET_DIR/release/examples/peer_export"
"$EXP" --out "$DATA" --grid 32 32 32       # uniform 32^3 unit box (29 791): SuperLU finishes
"$EXP" --out "$DATA"                       # uniform 64^3 unit box (250 047 unknowns)
"$EXP" --out "$DATA" --graded              # Table 1 box, 256x64x181 tanh (2 891 700 unknowns)
"$EXP" --out "$DATA/sweep" --sweep1d       # 1D eigenmode, ipmc3d side

# OPENBLAS_CORETYPE / OPENBLAS_L2_SIZE, where this workplace sets them, slow a
# current numpy: unset both for the timed Python runs only.
PYRUN=(env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE "$VENV/bin/python")
"${PYRUN[@]}" benches/peer/solve.py "$DATA/uniform_32x32x32" "$DATA/uniform_64x64x64" "$DATA/graded_256x64x181" \
  --json "$DATA/scipy.json"
if [ -z "${PEER_SKIP_FIPY:-}" ]; then
  "${PYRUN[@]}" benches/peer/fipy1d.py --cn "$DATA/sweep/sweep1d.json" --json "$DATA/fipy.json"
fi
LOAD_END=$(cut -d' ' -f1-3 /proc/loadavg)

"${PYRUN[@]}" benches/peer/report.py --scipy "$DATA/scipy.json" \
  ${PEER_SKIP_FIPY:+--no-fipy} --fipy "$DATA/fipy.json" \
  --nproc "$(nproc)" --lscpu "$(lscpu | head -n 15)" --date "$(date -u +%Y-%m-%dT%H:%MZ)" \
  --load "start $LOAD_START / end $LOAD_END" --commit "$(git rev-parse --short HEAD)" \
  --out "$OUT"
cat "$OUT/README.md"
