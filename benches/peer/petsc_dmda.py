"""The same finite-volume stage as a distributed PETSc program (DMDA), for
`mpirun -np P`.

Usage:

    mpirun -np 2 /usr/bin/python3 benches/peer/petsc_dmda.py CASE_DIR [...] --json OUT.json

Reads only the grid of CASE_DIR/axes.json (per axis the dual-cell lengths V_i
and the face coefficients c_{i+1/2} = 1/(x_{i+1} - x_i)), α, β and the
right-hand side b.f64 written by `peer_export`; it does NOT read the exported
matrix. A DMDA over the unknown (interior) nodes distributes the grid over the
ranks; each rank assembles its own rows of

    A = M(αI − βL):  diag = α V_x V_y V_z + β Σ_faces w,   off-diagonal = −β w,
    w = c_face · (area of the dual face), e.g. w_{x±} = c_{i±1/2} V_y V_z,

with Dirichlet neighbours dropped (homogeneous boundary values), as
`ipmc3d::linalg::assemble` does. CG + hypre BoomerAMG solves to
‖b − Ax‖ ≤ 10⁻¹² ‖b‖ (true residual), and the solution is compared with
ipmc3d's separable one (x_separable.f64) in the relative max norm
max|x − x_sep| / max|x_sep|.

DMDA axis order: PETSc's DMDA index i runs fastest, ipmc3d's z does, so the
DMDA sizes are (m_z, m_y, m_x) and its natural ordering equals the row order
of the exported arrays (x slowest, z fastest).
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
from mpi4py import MPI  # noqa: E402

COMM = PETSc.COMM_WORLD
TOL = 1e-12


def log(*a):
    if COMM.rank == 0:
        print(*a, flush=True)


def run_case(d):
    COMM.barrier()
    t_start = time.perf_counter()
    ax = json.load(open(os.path.join(d, "axes.json")))
    alpha, beta = ax["alpha"], ax["beta"]
    # Unknowns: interior nodes 1..n-1 of each axis (Dirichlet on every face).
    vol = [np.asarray(a["volumes"])[1:-1] for a in ax["axes"]]
    face = [np.asarray(a["faces"]) for a in ax["axes"]]  # face[i] between node i and i+1
    mx, my, mz = (len(v) for v in vol)
    da = PETSc.DMDA().create(dim=3, sizes=(mz, my, mx), dof=1, stencil_width=1,
                             stencil_type=PETSc.DMDA.StencilType.STAR, comm=COMM)
    (i0, i1), (j0, j1), (k0, k1) = da.getRanges()  # DMDA (i, j, k) = ipmc3d (z, y, x)
    # Local box, ipmc3d unknown indices r (x), q (y), p (z), broadcast as [r, q, p].
    r = np.arange(k0, k1)[:, None, None]
    q = np.arange(j0, j1)[None, :, None]
    p = np.arange(i0, i1)[None, None, :]
    vx, vy, vz = vol[0][r], vol[1][q], vol[2][p]
    # Node index = unknown index + 1; the face below node n is face[n - 1], above face[n].
    wxm, wxp = face[0][r] * vy * vz, face[0][r + 1] * vy * vz
    wym, wyp = face[1][q] * vx * vz, face[1][q + 1] * vx * vz
    wzm, wzp = face[2][p] * vx * vy, face[2][p + 1] * vx * vy
    shape = (k1 - k0, j1 - j0, i1 - i0)
    full = lambda a: np.broadcast_to(a, shape).ravel()  # noqa: E731
    diag = full(alpha * vx * vy * vz + beta * (wxm + wxp + wym + wyp + wzm + wzp))
    rr, qq, pp = (full(np.broadcast_to(a, shape)) for a in (r, q, p))
    nat = lambda a, b, c: c + mz * (b + my * a)  # noqa: E731
    rows_nat = nat(rr, qq, pp)
    cols, vals = [rows_nat], [diag]
    mask = [np.ones_like(rows_nat, dtype=bool)]
    for (dr, dq, dp), w in (((-1, 0, 0), wxm), ((1, 0, 0), wxp), ((0, -1, 0), wym),
                            ((0, 1, 0), wyp), ((0, 0, -1), wzm), ((0, 0, 1), wzp)):
        a2, b2, c2 = rr + dr, qq + dq, pp + dp
        inside = (a2 >= 0) & (a2 < mx) & (b2 >= 0) & (b2 < my) & (c2 >= 0) & (c2 < mz)
        cols.append(np.where(inside, nat(np.clip(a2, 0, mx - 1), np.clip(b2, 0, my - 1),
                                         np.clip(c2, 0, mz - 1)), 0))
        vals.append(-beta * full(w))
        mask.append(inside)
    cols, vals, mask = np.stack(cols, 1), np.stack(vals, 1), np.stack(mask, 1)
    # Natural → PETSc (DMDA) numbering of the columns; local rows are the box, contiguous.
    ao = da.getAO()
    petsc_cols = ao.app2petsc(cols[mask].astype(PETSc.IntType))
    counts = mask.sum(1)
    indptr = np.concatenate([[0], np.cumsum(counts)]).astype(PETSc.IntType)
    nloc = rows_nat.size
    n = mx * my * mz
    a = PETSc.Mat().createAIJ(size=((nloc, n), (nloc, n)),
                              csr=(indptr, petsc_cols, vals[mask]), comm=COMM)
    a.assemble()
    a.setOption(PETSc.Mat.Option.SPD, True)
    b = da.createGlobalVec()
    bfull = np.fromfile(os.path.join(d, "b.f64"), dtype="<f8").reshape(mx, my, mz)
    b.setArray(bfull[k0:k1, j0:j1, i0:i1].ravel())
    COMM.barrier()
    t_asm = time.perf_counter() - t_start
    ksp = PETSc.KSP().create(COMM)
    ksp.setOperators(a)
    ksp.setType("cg")
    ksp.getPC().setType("hypre")
    o = PETSc.Options()
    o["pc_hypre_type"] = "boomeramg"
    o["pc_hypre_boomeramg_strong_threshold"] = "0.5"
    ksp.setTolerances(rtol=TOL, atol=0.0, max_it=10000)
    ksp.setFromOptions()
    ksp.setNormType(PETSc.KSP.NormType.UNPRECONDITIONED)
    x = da.createGlobalVec()
    COMM.barrier()
    t0 = time.perf_counter()
    ksp.setUp()
    COMM.barrier()
    t_setup = time.perf_counter() - t0
    t0 = time.perf_counter()
    ksp.solve(b, x)
    COMM.barrier()
    t_solve = time.perf_counter() - t0
    t_total = time.perf_counter() - t_start
    res = a.createVecLeft()
    a.mult(x, res)
    res.aypx(-1.0, b)
    rel_res = res.norm() / b.norm()
    ref = np.fromfile(os.path.join(d, "x_separable.f64"), dtype="<f8").reshape(mx, my, mz)
    local_diff = float(np.max(np.abs(x.getArray() - ref[k0:k1, j0:j1, i0:i1].ravel())))
    mpi = COMM.tompi4py()
    diff = mpi.allreduce(local_diff, op=MPI.MAX)
    agrees = diff / float(np.max(np.abs(ref)))
    out = {
        "case": os.path.basename(os.path.normpath(d)), "unknowns": n, "np": COMM.size,
        "dmda_sizes": [mz, my, mx], "local_rows": mpi.allgather(nloc),
        "solver": "CG + hypre BoomerAMG (strong threshold 0.5)", "tolerance": TOL,
        "iterations": int(ksp.getIterationNumber()), "converged_reason": int(ksp.getConvergedReason()),
        "residual": rel_res, "agrees_to": agrees,
        "assemble_s": t_asm, "setup_s": t_setup, "solve_s": t_solve, "seconds": t_total,
    }
    log(f"  {out['case']}: np {COMM.size}, assemble {t_asm:.2f} s, setup {t_setup:.2f} s, "
        f"solve {t_solve:.2f} s ({out['iterations']} it), residual {rel_res:.1e}, agrees to {agrees:.1e}")
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("cases", nargs="+")
    ap.add_argument("--json", required=True)
    args = ap.parse_args()
    cases = [run_case(d) for d in args.cases]
    out = {
        "np": COMM.size,
        "agrees_to": max(c["agrees_to"] for c in cases),
        "seconds": sum(c["seconds"] for c in cases),
        "what": "petsc4py DMDA program assembling the stage from the grid itself; "
                "agrees_to = max over cases of max|x - x_separable| / max|x_separable|; "
                "seconds = wall time of all cases (assembly + AMG setup + solve)",
        "petsc": ".".join(map(str, PETSc.Sys.getVersion())),
        "cases": cases,
    }
    if COMM.rank == 0:
        with open(args.json, "w") as f:
            json.dump(out, f, indent=1)


if __name__ == "__main__":
    main()
