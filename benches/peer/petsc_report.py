"""PETSc rounds, the cross-peer summary, cost growth, MPI and thread-scaling
sections of results/peer/results.json, and the generated README blocks.

Imported by report.py (venv python). Also a small CLI:

    python petsc_report.py plot results/peer/results.json results/peer/scaling.png
    python petsc_report.py readme results/peer/results.json benches/peer/README.md

`plot` needs matplotlib (Debian's /usr/bin/python3 has it via python3-matplotlib);
`readme` rewrites the block between `<!-- peer-table:begin -->` and
`<!-- peer-table:end -->` of benches/peer/README.md from results.json.
"""

import json
import math
import statistics
import sys

TARGET_PETSC = 10.0
BEGIN, END = "<!-- peer-table:begin -->", "<!-- peer-table:end -->"
LABEL = {
    "uniform_32x32x32": "uniform 32³ (29,791)",
    "uniform_64x64x64": "uniform 64³ (250,047)",
    "graded_256x64x181": "graded 256×64×181 (2,891,700)",
}


def g(v, fmt="{:.3g}"):
    return "-" if v is None else fmt.format(v)


def _ipmc3d_round(lines_file):
    """{case: row} from one file of `peer_export --time-only` JSON lines."""
    out = {}
    for line in open(lines_file):
        line = line.strip()
        if line.startswith("{"):
            r = json.loads(line)
            out[r["case"]] = r
    return out


def petsc_section(petsc_files, ipmc3d_files):
    """Per case and configuration: best setup and solve over the rounds, and the
    ratio PETSc solve / ipmc3d separable solve per round (both measured in the
    same round, one after the other), with its median."""
    rounds = [(json.load(open(p)), _ipmc3d_round(i)) for p, i in zip(petsc_files, ipmc3d_files)]
    first = rounds[0][0]
    cases = []
    for c0 in first["cases"]:
        name = c0["case"]
        # ipmc3d per distinct round file (a round may pair one ipmc3d file with several PETSc runs).
        seen = {}
        for f in ipmc3d_files:
            seen.setdefault(f, _ipmc3d_round(f))
        ip = [r[name]["separable_solve_s"] for r in seen.values() if name in r]
        ip_fac = [r[name]["separable_factor_s"] for r in seen.values() if name in r]
        configs = {}
        for pr, _ in rounds:
            for c in pr["cases"]:
                if c["case"] == name:
                    for r in c["rows"]:
                        configs.setdefault(r["config"], r)
        rows = []
        for key, row0 in configs.items():
            per = []  # (round, setup, solve, row)
            for k, (pr, ir) in enumerate(rounds):
                for c in pr["cases"]:
                    if c["case"] != name:
                        continue
                    for r in c["rows"]:
                        if r["config"] == key and r.get("solve_s") is not None and name in ir:
                            per.append((k, r["setup_s"], r["solve_s"], r, ir[name]["separable_solve_s"]))
            if not per:
                rows.append(dict(row0, rounds=0, ratio_per_round=[], ratio_median=None))
                continue
            ratios = [s / t for _, _, s, _, t in per]
            last = per[-1][3]
            rows.append({
                "config": key, "method": row0["method"], "ranks": row0.get("ranks"), "options": row0["options"],
                "setup_s": min(p[1] for p in per), "solve_s": min(p[2] for p in per),
                "solve_s_median": statistics.median(p[2] for p in per),
                "iterations": last["iterations"], "residual": last["residual"],
                "max_rel_diff_vs_separable": last["max_rel_diff_vs_separable"],
                "rounds": len(per), "ratio_per_round": ratios, "ratio_median": statistics.median(ratios),
                "note": last.get("note", ""),
            })
        done = [r for r in rows if r.get("ratio_median") is not None]
        best = min(done, key=lambda r: r["solve_s_median"]) if done else None
        cases.append({
            "case": name, "unknowns": c0["unknowns"], "nnz": c0["nnz"], "tolerance": c0["tolerance"],
            "ipmc3d_separable_solve_s_per_round": ip, "ipmc3d_separable_factor_s_per_round": ip_fac,
            "ipmc3d_separable_solve_s_median": statistics.median(ip) if ip else None,
            "rows": rows,
            "best_config": best["config"] if best else None,
            "best_method": best["method"] if best else None,
            "best_solve_s_median": best["solve_s_median"] if best else None,
            "ratio_best": best["ratio_median"] if best else None,
            "ratio_best_per_round": best["ratio_per_round"] if best else [],
        })
    graded = [c for c in cases if c["case"].startswith("graded")]
    return {
        "petsc": first["petsc"], "petsc4py": first["petsc4py"], "python": first["python"],
        "mpi_ranks": first["mpi_ranks"], "external_packages": first["external_packages"],
        "rounds": len(set(ipmc3d_files)), "reps_per_round": first["reps"],
        "ranks": sorted({pr["mpi_ranks"] for pr, _ in rounds}),
        "timing": "per round: ipmc3d separable (best of 5, 2 rayon threads) then PETSc on 2 MPI ranks and on 1 "
                  "(setup and solve each best of reps); ratio = PETSc solve / ipmc3d solve of the same round; "
                  "best config = lowest median solve time (setup excluded)",
        "target": f"graded: ratio to the best PETSc configuration >= {TARGET_PETSC:g}",
        "target_met": bool(graded and graded[0]["ratio_best"] is not None
                           and graded[0]["ratio_best"] >= TARGET_PETSC),
        "cases": cases,
    }


def summary_rows(sc, fp, ps):
    rows = []
    for c in sc["cases"]:
        s = c["summary"]["threads_2"]
        rows.append({"grid": c["case"], "ipmc3d_solver": "separable (2 threads)",
                     "ipmc3d_s": s["ipmc3d_separable_solve_s"], "peer": "scipy",
                     "peer_solver": s["best_scipy_repeated"], "peer_s": s["best_scipy_repeated_s"],
                     "ratio": s["ratio_repeated"]})
    if ps:
        for c in ps["cases"]:
            if c["best_config"] is None:
                continue
            rows.append({"grid": c["case"], "ipmc3d_solver": "separable (2 threads)",
                         "ipmc3d_s": c["ipmc3d_separable_solve_s_median"], "peer": "petsc",
                         "peer_solver": c["best_method"] + " (solve only)",
                         "peer_s": c["best_solve_s_median"], "ratio": c["ratio_best"]})
    if fp:
        for r in fp["comparison"]:
            if r.get("ratio_fipy_be") is None:
                continue
            ip, fb = r["ipmc3d_trbdf2"], r["fipy_be"]
            rows.append({"grid": f"1d eigenmode, max rel error {r['target']:g}",
                         "ipmc3d_solver": f"TR-BDF2 nx {ip['nx']}, {ip['steps']} steps",
                         "ipmc3d_s": ip["seconds"], "peer": "fipy",
                         "peer_solver": f"backward Euler nx {fb['nx']}, {fb['steps']} steps",
                         "peer_s": fb["seconds"], "ratio": r["ratio_fipy_be"]})
    return rows


def _fit(pts):
    """Least-squares slope and intercept of log t against log N."""
    xs = [math.log(n) for n, _ in pts]
    ys = [math.log(t) for _, t in pts]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx
    return slope, my - slope * mx


def scaling_section(raw):
    rows = raw["rows"]
    fits = []
    groups = [
        ("uniform cubes, fast transforms (DST-I on y and z)", "uniform",
         lambda r: r["fast_y"] and r["fast_z"], "fast"),
        ("uniform cubes, dense in-plane transforms (n < 100 or 2n not 7-smooth)", ("uniform", "uniform_prime"),
         lambda r: not r["fast_y"] and not r["fast_z"], "dense"),
        ("graded cubes, fast transforms", "graded", lambda r: r["fast_y"] and r["fast_z"], "fast"),
        ("graded cubes, dense in-plane transforms", "graded",
         lambda r: not r["fast_y"] and not r["fast_z"], "dense"),
    ]
    for label, fam, sel, kind in groups:
        fams = fam if isinstance(fam, tuple) else (fam,)
        pts = [(r["unknowns"], r["solve_s"]) for r in rows if r["family"] in fams and sel(r)]
        if len(pts) < 3:
            continue
        slope, icpt = _fit(pts)
        ngm = math.exp(sum(math.log(n) for n, _ in pts) / len(pts))
        if kind == "fast":
            expected = 1.0 + 1.0 / math.log(ngm)
            model = "N log N: local exponent 1 + 1/ln N at the geometric-mean N"
        else:
            expected = 4.0 / 3.0
            model = "N (n_y + n_z) = N^(4/3) on cubes: dense in-plane products (Thomas in x is O(N))"
        fits.append({"group": label, "families": list(fams), "transform": kind, "points": len(pts),
                     "unknowns_min": min(n for n, _ in pts), "unknowns_max": max(n for n, _ in pts),
                     "fitted_exponent": slope, "expected_exponent": expected, "expected_model": model,
                     "log_intercept": icpt})
    phys = [r for r in rows if r["family"] == "graded_physical_nz"]
    for r in phys:
        r["ns_per_unknown"] = 1e9 * r["solve_s"] / r["unknowns"]
    r181 = next((r for r in phys if r["cells"][2] == 181), None)
    fast_lengths = None
    if r181:
        alt = [r for r in phys if r["fast_z"]]
        if alt:
            b = min(alt, key=lambda r: r["ns_per_unknown"])
            fast_lengths = {
                "nz_181_fast_z": r181["fast_z"], "nz_181_solve_s": r181["solve_s"],
                "nz_181_ns_per_unknown": r181["ns_per_unknown"],
                "best_fast_nz": b["cells"][2], "best_fast_solve_s": b["solve_s"],
                "best_fast_ns_per_unknown": b["ns_per_unknown"],
                "speedup_per_unknown": r181["ns_per_unknown"] / b["ns_per_unknown"],
            }
    return dict(raw, fits=fits, fast_length_test=fast_lengths)


# Assumed interconnect for the cost model (not measured here): 100 Gb/s per node, 2 µs latency.
LINK_BYTES_PER_S = 12.5e9
LINK_LATENCY_S = 2e-6
NODE_MEMORY_BYTES = 24 * 2**30


def cost_model(sc, mpi):
    """Separable solve of a 1024³ grid on P nodes like this one, from the measured
    single-node solve time per unknown at the largest fast-transform cube, scaled
    by N log N; four global transposes per solve (z→y→x pencils and back), each
    moving the whole array once over links of LINK_BYTES_PER_S, plus LINK_LATENCY_S
    per message of the √P-wide all-to-alls. The PETSc DMDA path: its measured
    seconds per unknown (assembly + AMG setup + solve, 2 ranks) divided by P
    (ideal weak scaling of AMG, constant iteration count)."""
    fast = [r for r in sc["rows"] if r["family"] == "uniform" and r["fast_y"] and r["fast_z"]]
    if not fast:
        return None
    ref = max(fast, key=lambda r: r["unknowns"])
    n = 1024 ** 3
    t1 = ref["solve_s"] * (n / ref["unknowns"]) * (math.log(n) / math.log(ref["unknowns"]))
    bytes_arr = 8.0 * n
    mem_sep = 6 * bytes_arr  # r, transformed copy, work, result, c', 1/pivot
    graded = None
    if mpi:
        graded = max(mpi["cases"], key=lambda c: c["unknowns"])
    rows = []
    for p in (1, 4, 16, 64, 256, 1024):
        comp = t1 / p
        comm = 0.0 if p == 1 else 4 * (bytes_arr / p) * (p - 1) / p / LINK_BYTES_PER_S \
            + 4 * 2 * math.sqrt(p) * LINK_LATENCY_S
        row = {"nodes": p, "separable_compute_s": comp, "separable_transpose_s": comm,
               "separable_s": comp + comm, "separable_memory_per_node_gib": mem_sep / p / 2**30,
               "fits_24_gib": mem_sep / p < 0.75 * NODE_MEMORY_BYTES}
        if graded:
            per = graded["seconds"] / graded["unknowns"]
            row["petsc_dmda_s"] = per * n / p
        rows.append(row)
    return {
        "grid": "1024^3", "unknowns": n,
        "reference": {"cells": ref["cells"], "unknowns": ref["unknowns"], "solve_s": ref["solve_s"],
                      "ns_per_unknown": 1e9 * ref["solve_s"] / ref["unknowns"]},
        "single_node_s": t1,
        "assumptions": f"nodes like this one (2 cores, measured); links {LINK_BYTES_PER_S / 1e9:g} GB/s, "
                       f"latency {LINK_LATENCY_S * 1e6:g} us (assumed); 4 transposes per solve; "
                       "memory 6 arrays of 8 B per unknown; PETSc DMDA time per unknown from the mpi run "
                       "(largest case), ideal 1/P",
        "petsc_reference": None if not graded else {"case": graded["case"], "seconds": graded["seconds"],
                                                    "unknowns": graded["unknowns"]},
        "rows": rows,
    }


def scaling_plot(sc, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.5, 5.2), dpi=110)
    style = {"uniform": ("o", "C0"), "uniform_prime": ("s", "C1"), "graded": ("^", "C2"),
             "graded_physical_nz": ("x", "C3")}
    for fam, (m, col) in style.items():
        pts = sorted((r["unknowns"], r["solve_s"], r["fast_z"]) for r in sc["rows"] if r["family"] == fam)
        if not pts:
            continue
        ax.plot([p[0] for p in pts], [p[1] for p in pts], m + "-", color=col, ms=5, lw=0.8,
                label=fam.replace("_", " "))
    for f in sc["fits"]:
        n0, n1 = f["unknowns_min"], f["unknowns_max"]
        xs = [n0, n1]
        ys = [math.exp(f["log_intercept"]) * x ** f["fitted_exponent"] for x in xs]
        ax.plot(xs, ys, ":", color="k", lw=0.8)
        ax.annotate(f"{f['fitted_exponent']:.2f} (expected {f['expected_exponent']:.2f})",
                    (n1, ys[1]), fontsize=7, xytext=(4, -2), textcoords="offset points")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("unknowns N")
    ax.set_ylabel("separable stage solve [s], 2 threads")
    ax.set_title("ipmc3d separable stage: cost growth (dotted: fitted N^p)", fontsize=10)
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    fig.savefig(path)


def summary_table(res):
    lines = ["| grid | ipmc3d | s | peer | peer solver | s | ratio |", "|---|---|---|---|---|---|---|"]
    for r in res["summary"]:
        lines.append(f"| {LABEL.get(r['grid'], r['grid'])} | {r['ipmc3d_solver']} | {g(r['ipmc3d_s'])} "
                     f"| {r['peer']} | {r['peer_solver']} | {g(r['peer_s'])} | {r['ratio']:.1f}× |")
    return lines


def markdown(res):
    out = []
    ps = res.get("petsc")
    if ps:
        out += ["## Same matrix, same right-hand side, same tolerance (PETSc)", "",
                f"PETSc {ps['petsc']} (petsc4py {ps['petsc4py']}, Debian python {ps['python']}), "
                f"{ps['ranks']} MPI ranks, external packages {ps['external_packages']}; "
                f"{ps['rounds']} rounds, ipmc3d and PETSc interleaved ({ps['timing']}).", ""]
        for c in ps["cases"]:
            out += [f"### {c['case']}: {c['unknowns']:,} unknowns", "",
                    "ipmc3d separable solve per round (2 threads): "
                    + ", ".join(f"{t:.3g} s" for t in c["ipmc3d_separable_solve_s_per_round"]), "",
                    "| configuration | setup s | solve s (best) | solve s (median) | iterations | residual "
                    "| max rel diff vs separable | ratio per round | median ratio |",
                    "|---|---|---|---|---|---|---|---|---|"]
            for r in c["rows"]:
                rr = ", ".join(f"{x:.1f}" for x in r.get("ratio_per_round", []))
                out.append(f"| {r['method']} | {g(r.get('setup_s'))} | {g(r.get('solve_s'))} "
                           f"| {g(r.get('solve_s_median'))} | {g(r.get('iterations'), '{}')} "
                           f"| {g(r.get('residual'), '{:.1e}')} | {g(r.get('max_rel_diff_vs_separable'), '{:.1e}')} "
                           f"| {rr or r.get('note', '')} | {g(r.get('ratio_median'), '{:.1f}×')} |")
            out += ["", f"Best PETSc configuration (lowest median solve, setup excluded): "
                        f"{c['best_method']}, ratio {g(c['ratio_best'], '{:.1f}')}×.", ""]
        out += [f"Target ({ps['target']}): {'met' if ps['target_met'] else 'NOT met'}.", ""]
    out += ["## Summary across peers", ""] + summary_table(res) + [""]
    sc = res.get("scaling")
    if sc:
        out += ["## Cost growth of the separable stage", "", "![scaling](scaling.png)", "",
                "| group | points | N range | fitted exponent | expected | model |", "|---|---|---|---|---|---|"]
        for f in sc["fits"]:
            out.append(f"| {f['group']} | {f['points']} | {f['unknowns_min']:,}–{f['unknowns_max']:,} "
                       f"| {f['fitted_exponent']:.3f} | {f['expected_exponent']:.3f} | {f['expected_model']} |")
        out += ["", "| family | cells | unknowns | fast y, z | factor s | solve s | ns / unknown |",
                "|---|---|---|---|---|---|---|"]
        for r in sc["rows"]:
            out.append(f"| {r['family']} | {'×'.join(map(str, r['cells']))} | {r['unknowns']:,} "
                       f"| {'yes' if r['fast_y'] else 'no'}, {'yes' if r['fast_z'] else 'no'} "
                       f"| {r['factor_s']:.3g} | {r['solve_s']:.3g} | {1e9 * r['solve_s'] / r['unknowns']:.1f} |")
        if sc.get("skipped_memory"):
            out.append("\nSkipped (estimated footprint above the memory limit): " + ", ".join(
                "×".join(map(str, s["cells"])) + f" {s['estimated_bytes'] / 2**30:.1f} GiB"
                for s in sc["skipped_memory"]))
        ft = sc.get("fast_length_test")
        if ft:
            out.append(f"\nFast transform lengths on the physical 256×64×n_z grid: n_z = 181 (fast z: "
                       f"{ft['nz_181_fast_z']}) {ft['nz_181_ns_per_unknown']:.1f} ns/unknown; best fast n_z = "
                       f"{ft['best_fast_nz']} {ft['best_fast_ns_per_unknown']:.1f} ns/unknown "
                       f"({ft['speedup_per_unknown']:.2f}× per unknown).")
        out.append("")
    mpi = res.get("mpi")
    if mpi:
        out += ["## Past one machine: the same stage as a PETSc DMDA program", "",
                f"`mpirun -np {mpi['np']}`: agrees with ipmc3d's separable solution to {mpi['agrees_to']:.1e} "
                f"(relative max norm), {mpi['seconds']:.3g} s in all.", "",
                "| case | DMDA sizes | assemble s | setup s | solve s | iterations | residual | agrees to |",
                "|---|---|---|---|---|---|---|---|"]
        for c in mpi["cases"]:
            out.append(f"| {c['case']} | {c['dmda_sizes']} | {c['assemble_s']:.3g} | {c['setup_s']:.3g} "
                       f"| {c['solve_s']:.3g} | {c['iterations']} | {c['residual']:.1e} | {c['agrees_to']:.1e} |")
        out.append("")
    k = res.get("parallel_efficiency")
    if k:
        out += ["## Parallel efficiency, 1 → 2 threads", "", k["timing"] + f"; {k['rounds']} rounds.", "",
                "| kernel | what | 1 thread s | 2 threads s | speedup | efficiency | speedup per round |",
                "|---|---|---|---|---|---|---|"]
        for r in k["rows"]:
            out.append(f"| {r['kernel']} | {r['what']} | {r['threads_1_s']:.3g} | {r['threads_2_s']:.3g} "
                       f"| {r['speedup']:.2f} | {r['efficiency']:.2f} | "
                       + ", ".join(f"{x:.2f}" for x in r["speedup_per_round"]) + " |")
        out.append("")
    return out


def readme_block(res):
    m = res["machine"]
    lines = [BEGIN,
             f"Generated from `results/peer/results.json` by `benches/peer/petsc_report.py readme` "
             f"(run of {m['date']}, commit {m['commit']}, {m['nproc']} cores shared, load average "
             f"{m['loadavg']}). Ratios: peer / ipmc3d; ipmc3d's separable solve on 2 threads, "
             "PETSc on 2 MPI ranks or 1 (whichever is faster: under load the ranks wait for each other), setup excluded on both sides (SciPy's `cg` has none).", ""]
    lines += summary_table(res)
    ps = res.get("petsc")
    if ps:
        lines += ["", f"PETSc target ({ps['target']}): **{'met' if ps['target_met'] else 'not met'}**; "
                      "median ratio of interleaved rounds: " + "; ".join(
                          f"{LABEL.get(c['case'], c['case'])} {g(c['ratio_best'], '{:.1f}')}× vs {c['best_method']} "
                          f"(per round {', '.join(f'{x:.1f}' for x in c['ratio_best_per_round'])})"
                          for c in ps["cases"])]
    sc = res.get("scaling")
    if sc:
        lines += ["", "Cost growth (separable solve vs unknowns, [plot](../../results/peer/scaling.png)): " + "; ".join(
            f"{f['group']} N^{f['fitted_exponent']:.2f} (expected {f['expected_exponent']:.2f})" for f in sc["fits"])
            + "."]
    mpi = res.get("mpi")
    if mpi:
        lines += ["", f"DMDA program under `mpirun -np {mpi['np']}`: agrees to {mpi['agrees_to']:.1e}, "
                      f"{mpi['seconds']:.3g} s."]
    cm = res.get("cost_model")
    if cm:
        lines += ["", f"Cost model, {cm['grid']} ({cm['unknowns']:,} unknowns) on P nodes ({cm['assumptions']}; "
                      f"reference {'×'.join(map(str, cm['reference']['cells']))}, "
                      f"{cm['reference']['ns_per_unknown']:.1f} ns/unknown):", "",
                  "| nodes | separable compute s | transposes s | separable s | memory/node GiB | fits 24 GiB "
                  "| PETSc DMDA CG+AMG s |", "|---|---|---|---|---|---|---|"]
        for r in cm["rows"]:
            lines.append(f"| {r['nodes']} | {r['separable_compute_s']:.3g} | {r['separable_transpose_s']:.3g} "
                         f"| {r['separable_s']:.3g} | {r['separable_memory_per_node_gib']:.3g} "
                         f"| {'yes' if r['fits_24_gib'] else 'no'} | {g(r.get('petsc_dmda_s'))} |")
    k = res.get("parallel_efficiency")
    if k:
        lines += ["", "Parallel efficiency 1 → 2 threads (speedup / 2): " + ", ".join(
            f"{r['kernel']} {r['efficiency']:.2f}" for r in k["rows"]) + "."]
    lines.append(END)
    return "\n".join(lines)


def rewrite_readme(res, path):
    text = open(path).read()
    a, b = text.index(BEGIN), text.index(END) + len(END)
    open(path, "w").write(text[:a] + readme_block(res) + text[b:])


if __name__ == "__main__":
    cmd, results = sys.argv[1], json.load(open(sys.argv[2]))
    if cmd == "plot":
        scaling_plot(results["scaling"], sys.argv[3])
    elif cmd == "readme":
        rewrite_readme(results, sys.argv[3])
    else:
        sys.exit(f"unknown command {cmd}")
