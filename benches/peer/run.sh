#!/usr/bin/env bash
# Peer, side by side: ipmc3d vs SciPy and PETSc on the same exported implicit
# stage, vs FiPy on the 1D eigenmode problem at equal error; the separable
# stage's cost growth, the stage as a distributed PETSc DMDA program under
# mpirun, and 1 -> 2 thread scaling of the kernels. See benches/peer/README.md.
#
#   bash benches/peer/run.sh            # everything (~40-60 min on 2 shared cores)
#   PEER_SKIP_FIPY=1 bash benches/peer/run.sh   # keeps the previous run's FiPy section
#   PEER_FIPY_LONG=1 bash benches/peer/run.sh   # + the FiPy run that reaches 1e-4 (~6 min more)
#   PEER_ROUNDS=3                       # interleaved ipmc3d / PETSc rounds
#   PEER_SCALING_MAX=384                # largest cube edge of the cost-growth sweep (default 384)
#   PEER_REUSE=1                        # keep target/peer/data's export and scipy.json if present
#   PEER_MUMPS_GRADED=1                 # also try MUMPS on the 2.9 M graded matrix (fails at 2000 MB/rank)
#   PEER_PNP3D=1 bash benches/peer/run.sh       # ONLY the nonlinear 3D PNP cross-check (Pnp3d vs
#                                       # benches/peer/pnp3d_petsc.py, ~50 min on 2 loaded cores),
#                                       # then exit: writes the `pnp3d` key of results.json
#
# Needs root once for apt-get (benches/peer/setup_petsc.sh: Debian's petsc4py,
# OpenMPI, matplotlib). Writes results/peer/{results.json, README.md,
# scaling.png} and the generated peer block of benches/peer/README.md; the
# exported matrices (up to ~1 GB) stay in target/peer/data.
set -euo pipefail
cd "$(dirname "$0")/../.."
ROOT=$PWD
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$ROOT/target}"
VENV="$CARGO_TARGET_DIR/peer-venv"
DATA="$CARGO_TARGET_DIR/peer/data"
OUT="$ROOT/results/peer"
PY="${PEER_PYTHON:-python3.11}"
command -v "$PY" >/dev/null || PY=python3

# --- PEER_PNP3D: the nonlinear 3D PNP on PETSc against Pnp3d -----------------
# pnp3d_ref (benches/peer/pnp3d_ref.rs) exports every case and runs it through
# Pnp3d; pnp3d_petsc.py runs the same cases on PETSc (1 rank; gap_sine also on
# 2 ranks; two wider grids for the time and memory model); its `report`
# writes the `pnp3d` key of results/peer/results.json (other keys untouched).
if [ -n "${PEER_PNP3D:-}" ]; then
  bash benches/peer/setup_petsc.sh
  export PETSC_DIR="${PETSC_DIR:-/usr/lib/petscdir/petsc3.18/x86_64-linux-gnu-real}"
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
  P3="$CARGO_TARGET_DIR/peer/pnp3d"
  MPI=(env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE nice -n 5 mpirun --oversubscribe)
  PNP=(/usr/bin/python3 benches/peer/pnp3d_petsc.py)
  cargo build --release --locked --example pnp3d_ref
  REF="$CARGO_TARGET_DIR/release/examples/pnp3d_ref"
  mkdir -p "$P3" "$OUT"
  echo "== PNP 3D: ipmc3d ($(cut -d' ' -f1-3 /proc/loadavg))"
  nice -n 5 "$REF" --out "$P3"           # gap_sine 8/16/32 steps, steady cases (not gap_sine_layer)
  nice -n 5 "$REF" --out "$P3/l3" --case gap_sine --steps 64 --levels 1   # the fourth dt level
  echo "== PNP 3D: PETSc ($(cut -d' ' -f1-3 /proc/loadavg))"
  # The steric cases (steady_3v_steric, steady_3v_layer) run with the
  # unknown y = -ln(1 - nu c)/nu through the script's BDF2 (its defaults with nu > 0).
  for c in gap_sine steady_3v steady_3v_stern steady_3v_steric steady_3v_layer; do
    "${MPI[@]}" -np 1 "${PNP[@]}" "$P3/$c/case.json" --json "$P3/$c/petsc_np1.json" \
      || echo "pnp3d_petsc: $c did not finish (recorded as not converged)"
  done
  # The script's BDF2 against TS BDF2 on a case both run (unknown c), and np 2 on a steric case.
  "${MPI[@]}" -np 1 "${PNP[@]}" "$P3/steady_3v_stern/case.json" --json "$P3/steady_3v_stern/petsc_bdf2_np1.json" \
    --stepper bdf2
  "${MPI[@]}" -np 2 "${PNP[@]}" "$P3/steady_3v_layer/case.json" --json "$P3/steady_3v_layer/petsc_np2.json"
  "${MPI[@]}" -np 1 "${PNP[@]}" "$P3/l3/gap_sine/case.json" --json "$P3/l3/gap_sine/petsc_np1.json"
  "${MPI[@]}" -np 2 "${PNP[@]}" "$P3/gap_sine/case.json" --json "$P3/gap_sine/petsc_np2.json" --levels 0,1
  for g in "128 8 32" "256 8 32"; do
    "$REF" --out "$P3" --case scale --grid $g --steps 3 --export-only
    s="$P3/scale_${g// /x}"
    for n in 1 2; do
      "${MPI[@]}" -np "$n" "${PNP[@]}" "$s/case.json" --json "$s/petsc_np$n.json"
    done
  done
  /usr/bin/python3 benches/peer/pnp3d_petsc.py report "$P3" "$OUT/results.json"
  exit 0
fi

if [ ! -x "$VENV/bin/python" ]; then
  "$PY" -m venv "$VENV"
fi
"$VENV/bin/pip" install -q --disable-pip-version-check -r benches/peer/requirements.txt
bash benches/peer/setup_petsc.sh
export PETSC_DIR="${PETSC_DIR:-/usr/lib/petscdir/petsc3.18/x86_64-linux-gnu-real}"
# mpirun refuses root without these; one rank per core, no OpenMP inside a rank.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
MPIRUN=(env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE mpirun -np 2 /usr/bin/python3)
MPIRUN1=(env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE mpirun -np 1 /usr/bin/python3)
ROUNDS="${PEER_ROUNDS:-3}"

mkdir -p "$DATA" "$OUT"
LOAD_START=$(cut -d' ' -f1-3 /proc/loadavg)
# peer_export and peer_cost are benches/peer/peer_*.rs, declared as examples in Cargo.toml.
cargo build --release --locked --example peer_export --example peer_cost
EXP="$CARGO_TARGET_DIR/release/examples/peer_export"
COST="$CARGO_TARGET_DIR/release/examples/peer_cost"
# OPENBLAS_CORETYPE / OPENBLAS_L2_SIZE, where this workplace sets them, slow a
# current numpy: unset both for the timed Python runs only.
PYRUN=(env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE "$VENV/bin/python")
if [ -n "${PEER_REUSE:-}" ] && [ -f "$DATA/scipy.json" ] && [ -f "$DATA/graded_256x64x181/A.petsc" ]; then
  echo "PEER_REUSE: keeping the export and scipy.json in $DATA"
else
  "$EXP" --out "$DATA" --grid 32 32 32       # uniform 32^3 unit box (29 791): SuperLU finishes
  "$EXP" --out "$DATA"                       # uniform 64^3 unit box (250 047 unknowns)
  "$EXP" --out "$DATA" --graded              # Table 1 box, 256x64x181 tanh (2 891 700 unknowns)
  "$EXP" --out "$DATA/sweep" --sweep1d       # 1D eigenmode, ipmc3d side

  "${PYRUN[@]}" benches/peer/solve.py "$DATA/uniform_32x32x32" "$DATA/uniform_64x64x64" "$DATA/graded_256x64x181" \
    --json "$DATA/scipy.json"
  if [ -z "${PEER_SKIP_FIPY:-}" ]; then
    "${PYRUN[@]}" benches/peer/fipy1d.py --cn "$DATA/sweep/sweep1d.json" --json "$DATA/fipy.json"
  fi
fi

# PETSc against ipmc3d, interleaved: each round times ipmc3d's separable stage
# (best of 5, 2 threads) and then every PETSc configuration (2 ranks) on the
# same three matrices, so both see the same machine load.
CASES=("$DATA/uniform_32x32x32" "$DATA/uniform_64x64x64" "$DATA/graded_256x64x181")
PETSC_ROUNDS=() IPMC_ROUNDS=()
for k in $(seq 1 "$ROUNDS"); do
  echo "== round $k/$ROUNDS ($(cut -d' ' -f1-3 /proc/loadavg))"
  : > "$DATA/ipmc3d_round$k.jsonl"
  "$EXP" --out "$DATA" --grid 32 32 32 --time-only >> "$DATA/ipmc3d_round$k.jsonl"
  "$EXP" --out "$DATA" --time-only >> "$DATA/ipmc3d_round$k.jsonl"
  "$EXP" --out "$DATA" --graded --time-only >> "$DATA/ipmc3d_round$k.jsonl"
  cat "$DATA/ipmc3d_round$k.jsonl"
  # GAMG and MUMPS take minutes here and are nowhere near the fastest: round 1 only.
  SKIP=""; [ "$k" -gt 1 ] && SKIP="cg_gamg,mumps_cholesky"
  SKIPG="$SKIP"; [ -z "${PEER_MUMPS_GRADED:-}" ] && SKIPG="$SKIP,mumps_cholesky"
  "${MPIRUN[@]}" benches/peer/petsc_solve.py "${CASES[@]}" --json "$DATA/petsc_round${k}_np2.json" \
    --skip "$SKIP" --skip-graded "$SKIPG"
  # One rank as well: on a loaded machine two ranks wait for each other's time slices.
  "${MPIRUN1[@]}" benches/peer/petsc_solve.py "${CASES[@]}" --json "$DATA/petsc_round${k}_np1.json" \
    --skip "$SKIP" --skip-graded "$SKIPG"
  PETSC_ROUNDS+=("$DATA/petsc_round${k}_np2.json" "$DATA/petsc_round${k}_np1.json")
  IPMC_ROUNDS+=("$DATA/ipmc3d_round$k.jsonl" "$DATA/ipmc3d_round$k.jsonl")
done

# Cost growth of the separable stage, the DMDA program, 1 -> 2 thread kernels.
"$COST" scaling --max-cells "${PEER_SCALING_MAX:-384}" --mem-gib 6 > "$DATA/scaling.json"
"${MPIRUN[@]}" benches/peer/petsc_dmda.py "$DATA/uniform_64x64x64" "$DATA/graded_256x64x181" --json "$DATA/mpi.json"
"$COST" kernels --rounds 3 > "$DATA/kernels.json"
LOAD_END=$(cut -d' ' -f1-3 /proc/loadavg)

"${PYRUN[@]}" benches/peer/report.py --scipy "$DATA/scipy.json" \
  ${PEER_SKIP_FIPY:+--no-fipy} --fipy "$DATA/fipy.json" --previous "$OUT/results.json" \
  --petsc-rounds "${PETSC_ROUNDS[@]}" --ipmc3d-rounds "${IPMC_ROUNDS[@]}" \
  --scaling "$DATA/scaling.json" --mpi "$DATA/mpi.json" --kernels "$DATA/kernels.json" \
  --nproc "$(nproc --all)" --lscpu "$(lscpu | head -n 15)" --date "$(date -u +%Y-%m-%dT%H:%MZ)" \
  --load "start $LOAD_START / end $LOAD_END" --commit "$(git rev-parse --short HEAD)" \
  --out "$OUT"
/usr/bin/python3 benches/peer/petsc_report.py plot "$OUT/results.json" "$OUT/scaling.png"
/usr/bin/python3 benches/peer/petsc_report.py readme "$OUT/results.json" benches/peer/README.md
cat "$OUT/README.md"
