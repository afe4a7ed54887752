"""Solve ipmc3d's exported implicit stage with SciPy and compare.

Usage: python solve.py CASE_DIR [CASE_DIR ...] --json OUT.json

Each CASE_DIR holds A.mtx, b.f64, x_separable.f64, x_pcg_line.f64,
x_pcg_jacobi.f64 and meta.json written by
`cargo run --release --example peer_export`. The SciPy routes are those a
researcher without ipmc3d would write:

- SuperLU        as scipy.sparse.linalg.spsolve runs it (COLAMD), and with the
                 symmetric ordering (MMD_AT_PLUS_A, SymmetricMode); timed as splu:
                 setup = factor, solve = triangular solves (one step pays both, a
                 time stepper with a fixed matrix pays the solve only); in a child
                 process stopped after PEER_SUPERLU_TIMEOUT s
- cg             scipy.sparse.linalg.cg, no preconditioner
- cg_jacobi      cg with M = diag(A)^-1
All iterative solves stop at ||b - A x|| <= tol ||b|| (rtol = tol, atol = 0), the
same criterion as ipmc3d's PCG. Timings: best of 3 (1 if a run takes > 60 s).
"""

import argparse
import json
import multiprocessing as mp
import os
import sys
import tempfile
import time

import numpy as np
import scipy
import scipy.io
import scipy.sparse as sp
import scipy.sparse.linalg as spla

SPSOLVE_MAX = int(os.environ.get("PEER_SPSOLVE_MAX", "400000"))
SUPERLU_TIMEOUT = float(os.environ.get("PEER_SUPERLU_TIMEOUT", "150"))
# spsolve's own defaults (COLAMD), and the ordering SuperLU recommends for a
# symmetric, diagonally dominant matrix.
SUPERLU_ROUTES = [
    ("scipy spsolve (SuperLU, COLAMD)", {}),
    ("scipy splu (MMD_AT_PLUS_A, symmetric mode)",
     {"permc_spec": "MMD_AT_PLUS_A", "diag_pivot_thresh": 0.0, "options": {"SymmetricMode": True}}),
]


def _superlu_child(ac, b, kw, path, conn):
    t0 = time.perf_counter()
    lu = spla.splu(ac, **kw)
    t_f = time.perf_counter() - t0
    t_s, x = best(lambda: lu.solve(b))
    np.save(path, x)
    conn.send((t_f, t_s, int(lu.L.nnz + lu.U.nnz)))


def superlu(ac, b, kw, timeout):
    """SuperLU factor (timed once) + solve (best of 3) in a forked child, stopped
    after `timeout` s. spsolve(A, b) runs the same factorisation and solve."""
    ctx = mp.get_context("fork")
    parent, child = ctx.Pipe()
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "x.npy")
        p = ctx.Process(target=_superlu_child, args=(ac, b, kw, path, child))
        p.start()
        if not parent.poll(timeout):
            p.kill()
            p.join()
            return None
        t_f, t_s, fill = parent.recv()
        p.join()
        return t_f, t_s, fill, np.load(path)


def best(fn, reps=3, slow=60.0):
    t_best, out = float("inf"), None
    for i in range(reps):
        t0 = time.perf_counter()
        out = fn()
        t = time.perf_counter() - t0
        t_best = min(t_best, t)
        if t > slow:
            break
    return t_best, out


def load(d):
    meta = json.load(open(os.path.join(d, "meta.json")))
    t0 = time.perf_counter()
    a = scipy.io.mmread(os.path.join(d, "A.mtx")).tocsr()
    t_load = time.perf_counter() - t0

    def vec(name):
        return np.fromfile(os.path.join(d, name), dtype="<f8")

    xs = {k: vec(f"x_{k}.f64") for k in ("separable", "pcg_line", "pcg_jacobi")}
    return meta, a, vec("b.f64"), xs, t_load


def cg_run(a, b, tol, m=None):
    it = [0]

    def cb(_):
        it[0] += 1

    x, info = spla.cg(a, b, rtol=tol, atol=0.0, maxiter=100000, M=m, callback=cb)
    if info != 0:
        raise RuntimeError(f"cg info {info}")
    return x, it[0]


def solve_case(d):
    meta, a, b, xs, t_load = load(d)
    n, tol = meta["unknowns"], meta["tolerance"]
    assert a.shape == (n, n) and b.shape == (n,)
    bn = np.linalg.norm(b)
    ref = xs["separable"]
    scale = np.max(np.abs(ref))
    tim = meta["timings"]
    ip = {
        t: {
            "separable": tim[t]["separable_solve_s"],
            "separable_factor": tim[t]["separable_factor_s"],
            "pcg_line": tim[t]["pcg_line_solve_s"],
            "pcg_jacobi": tim[t]["pcg_jacobi_solve_s"],
        }
        for t in ("threads_1", "threads_2")
    }
    rows = []

    def add(method, setup, solve, x, iters=None, note=""):
        rows.append(
            {
                "method": method,
                "setup_s": setup,
                "solve_s": solve,
                "iterations": iters,
                "residual": float(np.linalg.norm(b - a @ x) / bn),
                "max_rel_diff_vs_separable": float(np.max(np.abs(x - ref)) / scale),
                "max_rel_diff_vs_pcg_line": float(np.max(np.abs(x - xs["pcg_line"])) / scale),
                "note": note,
            }
        )
        print(f"  {method}: setup {setup:.3g} s, solve {solve:.3g} s", flush=True)

    print(f"{meta['case']}: n = {n}, nnz = {a.nnz}, mmread {t_load:.1f} s", flush=True)
    for name, x in xs.items():
        # ipmc3d's own solutions, for the agreement column.
        rows.append(
            {
                "method": f"ipmc3d {name}",
                "setup_s": tim["threads_2"].get(
                    "separable_factor_s" if name == "separable" else f"{name}_setup_s"
                ),
                "solve_s": ip["threads_2"][name],
                "iterations": None if name == "separable" else tim["threads_2"][f"{name}_iterations"],
                "residual": float(np.linalg.norm(b - a @ x) / bn),
                "max_rel_diff_vs_separable": float(np.max(np.abs(x - ref)) / scale),
                "max_rel_diff_vs_pcg_line": float(np.max(np.abs(x - xs["pcg_line"])) / scale),
                "note": "2 rayon threads, measured in the exporting process",
            }
        )
    skipped = []
    if n <= SPSOLVE_MAX:
        ac = a.tocsc()
        for label, kw in SUPERLU_ROUTES:
            res = superlu(ac, b, kw, SUPERLU_TIMEOUT)
            if res is None:
                skipped.append(
                    f"{label}: factorisation did not finish within {SUPERLU_TIMEOUT:.0f} s "
                    f"(PEER_SUPERLU_TIMEOUT); stopped. Its time is > {SUPERLU_TIMEOUT:.0f} s."
                )
                rows.append({"method": label, "setup_s": None, "solve_s": None, "iterations": None,
                             "residual": None, "max_rel_diff_vs_separable": None,
                             "max_rel_diff_vs_pcg_line": None,
                             "note": f"factor > {SUPERLU_TIMEOUT:.0f} s (timeout)"})
                continue
            t_f, t_s, fill, x = res
            add(label, t_f, t_s, x, note=f"setup = factor (1 run), nnz(L+U) = {fill}")
    else:
        skipped.append(
            f"SuperLU not run: n = {n} > PEER_SPSOLVE_MAX = {SPSOLVE_MAX} "
            "(its fill on a 3D 7-point matrix grows much faster than n; see the 64^3 case)"
        )
    t, (x, it) = best(lambda: cg_run(a, b, tol))
    add("scipy cg", 0.0, t, x, it)
    t_m, m = best(lambda: sp.diags(1.0 / a.diagonal()).tocsr())
    t, (x, it) = best(lambda: cg_run(a, b, tol, m))
    add("scipy cg + jacobi", t_m, t, x, it)
    for r in rows:
        for tk in ("threads_1", "threads_2"):
            ok = r["solve_s"] is not None
            r[f"ratio_vs_separable_{tk}"] = r["solve_s"] / ip[tk]["separable"] if ok else None
            r[f"ratio_vs_pcg_line_{tk}"] = r["solve_s"] / ip[tk]["pcg_line"] if ok else None
    peers = [r for r in rows if r["method"].startswith("scipy") and r["solve_s"] is not None]
    one_step = min(peers, key=lambda r: r["setup_s"] + r["solve_s"])
    repeated = min(peers, key=lambda r: r["solve_s"])
    summary = {}
    for tk in ("threads_1", "threads_2"):
        sep1 = ip[tk]["separable"] + ip[tk]["separable_factor"]
        summary[tk] = {
            "best_scipy_one_step": one_step["method"],
            "best_scipy_one_step_s": one_step["setup_s"] + one_step["solve_s"],
            "ipmc3d_separable_one_step_s": sep1,
            "ratio_one_step": (one_step["setup_s"] + one_step["solve_s"]) / sep1,
            "best_scipy_repeated": repeated["method"],
            "best_scipy_repeated_s": repeated["solve_s"],
            "ipmc3d_separable_solve_s": ip[tk]["separable"],
            "ratio_repeated": repeated["solve_s"] / ip[tk]["separable"],
            "ratio_best_scipy_vs_pcg_line": repeated["solve_s"] / ip[tk]["pcg_line"],
        }
    return {"case": meta["case"], "meta": meta, "mmread_s": t_load, "rows": rows,
            "skipped": skipped, "summary": summary}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("cases", nargs="+")
    ap.add_argument("--json", required=True)
    args = ap.parse_args()
    out = {
        "python": sys.version.split()[0],
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "env": {k: os.environ.get(k) for k in ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE", "OMP_NUM_THREADS")},
        "cases": [solve_case(d) for d in args.cases],
    }
    try:
        from threadpoolctl import threadpool_info

        out["threadpools"] = threadpool_info()
    except ImportError:
        out["threadpools"] = "threadpoolctl not installed"
    with open(args.json, "w") as f:
        json.dump(out, f, indent=1)


if __name__ == "__main__":
    main()
