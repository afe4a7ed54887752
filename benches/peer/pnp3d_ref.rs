//! The `Pnp3d` side of the PETSc cross-check (`benches/peer/pnp3d_petsc.py`):
//! exports each case (grid, scales, input, electrode data, double layer,
//! time steps, probe nodes) as JSON, and runs it through
//! [`ipmc3d::pnp::Pnp3d`] into a results JSON of the same layout as the
//! PETSc script's.
//!
//! ```text
//! cargo run --release --example pnp3d_ref -- --out DIR [--case NAME]... [--export-only]
//!     [--grid NX NY NZ] [--steps N] [--levels L]
//! ```
//!
//! Cases (each into `DIR/<case>/case.json` and, unless `--export-only`,
//! `DIR/<case>/ipmc3d.json`):
//! - `gap_sine`: the gap-decomposition grid (128×4×16, tanh toward both
//!   electrodes, 2 nm first cell), the paper's 2.3 V, 0.16 Hz sine, linear
//!   A(z) with a_L of Table 1, TR-BDF2 with `steps·2^l` fixed steps over the
//!   first eighth of the period (t = 0.78125 s, V = 2.3 sin(π/4) = 1.63 V
//!   ≈ 63 RT/F: deep in the nonlinear regime, five charging times), l < `levels`;
//! - `gap_sine_layer`: the same with Stern δ = 1 and a Bikerman limit ν = 0.25;
//! - `steady_3v`: uniform electrodes at a constant 3 V on the same x axis
//!   (y, z: 3 cells each, the 3D solution is the 1D one), 60 geometric steps
//!   from 1 µs (factor 1.4, to t ≈ 1.5e3 s ≫ the charging time), against the
//!   semi-analytic 1D equilibrium [`ipmc3d::pnp::equilibrium`];
//! - `steady_3v_stern`: the same with a Stern layer δ = 1, against
//!   [`ipmc3d::pnp::equilibrium_double_layer`];
//! - `steady_3v_steric`: a Bikerman limit ν = 0.25 (Dirichlet electrodes);
//! - `steady_3v_layer`: Stern δ = 1 and a Bikerman limit ν = 0.25 together;
//! - `scale`: export only (`--grid`, `--steps` fixed steps of 1 ms of the
//!   sine with linear A(z)), for the PETSc timing and memory runs.
//!
//! Outputs per run: t, V and the electrode charge q₊ \[C\] per step; at the
//! last time the moment per α0, M/α0 = (1/L)∫ x ρ dV \[C\] (trapezoid; the
//! charge-eigenstress moment α0 W ∫xρ dx of `ipmc3d::pnp::coupling` for a
//! field uniform in y, z; α0 has no default there either), c and ϕ at the
//! probe nodes, min c, the wall time and the Newton–Krylov counts.
//! Newton is run to tol 1e-4 (updates below 1e-10 + 1e-8·|u|), well below
//! the time-discretisation error compared.

use std::fs;
use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Parser;
use ipmc3d::fd::{ElectrodeProfile, Scheme};
use ipmc3d::mesh::Grid;
use ipmc3d::params::Params;
use ipmc3d::pnp::{
    equilibrium, equilibrium_double_layer, DoubleLayer, Field3d, Options3d, Pnp3d, Steric, Stern,
};
use ipmc3d::signal::VoltageInput;
use serde_json::{json, Value};

#[derive(Parser)]
#[command(about = "Export the Pnp3d cross-check cases and run them through ipmc3d")]
struct Cli {
    /// Output directory.
    #[arg(long)]
    out: PathBuf,
    /// Cases (default: gap_sine, steady_3v, steady_3v_stern, steady_3v_steric, steady_3v_layer).
    #[arg(long)]
    case: Vec<String>,
    /// Write case.json only.
    #[arg(long)]
    export_only: bool,
    /// Cells of the sine cases and of `scale` (default 128 4 16).
    #[arg(long, num_args = 3, value_names = ["NX", "NY", "NZ"])]
    grid: Option<Vec<usize>>,
    /// Coarsest step count (gap_sine, default 8) or fixed steps (scale, default 4).
    #[arg(long)]
    steps: Option<usize>,
    /// dt levels of gap_sine (halving), default 3.
    #[arg(long, default_value_t = 3)]
    levels: usize,
}

type Res<T> = Result<T, Box<dyn std::error::Error + Send + Sync>>;

/// One case: the problem and its step sequences (one per dt level).
struct Case {
    name: String,
    grid: Grid,
    params: Params,
    input: VoltageInput,
    profile: ElectrodeProfile,
    layer: DoubleLayer,
    levels: Vec<Vec<f64>>,
    reference: Value,
}

/// An eighth of the paper's sine period (0.16 Hz): V = 2.3 sin(π/4).
const HORIZON: f64 = 0.78125;

fn case(name: &str, cli: &Cli) -> Res<Case> {
    let p = Params::default();
    let linear = ElectrodeProfile::Linear { a_l: p.a_l.at(1.0) };
    let geometric: Vec<f64> = (0..60).map(|k| 1e-6 * 1.4f64.powi(k)).collect();
    let steady = |layer: DoubleLayer| -> Res<Case> {
        let grid = Grid::electrode_graded(&p, [128, 3, 3], 2e-9)?;
        let s = ipmc3d::pnp::Scales::new(&p)?;
        let e = equilibrium_double_layer(&s, 3.0, &layer)?;
        let e0 = equilibrium(&s, 3.0)?;
        Ok(Case {
            name: name.into(),
            grid,
            params: p.clone(),
            input: VoltageInput::Constant { value: 3.0 },
            profile: ElectrodeProfile::Uniform,
            layer,
            levels: vec![geometric.clone()],
            reference: json!({
                "what": "1D equilibrium (J = 0), semi-analytic, per area of the electrode x = +h",
                "q_per_area_c_m2": e.q,
                "q_per_area_dilute_c_m2": e0.q,
                "c_plus_upper_mol_m3": e.c_plus_upper,
                "c_plus_lower_mol_m3": e.c_plus_lower,
            }),
        })
    };
    let layer = DoubleLayer {
        stern: Some(Stern { delta: 1.0 }),
        steric: Some(Steric { nu: 0.25 }),
        faradaic: None,
    };
    match name {
        "gap_sine" | "gap_sine_layer" => {
            let n0 = cli.steps.unwrap_or(8);
            let levels = (0..cli.levels)
                .map(|l| {
                    let n = n0 << l;
                    vec![HORIZON / n as f64; n]
                })
                .collect();
            Ok(Case {
                name: name.into(),
                grid: Grid::electrode_graded(&p, cells(cli)?, 2e-9)?,
                params: p.clone(),
                input: VoltageInput::default(),
                profile: linear,
                layer: if name == "gap_sine" {
                    DoubleLayer::default()
                } else {
                    layer
                },
                levels,
                reference: Value::Null,
            })
        }
        "steady_3v" => steady(DoubleLayer::default()),
        "steady_3v_stern" => steady(DoubleLayer {
            stern: Some(Stern { delta: 1.0 }),
            ..DoubleLayer::default()
        }),
        "steady_3v_steric" => steady(DoubleLayer {
            steric: Some(Steric { nu: 0.25 }),
            ..DoubleLayer::default()
        }),
        "steady_3v_layer" => steady(layer),
        "scale" => {
            let cells = cells(cli)?;
            Ok(Case {
                name: format!("scale_{}x{}x{}", cells[0], cells[1], cells[2]),
                grid: Grid::electrode_graded(&p, cells, 2e-9)?,
                params: p.clone(),
                input: VoltageInput::default(),
                profile: linear,
                layer: DoubleLayer::default(),
                levels: vec![vec![1e-3; cli.steps.unwrap_or(4)]],
                reference: Value::Null,
            })
        }
        other => Err(format!(
            "--case {other}: allowed gap_sine, gap_sine_layer, steady_3v, steady_3v_stern, steady_3v_steric, \
             steady_3v_layer, scale"
        )
        .into()),
    }
}

/// Cells of the sine and `scale` cases: `--grid`, default the gap-decomposition 128×4×16.
fn cells(cli: &Cli) -> Res<[usize; 3]> {
    match cli.grid.as_deref() {
        None => Ok([128, 4, 16]),
        Some(&[nx, ny, nz]) => Ok([nx, ny, nz]),
        Some(g) => Err(format!("--grid {g:?}: allowed three cell counts NX NY NZ").into()),
    }
}

/// Probe nodes (i, j, k): both electrode planes, their neighbours, the
/// mid-plane, at the clamp, middle and tip of the length.
fn probes(nx: usize, ny: usize, nz: usize) -> Vec<[usize; 3]> {
    let mut v = vec![];
    for i in [0, 1, nx / 2, nx - 2, nx - 1] {
        for k in [0, nz / 2, nz - 1] {
            v.push([i, ny / 2, k]);
        }
    }
    v
}

fn export(c: &Case, s: &Pnp3d) -> Value {
    let sc = s.scales();
    let (nx, ny, nz) = s.shape();
    let input = match c.input {
        VoltageInput::Constant { value } => json!({"kind": "constant", "value": value}),
        VoltageInput::Sine {
            amplitude,
            frequency,
            phase,
        } => {
            json!({"kind": "sine", "amplitude": amplitude, "frequency": frequency, "phase": phase})
        }
        _ => Value::Null,
    };
    let electrodes = match c.profile {
        ElectrodeProfile::Linear { a_l } => json!({"kind": "linear", "a_l": a_l}),
        _ => json!({"kind": "uniform"}),
    };
    json!({
        "case": c.name,
        "shape": [nx, ny, nz],
        "nodes_m": {
            "x": c.grid.x.nodes(),
            "y": c.grid.y.nodes(),
            "z": c.grid.z.nodes(),
        },
        "scales": {
            "a_per_m": sc.a, "k_per_s": sc.k, "thermal_voltage_v": sc.thermal_voltage,
            "c_minus_mol_m3": sc.c_minus, "q0_c_m2": sc.q0, "rho0_c_m3": sc.rho0,
            "h_m": sc.h, "w_m": sc.w, "l_m": sc.l, "kappa_e_f_m": sc.kappa_e,
        },
        "input": input,
        "electrodes": electrodes,
        "double_layer": {"stern_delta": c.layer.stern.map(|s| s.delta), "steric_nu": c.layer.nu()},
        "levels": c.levels.iter().map(|d| json!({"dts_s": d})).collect::<Vec<_>>(),
        "probes": probes(nx, ny, nz),
        "reference": c.reference,
    })
}

/// (1/L)∫ x ρ dV \[C\] of a field (trapezoid weights of the tensor grid).
fn moment_per_alpha0(c: &Case, s: &Pnp3d, f: &Field3d) -> f64 {
    let sc = s.scales();
    let (nx, ny, nz) = s.shape();
    let w = |ax: &[f64], i: usize| {
        let lo = if i > 0 { ax[i] - ax[i - 1] } else { 0.0 };
        let hi = if i + 1 < ax.len() {
            ax[i + 1] - ax[i]
        } else {
            0.0
        };
        0.5 * (lo + hi)
    };
    let (x, y, z) = (c.grid.x.nodes(), c.grid.y.nodes(), c.grid.z.nodes());
    let mut sum = 0.0;
    for i in 0..nx {
        for j in 0..ny {
            for k in 0..nz {
                let p = (i * ny + j) * nz + k;
                sum += w(x, i) * w(y, j) * w(z, k) * x[i] * (f.c[p] - 1.0);
            }
        }
    }
    sc.rho0 * sum / sc.l
}

fn load() -> String {
    fs::read_to_string("/proc/loadavg")
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_default()
}

fn run(c: &Case, s: &Pnp3d) -> Res<Value> {
    let mut o = Options3d::default();
    o.newton.tol = 1e-4;
    let (nx, ny, nz) = s.shape();
    let mut levels = vec![];
    for dts in &c.levels {
        let load_start = load();
        let t0 = Instant::now();
        let r = s.run_steps(&c.input, dts, Scheme::TrBdf2, &o)?;
        let wall = t0.elapsed().as_secs_f64();
        let f = &r.field;
        let pr: Vec<Value> = probes(nx, ny, nz)
            .iter()
            .map(|&[i, j, k]| {
                let p = (i * ny + j) * nz + k;
                json!({"ijk": [i, j, k], "c": f.c[p], "phi": f.phi[p]})
            })
            .collect();
        let st = r.stats;
        levels.push(json!({
            "steps": dts.len(),
            "dt_s": dts[0],
            "t_s": r.samples.iter().map(|x| x.t).collect::<Vec<_>>(),
            "voltage_v": r.samples.iter().map(|x| c.input.at(x.t)).collect::<Vec<_>>(),
            "q_upper_c": r.samples.iter().map(|x| x.q_upper).collect::<Vec<_>>(),
            "moment_per_alpha0_c": moment_per_alpha0(c, s, f),
            "c_min": f.c.iter().fold(f64::INFINITY, |m, v| m.min(*v)),
            "probes": pr,
            "wall_s": wall,
            "load": format!("start {load_start} / end {}", load()),
            "newton_iterations": st.newton_iterations,
            "krylov_iterations": st.krylov_iterations + st.krylov_iterations_simplified,
            "step_splits": st.step_splits,
        }));
        eprintln!(
            "{}: {} steps, {wall:.2} s, q {:.6e}",
            c.name,
            dts.len(),
            r.samples.last().map_or(f64::NAN, |x| x.q_upper)
        );
    }
    Ok(json!({
        "solver": "ipmc3d Pnp3d, TR-BDF2, Newton-Krylov (GMRES, separable preconditioner)",
        "threads": rayon::current_num_threads(),
        "levels": levels,
    }))
}

fn write(path: &Path, v: &Value) -> Res<()> {
    fs::write(path, serde_json::to_string_pretty(v)?)?;
    Ok(())
}

fn main() -> Res<()> {
    let cli = Cli::parse();
    let names = if cli.case.is_empty() {
        [
            "gap_sine",
            "steady_3v",
            "steady_3v_stern",
            "steady_3v_steric",
            "steady_3v_layer",
        ]
        .map(String::from)
        .to_vec()
    } else {
        cli.case.clone()
    };
    for name in &names {
        let c = case(name, &cli)?;
        let s = Pnp3d::new(&c.params, &c.grid, c.profile)?.with_double_layer(c.layer)?;
        let dir = cli.out.join(&c.name);
        fs::create_dir_all(&dir)?;
        write(&dir.join("case.json"), &export(&c, &s))?;
        if !cli.export_only {
            write(&dir.join("ipmc3d.json"), &run(&c, &s)?)?;
        }
    }
    Ok(())
}
