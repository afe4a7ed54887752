//! The physical FD family (`fd::integrate`, blocking electrodes) against the
//! exact solution: 1D-like runs at a·h = 10 and 50, and a 3D run with the
//! linear attenuation A(z) = 1 + (a_L − 1)z/L.
//!
//! Parameters: `Mms::unit_params` (h = 0.5 m, W = L = 1 m, d = 1 m²/s) with
//! K = d a² chosen for the a·h wanted — the same dimensionless problem as
//! Table 1 with a thinner membrane (Table 1 itself is a·h = 5.2e3).

use super::*;
use crate::convergence::{ConvergenceTable, RateFormula};
use crate::fd::manufactured::Mms;
use crate::fd::{integrate, BoundaryFamily, RunOptions, Scheme};
use crate::mesh::{Grid, Side, Spacing, Stretch};
use crate::params::Params;
use crate::signal::VoltageInput;

fn unit(ah: f64) -> Params {
    let a = ah / 0.5;
    Mms::unit_params(1.0, a * a)
}

fn graded(p: &Params, cells: [usize; 3], stretch: f64) -> Grid {
    let sp = [
        Spacing::Tanh {
            toward: Side::Both,
            stretch: Stretch::Factor(stretch),
        },
        Spacing::Uniform,
        Spacing::Uniform,
    ];
    Grid::new(p, cells, sp).unwrap()
}

/// Steady state by backward Euler with dt = 1 s ≫ τ (≤ 0.025 s): after 30 steps
/// the slowest mode is down by (1 + 40)^−30, and the BE fixed point is the
/// discrete steady state — the error is spatial only.
fn fd_steady(p: &Params, g: &Grid, attenuate: bool) -> ndarray::Array3<f64> {
    let o = RunOptions::new(Scheme::BackwardEuler, 1.0, vec![30.0]);
    let fam = BoundaryFamily::Physical {
        input: VoltageInput::Constant { value: 1.0 },
        electrodes: if attenuate {
            ElectrodeProfile::Linear { a_l: p.a_l.at(1.0) }
        } else {
            ElectrodeProfile::Uniform
        },
        electrode_field: None,
    };
    integrate(g, p, fam, &o).unwrap().phi.remove(0)
}

/// Max |φ_FD − φ_exact|/(V/2) over nodes off the electrode planes (the FD
/// holds the exact electrode data there; the exact series is truncated there).
fn max_err(fd: &ndarray::Array3<f64>, ex: &ndarray::Array3<f64>) -> f64 {
    let nx = fd.dim().0;
    let mut e = 0.0f64;
    for ((i, j, k), v) in fd.indexed_iter() {
        if i > 0 && i + 1 < nx {
            e = e.max((v - ex[[i, j, k]]).abs() / 0.5);
        }
    }
    e
}

/// The observed order of the last pair of a halving sequence ([`ConvergenceTable`]).
fn rate(e: &[f64]) -> f64 {
    let levels: Vec<f64> = (0..e.len()).map(|k| k as f64).collect();
    ConvergenceTable::from_column("level", "error", RateFormula::Log2, &levels, e)
        .ok()
        .and_then(|t| t.last_order(0))
        .unwrap_or(f64::NAN)
}

/// 1D-like (E = 1), steady state, tanh-graded x: observed order 2.
/// Seen (nx = 32 … 256, tanh factor 3) a·h = 10: errors 4.68e-3 1.19e-3 2.97e-4
/// 7.44e-5 (rates 1.98 2.00 2.00); a·h = 50: 6.31e-3 1.60e-3 4.01e-4 1.00e-4
/// (rates 1.98 2.00 2.00).
#[test]
fn fd_vs_exact_1d_steady_order2() {
    for ah in [10.0, 50.0] {
        let p = unit(ah);
        let ex =
            ExactSolution::new(&p, ElectrodeProfile::Uniform, ModeCounts { ny: 1, nz: 1 }).unwrap();
        let v = VoltageInput::Constant { value: 1.0 };
        let errs: Vec<f64> = [32, 64, 128, 256]
            .iter()
            .map(|&n| {
                let g = graded(&p, [n, 3, 3], 3.0);
                let fd = fd_steady(&p, &g, false);
                let exact = ex.fields_on_grid(&g, &v, 30.0, 24).unwrap().phi;
                max_err(&fd, &exact)
            })
            .collect();
        println!("a·h = {ah}: errors {errs:?}, last rate {}", rate(&errs));
        assert!(errs.windows(2).all(|w| w[1] < w[0]), "{errs:?}");
        assert!((rate(&errs) - 2.0).abs() <= 0.15, "{errs:?}");
    }
}

/// 1D-like transient: sine input (V(0) = 0, f = 1/(4τ)) at t = τ and 2τ
/// (a·h = 10), TR-BDF2 at dt = τ/12 … τ/50 on a fine grid (nx = 2048, spatial floor ≈ 1e-6): FD →
/// exact at the scheme's order 2 in time, down to the spatial floor.
/// Seen: errors 2.67e-4 6.14e-5 1.55e-5 (rates 2.12 1.99).
/// (A step input is not used: the FD starts from φ = 0 on the electrodes, and
/// the trapezoidal stage averages the jump — a first-order O(dt) charge offset;
/// seen 3.7e-3 1.8e-3 9.1e-4, rate 1.00.)
#[test]
fn fd_vs_exact_1d_transient_converges() {
    let p = unit(10.0);
    let ex =
        ExactSolution::new(&p, ElectrodeProfile::Uniform, ModeCounts { ny: 1, nz: 1 }).unwrap();
    let tau = ex.charging_time(0.0).unwrap().tau;
    let g = graded(&p, [2048, 3, 3], 3.0);
    let v = VoltageInput::Sine {
        amplitude: 1.0,
        frequency: 0.25 / tau,
        phase: 0.0,
    };
    let times = [tau, 2.0 * tau];
    let exact: Vec<_> = times
        .iter()
        .map(|&t| ex.fields_on_grid(&g, &v, t, 24).unwrap().phi)
        .collect();
    let errs: Vec<f64> = [12usize, 25, 50]
        .iter()
        .map(|&n| {
            let o = RunOptions::new(Scheme::TrBdf2, tau / n as f64, times.to_vec());
            let fam = BoundaryFamily::Physical {
                input: v,
                electrodes: ElectrodeProfile::Uniform,
                electrode_field: None,
            };
            let s = integrate(&g, &p, fam, &o).unwrap();
            s.phi
                .iter()
                .zip(&exact)
                .map(|(a, b)| max_err(a, b))
                .fold(0.0, f64::max)
        })
        .collect();
    println!("transient errors {errs:?}, rate {}", rate(&errs));
    assert!(errs.windows(2).all(|w| w[1] < w[0]), "{errs:?}");
    assert!(errs[errs.len() - 1] < 5e-5, "{errs:?}");
    assert!((rate(&errs) - 2.0).abs() <= 0.15, "{errs:?}");
}

/// Error norms off the electrode planes, relative to V/2: (max, max over
/// z ∈ (L/4, 3L/4), volume-weighted L2), on the y mid-plane.
fn norms(g: &Grid, fd: &ndarray::Array3<f64>, ex: &ndarray::Array3<f64>, l: f64) -> [f64; 3] {
    let nx = fd.dim().0;
    let (mut emax, mut emid, mut l2, mut vol) = (0.0f64, 0.0f64, 0.0, 0.0);
    for ((i, j, k), v) in fd.indexed_iter() {
        if i == 0 || i + 1 == nx || j != 1 {
            continue;
        }
        let e = (v - ex[[i, j, k]]).abs() / 0.5;
        emax = emax.max(e);
        let z = g.z.nodes()[k];
        if z > 0.25 * l && z < 0.75 * l {
            emid = emid.max(e);
        }
        let w = g.x.volumes()[i] * g.z.volumes()[k];
        l2 += w * e * e;
        vol += w;
    }
    [emax, emid, (l2 / vol).sqrt()]
}

/// 3D (x–z) with the linear attenuation a_L = 0.5, steady state, a·h = 10,
/// x and z refined together. The electrode data have ∂zE = (a_L − 1)/L ≠ 0
/// where they meet the insulating faces z = 0, L (∂zφ = 0): the solution has
/// an r·log r corner singularity there, so the max norm over the box
/// converges at first order only; away from the corners (z ∈ (L/4, 3L/4))
/// and in the volume-weighted L2 norm the order is 2.
/// Seen (n = 16, 32, 64, 128): max 8.78e-3 2.28e-3 1.02e-3 4.95e-4 (last rate 1.04,
/// at the corner nodes x ≈ ±h, z = 0 or L); mid-z max 7.74e-3 2.00e-3 5.09e-4
/// 1.28e-4 (rates 1.95 1.97 1.99); L2 2.81e-3 7.02e-4 1.76e-4 4.40e-5 (rates 2.00 2.00 2.00).
#[test]
fn fd_vs_exact_3d_linear_attenuation_order2() {
    let p = unit(10.0);
    let a_l = p.a_l.at(1.0);
    // 2001 odd z-modes: the tail e^{−kπδ/L} at the nodes nearest the electrodes is < 1e-20.
    let ex = ExactSolution::new(
        &p,
        ElectrodeProfile::Linear { a_l },
        ModeCounts { ny: 1, nz: 4001 },
    )
    .unwrap();
    let v = VoltageInput::Constant { value: 1.0 };
    let rows: Vec<[f64; 3]> = [16, 32, 64, 128]
        .iter()
        .map(|&n| {
            let g = graded(&p, [n, 3, n], 2.0);
            let fd = fd_steady(&p, &g, true);
            let exact = ex.fields_on_grid(&g, &v, 30.0, 24).unwrap().phi;
            norms(&g, &fd, &exact, p.l)
        })
        .collect();
    for (q, name) in ["max", "mid-z max", "L2"].iter().enumerate() {
        let e: Vec<f64> = rows.iter().map(|r| r[q]).collect();
        println!("3D linear {name}: {e:?}, last rate {}", rate(&e));
        assert!(e.windows(2).all(|w| w[1] < w[0]), "{name}: {e:?}");
        let want = if q == 0 { 1.0 } else { 2.0 };
        assert!((rate(&e) - want).abs() <= 0.15, "{name}: {e:?}");
    }
}
