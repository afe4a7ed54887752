#!/usr/bin/env bash
# Installs the PETSc peer: Debian's petsc4py (PETSc 3.18 with hypre, MUMPS,
# SuperLU_dist, OpenMPI) for the Debian python /usr/bin/python3, and prints what
# the PETSc build links. Idempotent; needs root (apt-get). See benches/peer/README.md.
set -euo pipefail
PY=/usr/bin/python3
# Without the -dev package no /usr/lib/petsc alternative exists; petsc4py.pth honours PETSC_DIR.
export PETSC_DIR=${PETSC_DIR:-/usr/lib/petscdir/petsc3.18/x86_64-linux-gnu-real}
if ! "$PY" -c 'import petsc4py, numpy, scipy, mpi4py' 2>/dev/null; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends python3-petsc4py python3-numpy python3-scipy \
    python3-mpi4py openmpi-bin python3-matplotlib >/dev/null
fi
"$PY" - <<'PY'
import petsc4py
petsc4py.init([])
from petsc4py import PETSc
v = PETSc.Sys.getVersion()
ext = {p: bool(PETSc.Sys.hasExternalPackage(p))
       for p in ("hypre", "mumps", "superlu", "superlu_dist", "ml", "metis", "parmetis", "scotch", "ptscotch")}
print("PETSc", ".".join(map(str, v)), "scalar", PETSc.ScalarType.__name__, "ext", ext)
PY
