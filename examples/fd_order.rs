//! # Lesson 2: the finite-volume integrator converges to U1 at order 2
//!
//! What you learn: how to verify a numerical method against a known field —
//! drive the 3D finite-volume integrator with the closed-form model on the
//! faces and at t = 0, refine space and time together, and read the observed
//! order of accuracy off a `ConvergenceTable` (after deal.II's step-7).
//!
//! The integrator solves the paper's PDE for ψ = ∇²φ with φ from Poisson,
//!
//! ```text
//! ∂t ψ = d ∇²ψ − K ψ,   ∇²φ = ψ                        [paper Eq (16)]
//! ```
//!
//! second order in space (cell-centred differences) and in time (TR-BDF2).
//! The model's U1 part \[paper Eq (21)\] is a product of hyperbolic modes with
//! ∇²U1 = K̂ U1 \[paper Eq (26)\], an exact solution of Eq (16): with U1 as
//! the boundary and initial data (the *verification family*), the FD error
//! must fall by 4 per halving of the cells and of dt. The error
//!
//! ```text
//! e_n = max_nodes |φ_FD − φ_model| at t = 4 s,   p = log2(e_n / e_2n)
//! ```
//!
//! The paper's own thickness (Debye layer 17 nm in 178 µm) would need a
//! graded grid; a smaller strip with a dilute anion concentration keeps
//! a·h ≈ 5 so a uniform 8 … 64 cell grid resolves it and the run takes seconds.
//!
//! Run: `cargo run --release --example fd_order` (a few seconds).

use ipmc3d::convergence::{ConvergenceTable, RateFormula};
use ipmc3d::fd::manufactured::max_error;
use ipmc3d::fd::{integrate, BoundaryFamily, RunOptions, Scheme};
use ipmc3d::field::{Field, Point};
use ipmc3d::mesh::Grid;
use ipmc3d::model::potential::{Model, ModelOptions};
use ipmc3d::params::Params;
use ipmc3d::signal::VoltageInput;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // A 0.2 × 0.2 × 0.4 mm box with C⁻ = 1e-3 mol/m³: a·h ≈ 5.3. Every other
    // parameter is Table 1/2; Υ = γ = 0 there, so U2 = 0 and φ = k1 e^{−λt} U1.
    let p = Params {
        h: 1e-4,
        w: 2e-4,
        l: 4e-4,
        c_minus: 1e-3,
        harmonics: 1,
        ..Params::default()
    };
    let model = Model::new(
        &p,
        VoltageInput::Constant { value: 1.0 },
        ModelOptions::default(),
    )?;
    println!("a·h = {:.2}", model.derived().a * p.h);

    let scheme = Scheme::TrBdf2;
    let t_end = 4.0;
    let mut table =
        ConvergenceTable::new("cells in x", &["max |φ_FD − φ_U1| [V]"], RateFormula::Log2);
    for n in [8usize, 16, 32, 64] {
        // n × n/2 × n/2 cells; dt halves with the cell size so the time error
        // (also second order) shrinks at the same rate as the space error.
        let grid = Grid::uniform(&p, [n, n / 2, n / 2])?;
        let options = RunOptions::new(scheme, 8.0 / n as f64, vec![t_end]);
        // The verification family takes φ and ψ on the faces and at t = 0
        // from any `Field`; here the closed-form model itself.
        let run = integrate(
            &grid,
            &p,
            BoundaryFamily::Verification { field: &model },
            &options,
        )?;
        let error = max_error(&grid, &run.phi[0], t_end, &|q: Point| model.phi(q))?;
        table.add_row(n as f64, &[error])?;
    }
    // Each row: the key, the error and the order against the row above.
    println!("{table}");

    // Expectation: errors fall monotonically and the last observed order is
    // the scheme's declared order within 0.1 (seen 1.67, 1.91, 1.97:
    // the coarsest grid is not yet asymptotic).
    let declared = f64::from(scheme.order());
    let last = table.last_order(0).ok_or("fewer than two levels")?;
    if !table.is_monotone_decreasing(0) || (last - declared).abs() > 0.1 {
        return Err(format!(
            "observed order {last:.3}, declared {declared}; orders {:?}",
            table.orders(0)
        )
        .into());
    }
    println!("observed order {last:.3} (declared {declared}): expectation holds");
    Ok(())
}
