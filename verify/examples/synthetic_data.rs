//! Writes the data files of the `identify-synthetic` scene: the exact
//! engine at the paper's Table 1 values (`Params::default()`, uniform
//! electrodes) with seeded 1 % noise.
//!
//! - `verify/scenes/data/identify-synthetic-impedance.csv`: 31 log-spaced
//!   frequencies 10 mHz … 100 kHz (through the geometric corner K/2π ≈
//!   5.6 kHz, so d, κe and C⁻ separate); ln|Z| and arg Z \[rad\] each get
//!   0.01·N(0, 1), seed 2024.
//! - `verify/scenes/data/identify-synthetic-current.csv`: 41 samples over
//!   1 s of the current under a voltage ramping 0 → 0.1 V in 0.1 s and then
//!   held (linear in between samples); 0.01 × the full-scale current ×
//!   N(0, 1), seed 2025.
//! - `verify/scenes/data/identify-tip-trace.csv` (the heavy scene
//!   `heavy/identify-tip-fd.json`): the small-deflection tip under the same
//!   input with the charge-eigenstress coupling α0 = 1e-3 Pa·m³/C, 41
//!   samples over 1 s; 0.01 × the full-scale tip × N(0, 1), seed 2026 (the
//!   data of the tip-trace fits in `tests/library/identify_fd.rs`).
//!
//! Run: `cargo run --release -p ipmc3d-verify --example synthetic_data`
//! (deterministic: the files are committed and the run reproduces them byte
//! for byte).

use std::path::Path;

use ipmc3d::exact::Coupling;
use ipmc3d::identify::{
    log_frequencies, predict, synthetic_impedance, DataKind, Dataset, ForwardOptions, Gaussian,
};
use ipmc3d::params::Params;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/data");
    std::fs::create_dir_all(&dir)?;
    let p = Params::default();
    let opts = ForwardOptions::default();
    let how = "written by `cargo run --release -p ipmc3d-verify --example synthetic_data`";
    let truth = format!(
        "exact engine, uniform electrodes, Table 1: d = {:e} m²/s, kappa_e = {:e} F/m, C_minus = {} mol/m³, h = {:e} m, W = {:e} m, L = {:e} m, T = {} K",
        p.d, p.kappa_e, p.c_minus, p.h, p.w, p.l, p.temperature
    );

    let z = synthetic_impedance(&p, &opts, &log_frequencies(1e-2, 1e5, 31), 0.01, 2024)?;
    let comments = vec![
        how.to_string(),
        truth.clone(),
        "noise: ln|Z| and arg Z [rad] each + 0.01·N(0,1), SplitMix64/Box–Muller seed 2024".into(),
    ];
    std::fs::write(
        dir.join("identify-synthetic-impedance.csv"),
        z.to_csv(&comments),
    )?;

    let ts: Vec<f64> = (0..41).map(|i| 0.025 * i as f64).collect();
    let mut cur = Dataset {
        kind: DataKind::Current,
        file: "identify-synthetic-current.csv".into(),
        a: ts.iter().map(|t| 0.1 * (t / 0.1).min(1.0)).collect(),
        b: vec![0.0; ts.len()],
        lines: vec![0; ts.len()],
        x: ts,
    };
    let clean = predict(&p, &cur, &opts)?;
    let full = clean.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut g = Gaussian::new(2025);
    cur.b = clean.iter().map(|y| y + 0.01 * full * g.sample()).collect();
    let comments = vec![
        how.to_string(),
        truth.clone(),
        "input: v ramps 0 → 0.1 V over 0.1 s, then held (piecewise linear between samples)".into(),
        format!("noise: + 0.01·{full:e} A (1 % of full scale)·N(0,1), seed 2025"),
    ];
    std::fs::write(
        dir.join("identify-synthetic-current.csv"),
        cur.to_csv(&comments),
    )?;

    let tip_opts = ForwardOptions {
        coupling: Coupling::ChargeEigenstress { alpha0: 1e-3 },
        ..opts
    };
    let mut tip = Dataset {
        kind: DataKind::Tip,
        file: "identify-tip-trace.csv".into(),
        ..cur.clone()
    };
    let clean = predict(&p, &tip, &tip_opts)?;
    let full = clean.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut g = Gaussian::new(2026);
    tip.b = clean.iter().map(|y| y + 0.01 * full * g.sample()).collect();
    let comments = vec![
        how.to_string(),
        truth.clone(),
        "coupling: charge_eigenstress, alpha0 = 1e-3 Pa·m³/C; small-deflection tip [paper Eq (59)]"
            .into(),
        "input: v ramps 0 → 0.1 V over 0.1 s, then held (piecewise linear between samples)".into(),
        format!("noise: + 0.01·{full:e} m (1 % of full scale)·N(0,1), seed 2026"),
    ];
    std::fs::write(dir.join("identify-tip-trace.csv"), tip.to_csv(&comments))?;
    println!("wrote {}", dir.display());
    Ok(())
}
