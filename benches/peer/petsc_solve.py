"""Solve ipmc3d's exported implicit stage with PETSc (petsc4py) and compare.

Usage (2 MPI ranks, one per core; Debian's python and OpenMPI):

    mpirun -np 2 /usr/bin/python3 benches/peer/petsc_solve.py CASE_DIR [...] --json OUT.json

Each CASE_DIR holds A.petsc, b.petsc (PETSc binary, loaded and distributed by
MatLoad/VecLoad), x_separable.f64 and meta.json written by
`cargo run --release --example peer_export`. Configurations, the ones a PETSc
user would reach for on a symmetric positive definite 7-point matrix:

- cg_boomeramg   KSPCG + hypre BoomerAMG (strong threshold 0.5, hypre's advice for 3D)
- cg_gamg        KSPCG + PETSc GAMG (smoothed aggregation, defaults)
- cg_jacobi      KSPCG + point Jacobi
- cg_bjacobi_icc KSPCG + block Jacobi (one block per rank) with ICC(0)
- mumps_cholesky KSPPREONLY + Cholesky by MUMPS (ICNTL(23) caps its working
                 memory per rank, PEER_MUMPS_MB, default 2000 MB; a refusal is recorded)

Every iterative solve stops at ||b - A x|| <= tol ||b|| with the true
(unpreconditioned) residual norm, tol from meta.json (1e-10), x0 = 0: the same
rule as SciPy's cg (rtol, atol = 0) and ipmc3d's PCG. Setup (PCSetUp: the AMG
hierarchy, the factorisation) and solve are timed separately, each the best of
--reps, with a barrier before and after, as wall time of the slowest rank.
"""

import argparse
import json
import os
import sys
import time

import numpy as np
import petsc4py

petsc4py.init(sys.argv[:1])
from petsc4py import PETSc  # noqa: E402

COMM = PETSc.COMM_WORLD
MUMPS_MB = int(os.environ.get("PEER_MUMPS_MB", "2000"))
# Stop repeating a setup (or a solve) once its repetitions have taken this long [s].
BUDGET = float(os.environ.get("PEER_PETSC_BUDGET", "20"))


def log(*a):
    if COMM.rank == 0:
        print(*a, flush=True)


CONFIGS = [
    ("cg_boomeramg", "CG + hypre BoomerAMG",
     {"ksp_type": "cg", "pc_type": "hypre", "pc_hypre_type": "boomeramg",
      "pc_hypre_boomeramg_strong_threshold": "0.5"}),
    ("cg_gamg", "CG + PETSc GAMG", {"ksp_type": "cg", "pc_type": "gamg"}),
    ("cg_jacobi", "CG + Jacobi", {"ksp_type": "cg", "pc_type": "jacobi"}),
    ("cg_bjacobi_icc", "CG + block Jacobi ICC(0)",
     {"ksp_type": "cg", "pc_type": "bjacobi", "sub_pc_type": "icc"}),
    ("mumps_cholesky", "MUMPS Cholesky (direct)",
     {"ksp_type": "preonly", "pc_type": "cholesky", "pc_factor_mat_solver_type": "mumps",
      "mat_mumps_icntl_23": str(MUMPS_MB)}),
]


def timed(fn):
    COMM.barrier()
    t0 = time.perf_counter()
    out = fn()
    COMM.barrier()
    return time.perf_counter() - t0, out


def to_root(v):
    """The whole vector on rank 0 (None elsewhere)."""
    sc, v0 = PETSc.Scatter.toZero(v)
    sc.scatter(v, v0, False, PETSc.Scatter.Mode.FORWARD)
    return v0.getArray().copy() if COMM.rank == 0 else None


def make_ksp(a, opts, tol, prefix):
    o = PETSc.Options()
    for k, v in opts.items():
        o[prefix + k] = v
    ksp = PETSc.KSP().create(COMM)
    ksp.setOptionsPrefix(prefix)
    ksp.setOperators(a)
    ksp.setTolerances(rtol=tol, atol=0.0, max_it=100000)
    ksp.setFromOptions()
    if ksp.getType() == "cg":
        ksp.setNormType(PETSc.KSP.NormType.UNPRECONDITIONED)
    ksp.setInitialGuessNonzero(False)
    return ksp


def solve_case(d, reps, only, skip):
    meta = json.load(open(os.path.join(d, "meta.json")))
    tol = meta["tolerance"]
    t_load, a = timed(lambda: PETSc.Mat().load(PETSc.Viewer().createBinary(os.path.join(d, "A.petsc"), "r", comm=COMM)))
    a.setOption(PETSc.Mat.Option.SPD, True)
    b = PETSc.Vec().load(PETSc.Viewer().createBinary(os.path.join(d, "b.petsc"), "r", comm=COMM))
    bn = b.norm()
    ref = np.fromfile(os.path.join(d, "x_separable.f64"), dtype="<f8") if COMM.rank == 0 else None
    log(f"{meta['case']}: n = {a.getSize()[0]}, load {t_load:.2f} s, ranks {COMM.size}")
    rows = []
    for key, label, opts in CONFIGS:
        if only and key not in only:
            continue
        prefix = f"{key}_{meta['case']}_"
        row = {"config": f"{key}_np{COMM.size}", "method": f"petsc {label}, {COMM.size} rank{'s' if COMM.size > 1 else ''}",
               "ranks": COMM.size, "options": opts}
        if key in skip:
            row.update({"setup_s": None, "solve_s": None, "iterations": None, "residual": None,
                        "max_rel_diff_vs_separable": None, "note": "skipped in this round (--skip / --skip-graded)"})
            rows.append(row)
            continue
        ksp = None
        try:
            t_setup, t_solve = float("inf"), float("inf")
            x = a.createVecRight()
            spent = 0.0
            for r in range(reps):  # setups, each on a fresh KSP
                if ksp is not None:
                    ksp.destroy()
                ksp = make_ksp(a, opts, tol, prefix)
                ts, _ = timed(ksp.setUp)
                t_setup, spent = min(t_setup, ts), spent + ts
                if spent > BUDGET:
                    break
            spent = 0.0
            for _ in range(reps):  # solves with the last setup
                x.set(0.0)
                tv, _ = timed(lambda: ksp.solve(b, x))
                t_solve, spent = min(t_solve, tv), spent + tv
                if spent > BUDGET:
                    break
            reason = int(ksp.getConvergedReason())
            its = int(ksp.getIterationNumber())
            if reason < 0:
                raise RuntimeError(f"KSP diverged, reason {reason}")
            res = a.createVecLeft()
            a.mult(x, res)
            res.aypx(-1.0, b)
            xr = to_root(x)
            row.update({"setup_s": t_setup, "solve_s": t_solve, "iterations": its,
                        "converged_reason": reason, "residual": res.norm() / bn})
            if COMM.rank == 0:
                row["max_rel_diff_vs_separable"] = float(np.max(np.abs(xr - ref)) / np.max(np.abs(ref)))
            row["note"] = ""
            log(f"  {key}: setup {t_setup:.3g} s, solve {t_solve:.3g} s, it {its}, "
                f"res {row['residual']:.1e}, diff {row.get('max_rel_diff_vs_separable', 0):.1e}")
        except Exception as e:  # a refused factorisation (memory cap) is a result, not a crash
            if key.startswith("mumps") and ksp is not None:
                try:
                    f = ksp.getPC().getFactorMatrix()
                    e = f"{e}; MUMPS INFOG(1) = {f.getMumpsInfog(1)}, INFOG(2) = {f.getMumpsInfog(2)}"
                except Exception:
                    pass
            row.update({"setup_s": None, "solve_s": None, "iterations": None, "residual": None,
                        "max_rel_diff_vs_separable": None, "note": f"failed: {e}"})
            log(f"  {key}: failed: {e}")
        rows.append(row)
    return {"case": meta["case"], "unknowns": meta["unknowns"], "nnz": meta["nnz"],
            "tolerance": tol, "load_s": t_load, "rows": rows}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("cases", nargs="+")
    ap.add_argument("--json", required=True)
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--only", default="", help="comma-separated config keys")
    ap.add_argument("--skip", default="", help="comma-separated config keys, recorded as skipped")
    ap.add_argument("--skip-graded", default="", help="the same, on the graded case only")
    args = ap.parse_args()
    only = [k for k in args.only.split(",") if k]
    skip = [k for k in args.skip.split(",") if k]
    skip_graded = skip + [k for k in args.skip_graded.split(",") if k]
    v = PETSc.Sys.getVersion()
    out = {
        "petsc": ".".join(map(str, v)),
        "petsc4py": petsc4py.__version__,
        "python": sys.version.split()[0],
        "mpi_ranks": COMM.size,
        "external_packages": {p: bool(PETSc.Sys.hasExternalPackage(p))
                              for p in ("hypre", "mumps", "superlu_dist", "ml", "ptscotch")},
        "reps": args.reps,
        "cases": [solve_case(d, args.reps, only, skip_graded if 'graded' in d else skip) for d in args.cases],
    }
    if COMM.rank == 0:
        with open(args.json, "w") as f:
            json.dump(out, f, indent=1)


if __name__ == "__main__":
    main()
