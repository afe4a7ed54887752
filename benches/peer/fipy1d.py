"""FiPy on the 1D eigenmode problem, compared with ipmc3d at equal error.

Usage: python fipy1d.py SWEEP1D_JSON --json OUT.json

Problem (the same as `peer_export --sweep1d`, which wrote SWEEP1D_JSON):
    psi_t = d psi_xx - K psi on [-h, h], psi(-h) = psi(h) = 0,
    psi(x, 0) = sin(k (x + h)), k = pi / 2h,
    exact psi = exp(-(d k^2 + K) t) sin(k (x + h)),   d = 1, K = 1, h = 1/2, t_end = 0.1.
Error: max over cell centres |psi - exact| / exp(-(d k^2 + K) t_end).

FiPy routes:
- fipy_be   the documented form TransientTerm() == DiffusionTerm(d) - ImplicitSourceTerm(K)
            (backward Euler, FiPy's only built-in time discretisation);
- fipy_cn   Crank-Nicolson written by hand from the same terms:
            TransientTerm() == 1/2 (DiffusionTerm(d) - ImplicitSourceTerm(K))
                             + 1/2 (ExplicitDiffusionTerm(d) - K psi_old).
Each run times the whole solve (mesh, variable, all steps), best of 3 (1 when > 5 s).
fipy_cn is kept as a diagnostic (`--cn`): its explicit half loses an order at the
Dirichlet faces (error ~ 1/nx), so it is not in the timed sweep.
For each target error the cheapest configuration of each method that reaches it is
compared (time ratio FiPy / ipmc3d).
"""

import argparse
import json
import os
import sys
import time

os.environ.setdefault("FIPY_SOLVERS", "scipy")

import numpy as np  # noqa: E402
import fipy  # noqa: E402
from fipy import (  # noqa: E402
    CellVariable,
    DiffusionTerm,
    ExplicitDiffusionTerm,
    Grid1D,
    ImplicitSourceTerm,
    TransientTerm,
)

D, K, H, T_END = 1.0, 1.0, 0.5, 0.1
KW = np.pi / (2 * H)
SIGMA = D * KW**2 + K
TARGETS = [1e-2, 1e-3, 1e-4, 1e-5]
BUDGET_S = float(os.environ.get("PEER_FIPY_BUDGET", "200"))


def run(nx, steps, scheme):
    mesh = Grid1D(nx=nx, Lx=2 * H)
    xc = np.asarray(mesh.cellCenters[0]) - H
    psi = CellVariable(mesh=mesh, value=np.sin(KW * (xc + H)), hasOld=(scheme == "cn"))
    psi.constrain(0.0, mesh.facesLeft)
    psi.constrain(0.0, mesh.facesRight)
    if scheme == "be":
        eq = TransientTerm() == DiffusionTerm(coeff=D) - ImplicitSourceTerm(coeff=K)
    else:
        eq = TransientTerm() == 0.5 * (DiffusionTerm(coeff=D) - ImplicitSourceTerm(coeff=K)) + 0.5 * (
            ExplicitDiffusionTerm(coeff=D) - K * psi.old
        )
    dt = T_END / steps
    for _ in range(steps):
        if scheme == "cn":
            psi.updateOld()
        eq.solve(var=psi, dt=dt)
    exact = np.exp(-SIGMA * T_END) * np.sin(KW * (xc + H))
    return float(np.max(np.abs(np.asarray(psi.value) - exact)) / np.exp(-SIGMA * T_END))


def timed(nx, steps, scheme):
    t_best, err = float("inf"), None
    for _ in range(3):
        t0 = time.perf_counter()
        err = run(nx, steps, scheme)
        t = time.perf_counter() - t0
        t_best = min(t_best, t)
        if t > 5.0:
            break
    return t_best, err


def sweep(scheme, pairs, spent):
    rows = []
    for nx, steps in pairs:
        if spent[0] > BUDGET_S:
            print(f"  budget {BUDGET_S:.0f} s spent: skipping nx {nx} steps {steps}", flush=True)
            continue
        t, err = timed(nx, steps, scheme)
        spent[0] += t
        rows.append({"nx": nx, "steps": steps, "rel_max_error": err, "seconds": t})
        print(f"  fipy_{scheme} nx {nx} steps {steps}: err {err:.3e}, {t:.3f} s", flush=True)
    return rows


# Backward Euler's error here is ~0.6/steps (time) + ~0.8/nx^2 (space): the pairs
# follow steps ~ nx^2 (balanced) with one cheaper neighbour each, cheapest first.
# The last pair (~6 min alone) reaches 1e-4; it runs with PEER_FIPY_LONG=1 only.
BE_PAIRS = [(16, 64), (16, 256), (32, 256), (32, 1024), (64, 1024), (64, 4096)]
if os.environ.get("PEER_FIPY_LONG"):
    BE_PAIRS.append((128, 16384))


def cheapest(rows, target):
    """The fastest run that reaches `target` robustly: it and every run of the sweep
    with at least as many cells and steps have error <= target. Space and time errors
    of TR-BDF2 have opposite signs on this mode, so single runs can cancel by luck;
    refining from a lucky run raises the error again and the rule rejects it."""

    def robust(r):
        return all(
            q["rel_max_error"] <= target
            for q in rows
            if q["nx"] >= r["nx"] and q["steps"] >= r["steps"]
        )

    ok = [r for r in rows if robust(r)]
    return min(ok, key=lambda r: r["seconds"]) if ok else None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("sweep1d")
    ap.add_argument("--json", required=True)
    ap.add_argument("--cn", action="store_true", help="also run the Crank-Nicolson diagnostic")
    args = ap.parse_args()
    ours = json.load(open(args.sweep1d))
    for key, want in (("d", D), ("K", K), ("h", H), ("t_end", T_END)):
        if abs(ours[key] - want) > 1e-12 * max(1.0, abs(want)):
            sys.exit(f"sweep1d.json {key} = {ours[key]} differs from {want}")
    spent = [0.0]
    methods = {
        "ipmc3d_trbdf2": ours["rows"],
        "fipy_be": sweep("be", BE_PAIRS, spent),
    }
    cn = []
    if args.cn:
        for nx in (16, 32, 64):
            err = run(nx, 64, "cn")
            cn.append({"nx": nx, "steps": 64, "rel_max_error": err})
            print(f"  fipy_cn nx {nx} steps 64: err {err:.3e}", flush=True)
    # Error model of the FiPy runs, err ~ a/steps + b/nx^2 (least squares), for a
    # lower bound on targets the sweep did not reach: time error alone needs
    # steps >= a/target, each at least the cheapest measured cost per step.
    be = methods["fipy_be"]
    fit = None
    if len(be) >= 2:
        m = np.array([[1.0 / r["steps"], 1.0 / r["nx"] ** 2] for r in be])
        e = np.array([r["rel_max_error"] for r in be])
        (a_t, b_x), *_ = np.linalg.lstsq(m, e, rcond=None)
        per_step = min(r["seconds"] / r["steps"] for r in be)
        fit = {"a_time": float(a_t), "b_space": float(b_x), "min_seconds_per_step": per_step}
    comparison = []
    for target in TARGETS:
        row = {"target": target}
        for m, rows in methods.items():
            row[m] = cheapest(rows, target)
        ip = row["ipmc3d_trbdf2"]
        for m in ("fipy_be",):
            row[f"ratio_{m}"] = row[m]["seconds"] / ip["seconds"] if (row[m] and ip) else None
        if row["fipy_be"] is None and fit and ip and fit["a_time"] > 0:
            lb = fit["a_time"] / target * fit["min_seconds_per_step"]
            row["fipy_be_lower_bound_s"] = lb
            row["ratio_fipy_be_lower_bound"] = lb / ip["seconds"]
        comparison.append(row)
    solver = type(fipy.solvers.DefaultSolver()).__name__ if hasattr(fipy.solvers, "DefaultSolver") else "?"
    out = {
        "fipy": fipy.__version__,
        "fipy_solvers": os.environ["FIPY_SOLVERS"],
        "fipy_default_solver": solver,
        "problem": ours["problem"],
        "ipmc3d_method": ours["method"],
        "methods": methods,
        "comparison": comparison,
        "cn_diagnostic": cn,
        "fipy_be_error_model": fit,
        "fipy_seconds_spent": spent[0],
    }
    with open(args.json, "w") as f:
        json.dump(out, f, indent=1)


if __name__ == "__main__":
    main()
