//! # Lesson 3: the exact impedance of the strip against the FD operator
//!
//! What you learn: how to ask the exact linear solution for the strip's
//! impedance Z(iω), how to get the same quantity from the discrete FD
//! operator by one complex-shifted solve per frequency (no time stepping),
//! and how the two meet through the double-layer charging corner.
//!
//! Both solve the linear blocking-electrode problem, here with uniform
//! electrodes so only the thickness x matters:
//!
//! ```text
//! ψ = ∇²φ,  ψ_t = d ψ_xx − K ψ                         [paper Eq (16)]
//! x = ±h:  φ = ±V/2 [paper Eq (19)],  ∂x(ψ − a²φ) = 0  (no ion flux)
//! Z(s) = V̂ / (s Q̂),  Q̂ = κe ∂xφ̂(h) · W L              (electrode charge)
//! ```
//!
//! The exact engine (`ipmc3d::exact`) writes Z in closed form; at low
//! frequency it is a resistor and the two Debye layers in series,
//! Z ≈ R0 + 1/(iωC) with C = κe W L a coth(ah)/2, and the corner between the
//! capacitive and the resistive regime sits at f_c = 1/(2π R_bulk C). The FD
//! side (`ipmc3d::fd::frequency`) solves (sI − A) û = b for the same
//! discretisation the time stepper uses, on a tanh-graded x axis whose first
//! cell (1 nm at 2000 cells) resolves the 17 nm Debye layer of Table 1; the
//! gap to the exact Z falls at order 2 as all cells halve.
//!
//! Run: `cargo run --release --example impedance` (a fraction of a second).

use std::f64::consts::PI;

use ipmc3d::convergence::{ConvergenceTable, RateFormula};
use ipmc3d::exact::{ElectrodeProfile, ExactSolution, ModeCounts, C64};
use ipmc3d::fd::frequency::physical_1d_response;
use ipmc3d::mesh::{Axis, Side, Spacing, Stretch};
use ipmc3d::params::Params;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // Table 1/2 values; one mode (j = k = 0) is exact for uniform electrodes.
    let p = Params::default();
    let exact = ExactSolution::new(&p, ElectrodeProfile::Uniform, ModeCounts { ny: 1, nz: 1 })?;
    let lf = exact.low_frequency();
    let corner_hz = 1.0 / (2.0 * PI * lf.r_bulk * lf.c);
    println!(
        "R_bulk = {:.4} Ω, R0 = {:.4} Ω, C = {:.4e} F, corner 1/(2π R_bulk C) = {corner_hz:.4} Hz",
        lf.r_bulk, lf.r0, lf.c
    );

    // The FD thickness axis at three resolutions: n cells, tanh-graded with
    // a first cell of 2 µm/n (1 nm at n = 2000), so each level halves every
    // cell, inside the Debye layer too. Per level: the worst |ΔZ|/|Z| over
    // the frequencies, which must fall at the scheme's order 2.
    let levels = [500usize, 1000, 2000];
    let freqs = [1e-3, 1e-2, 1e-1, 1.0, 10.0, 100.0, 1e3];
    let mut worst = [0.0f64; 3];
    println!("   f [Hz]   |Z| exact [Ω]  phase [°]   |ΔZ|/|Z| at {levels:?} cells");
    for f in freqs {
        let s = C64::new(0.0, 2.0 * PI * f);
        let z_exact = exact.impedance(s)?;
        let mut gaps = [0.0f64; 3];
        for (i, &cells) in levels.iter().enumerate() {
            let graded = Spacing::Tanh {
                toward: Side::Both,
                stretch: Stretch::FirstCell(2e-6 / cells as f64),
            };
            let axis = Axis::new("x", -p.h, p.h, cells, graded)?;
            // One complex block-tridiagonal solve at s = iω; Z = 1/(s Q̂).
            let z_fd = physical_1d_response(&axis, &p, s)?.impedance(p.w * p.l);
            gaps[i] = (z_fd - z_exact).norm() / z_exact.norm();
            worst[i] = worst[i].max(gaps[i]);
        }
        println!(
            "{f:9.0e}  {:13.6e}  {:9.3}   {:.3e}  {:.3e}  {:.3e}",
            z_exact.norm(),
            z_exact.arg().to_degrees(),
            gaps[0],
            gaps[1],
            gaps[2]
        );
    }
    let keys: Vec<f64> = levels.iter().map(|&n| n as f64).collect();
    let table = ConvergenceTable::from_column(
        "cells",
        "max |ΔZ|/|Z|",
        RateFormula::CountRatio,
        &keys,
        &worst,
    )?;
    println!("{table}");

    // Low frequency: the series R0 + C model, at 1 mHz.
    let s = C64::new(0.0, 2.0 * PI * 1e-3);
    let z = exact.impedance(s)?;
    let rc = (z - (1.0 / (s * lf.c) + lf.r0)).norm() / z.norm();
    println!("1 mHz: |Z − (R0 + 1/(iωC))|/|Z| = {rc:.3e}");

    // Expectations (the `frequency-response` scene's, which sweeps 61
    // frequencies at 2000 cells): FD within 1e-3 of exact and converging at
    // order 2 (within 0.1; seen 1.97, 1.99); R0 + 1/(iωC) within 1e-8 at
    // 1 mHz; the corner within [1.0, 1.2] Hz.
    let mut failed = Vec::new();
    let order = table.last_order(0).ok_or("fewer than two levels")?;
    if worst[2] > 1e-3 || !table.is_monotone_decreasing(0) || (order - 2.0).abs() > 0.1 {
        failed.push(format!(
            "FD vs exact: max |ΔZ|/|Z| {worst:?}, orders {:?}",
            table.orders(0)
        ));
    }
    if rc > 1e-8 {
        failed.push(format!("low-frequency RC gap {rc:e} > 1e-8"));
    }
    if !(1.0..=1.2).contains(&corner_hz) {
        failed.push(format!("corner {corner_hz} Hz outside [1.0, 1.2]"));
    }
    if failed.is_empty() {
        println!("FD → exact at order {order:.3}: expectations hold");
        Ok(())
    } else {
        Err(failed.join("; ").into())
    }
}
