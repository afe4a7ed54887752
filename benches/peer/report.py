"""Merge the SciPy, FiPy and PETSc results, the cost growth, the MPI run and the
thread scaling into results/peer/{results.json, README.md}."""

import argparse
import json
import os
import statistics

import petsc_report

TARGET = 20.0


def g(v, fmt="{:.3g}"):
    return "-" if v is None else fmt.format(v)


def scipy_section(sc):
    out = []
    for c in sc["cases"]:
        m = c["meta"]
        t2, t1 = m["timings"]["threads_2"], m["timings"]["threads_1"]
        out.append(f"### {c['case']}: {m['unknowns']:,} unknowns, nnz {m['nnz']:,}\n")
        out.append(
            f"TR-BDF2 stage θ = γΔt/2 = {m['theta_s']:.4g} s (Δt = {m['dt_s']:g} s), "
            f"α = {m['alpha']:.6g}, β = {m['beta']:.4g}, d = {m['d_m2_per_s']:.4g} m²/s, "
            f"K = {m['k_per_s']:.5g} 1/s, smallest x cell {m['min_cell_x_m']:.3g} m; "
            f"tolerance ‖b − Ax‖ ≤ {m['tolerance']:g} ‖b‖; b = M r, r from seed {m['rhs_seed']}.\n"
        )
        out.append(
            "| method | setup s | solve s | solve / ipmc3d separable | solve / ipmc3d PCG-line "
            "| iterations | residual | max rel diff vs separable |"
        )
        out.append("|---|---|---|---|---|---|---|---|")
        for r in c["rows"]:
            out.append(
                f"| {r['method']} | {g(r['setup_s'])} | {g(r['solve_s'])} "
                f"| {g(r['ratio_vs_separable_threads_2'], '{:.1f}')} "
                f"| {g(r['ratio_vs_pcg_line_threads_2'], '{:.2f}')} | {g(r['iterations'], '{}')} "
                f"| {g(r['residual'], '{:.1e}')} | {g(r['max_rel_diff_vs_separable'], '{:.1e}')} |"
            )
        for s in c["skipped"]:
            out.append(f"\n{s}")
        out.append(
            f"\nipmc3d on 1 thread: separable factor {t1['separable_factor_s']:.3g} s, "
            f"solve {t1['separable_solve_s']:.3g} s; PCG-line {t1['pcg_line_solve_s']:.3g} s "
            f"({t1['pcg_line_iterations']} it); PCG-Jacobi {t1['pcg_jacobi_solve_s']:.3g} s "
            f"({t1['pcg_jacobi_iterations']} it). Ratios in the table are against 2 threads.\n"
        )
        out.append("| ipmc3d threads | best SciPy, one step (setup + solve) | ipmc3d separable factor + solve | ratio | best SciPy, repeated solve | ipmc3d separable solve | ratio | one step ≥ 20× | repeated ≥ 20× |")
        out.append("|---|---|---|---|---|---|---|---|---|")
        for tk in ("threads_1", "threads_2"):
            s = c["summary"][tk]
            met1 = "yes" if s["ratio_one_step"] >= TARGET else "no"
            met2 = "yes" if s["ratio_repeated"] >= TARGET else "no"
            out.append(
                f"| {tk[-1]} | {s['best_scipy_one_step']}: {s['best_scipy_one_step_s']:.3g} s "
                f"| {s['ipmc3d_separable_one_step_s']:.3g} s | {s['ratio_one_step']:.0f}× "
                f"| {s['best_scipy_repeated']}: {s['best_scipy_repeated_s']:.3g} s "
                f"| {s['ipmc3d_separable_solve_s']:.3g} s | {s['ratio_repeated']:.0f}× | {met1} | {met2} |"
            )
        out.append("")
        out.append("| ipmc3d threads | fastest ipmc3d solve (any solver) | best SciPy, repeated solve | ratio | ≥ 20× |")
        out.append("|---|---|---|---|---|")
        for tk in ("threads_1", "threads_2"):
            tt = m["timings"][tk]
            name, t_ip = min(
                (("separable", tt["separable_solve_s"]), ("pcg_line", tt["pcg_line_solve_s"]),
                 ("pcg_jacobi", tt["pcg_jacobi_solve_s"])), key=lambda v: v[1])
            s = c["summary"][tk]
            ratio = s["best_scipy_repeated_s"] / t_ip
            out.append(
                f"| {tk[-1]} | {name}: {t_ip:.3g} s | {s['best_scipy_repeated']}: {s['best_scipy_repeated_s']:.3g} s "
                f"| {ratio:.0f}× | {'yes' if ratio >= TARGET else 'no'} |"
            )
        out.append("")
    return out


def fipy_section(fp):
    out = [
        f"FiPy {fp['fipy']} (solver suite `{fp['fipy_solvers']}`, default solver "
        f"{fp['fipy_default_solver']}); {fp['problem']}; d = 1, K = 1, h = 1/2, t_end = 0.1.\n",
        f"ipmc3d: {fp['ipmc3d_method']}.\n",
        "| target max rel error | ipmc3d TR-BDF2: nx, steps, s (error) | FiPy backward Euler: nx, steps, s (error) | FiPy / ipmc3d | target ≥ 20× met |",
        "|---|---|---|---|---|",
    ]

    def cell(r):
        if r is None:
            return "not reached in the sweep"
        return f"{r['nx']}, {r['steps']}, {r['seconds']:.3g} s ({r['rel_max_error']:.1e})"

    for row in fp["comparison"]:
        ratio = row["ratio_fipy_be"]
        met = "-" if ratio is None else ("yes" if ratio >= TARGET else "no")
        fcell = cell(row["fipy_be"])
        rcell = g(ratio, "{:.0f}×")
        if ratio is None and row.get("ratio_fipy_be_lower_bound") is not None:
            fcell += f"; lower-bound estimate ≥ {row['fipy_be_lower_bound_s']:.3g} s"
            rcell = f"≥ {row['ratio_fipy_be_lower_bound']:.0f}× (estimate)"
            met = "yes (estimate)" if row["ratio_fipy_be_lower_bound"] >= TARGET else "no (estimate)"
        out.append(f"| {row['target']:g} | {cell(row['ipmc3d_trbdf2'])} | {fcell} | {rcell} | {met} |")
    out.append(f"\nFiPy wall time spent in the sweep: {fp['fipy_seconds_spent']:.0f} s.")
    fit = fp.get("fipy_be_error_model")
    if fit:
        out.append(
            f"Error model fitted to the FiPy runs: err ≈ {fit['a_time']:.3g}/steps + {fit['b_space']:.3g}/nx²; "
            f"cheapest measured cost {fit['min_seconds_per_step'] * 1e3:.3g} ms/step. A lower-bound estimate "
            "for an unreached target needs steps ≥ a/target at that cost (space error ignored).\n"
        )
    if fp.get("cn_diagnostic"):
        out.append("Crank–Nicolson (hand-built, 64 steps) diagnostic, error: " + "; ".join(
            f"nx {r['nx']}: {r['rel_max_error']:.2e}" for r in fp["cn_diagnostic"]) + "\n")
    out.append("All FiPy runs (nx, steps, error, s): " + "; ".join(
        f"{r['nx']}/{r['steps']}: {r['rel_max_error']:.2e}, {r['seconds']:.3g}" for r in fp["methods"]["fipy_be"]
    ) + "\n")
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scipy", required=True)
    ap.add_argument("--fipy")
    ap.add_argument("--no-fipy", action="store_true")
    ap.add_argument("--previous", help="results.json whose fipy section is kept when FiPy is skipped")
    ap.add_argument("--petsc-rounds", nargs="*", default=[], help="petsc_solve.py JSON per round")
    ap.add_argument("--ipmc3d-rounds", nargs="*", default=[], help="peer_export --time-only JSON lines per round")
    ap.add_argument("--scaling")
    ap.add_argument("--kernels")
    ap.add_argument("--mpi")
    for k in ("nproc", "lscpu", "date", "load", "commit", "out"):
        ap.add_argument(f"--{k}", required=True)
    a = ap.parse_args()
    sc = json.load(open(a.scipy))
    fp = None if a.no_fipy or not a.fipy or not os.path.exists(a.fipy) else json.load(open(a.fipy))
    if fp is None and a.previous and os.path.exists(a.previous):
        fp = json.load(open(a.previous)).get("fipy")
        if fp is not None:
            fp["reused_from_previous_run"] = True
    machine = {"nproc": a.nproc, "lscpu": a.lscpu, "date": a.date, "loadavg": a.load, "commit": a.commit}
    ps = petsc_report.petsc_section(a.petsc_rounds, a.ipmc3d_rounds) if a.petsc_rounds else None
    scaling = petsc_report.scaling_section(json.load(open(a.scaling))) if a.scaling else None
    kernels = json.load(open(a.kernels)) if a.kernels else None
    mpi = json.load(open(a.mpi)) if a.mpi else None
    summary = petsc_report.summary_rows(sc, fp, ps)
    res = {"machine": machine, "summary": summary, "scipy": sc, "fipy": fp, "petsc": ps,
           "scaling": scaling, "mpi": mpi, "parallel_efficiency": kernels,
           "cost_model": petsc_report.cost_model(scaling, mpi) if scaling else None}
    # The line solver's entry comes from `cargo bench --bench fd_step -- line_t`
    # (PEER_LINE_JSON), not from this run: keep it.
    if a.previous and os.path.exists(a.previous):
        gl = json.load(open(a.previous)).get("graded_line")
        if gl is not None:
            res["graded_line"] = gl
    json.dump(res, open(os.path.join(a.out, "results.json"), "w"), indent=1)
    if scaling:
        petsc_report.scaling_plot(scaling, os.path.join(a.out, "scaling.png"))
    md = [
        "# Peer, side by side: ipmc3d vs SciPy and FiPy",
        "",
        "Generated by `bash benches/peer/run.sh` (see `benches/peer/README.md`). Do not edit by hand.",
        "",
        f"- date {a.date}, commit {a.commit}, nproc {a.nproc}, load average {a.load}",
        "- knobs: " + ", ".join(
            f"{k}={os.environ.get(k, '(default)')}"
            for k in ("PEER_SPSOLVE_MAX", "PEER_SUPERLU_TIMEOUT", "PEER_FIPY_BUDGET", "PEER_FIPY_LONG",
                      "PEER_SKIP_FIPY", "PEER_ROUNDS", "PEER_PETSC_BUDGET", "PEER_MUMPS_MB", "PEER_SCALING_MAX")
        ),
        f"- Python {sc['python']}, numpy {sc['numpy']}, scipy {sc['scipy']}"
        + (f", FiPy {fp['fipy']}" if fp else ""),
        "",
        "```text",
        a.lscpu,
        "```",
        "",
        "## Same matrix, same right-hand side, same tolerance (SciPy)",
        "",
    ]
    md += scipy_section(sc)
    md += ["## Same 1D problem at equal error against the exact solution (FiPy)", ""]
    if fp and fp.get("reused_from_previous_run"):
        md += ["FiPy not re-run (PEER_SKIP_FIPY): the section below is the previous run's.", ""]
    md += fipy_section(fp) if fp else ["FiPy not run (PEER_SKIP_FIPY)."]
    md += petsc_report.markdown(res)
    open(os.path.join(a.out, "README.md"), "w").write("\n".join(md) + "\n")


if __name__ == "__main__":
    main()
