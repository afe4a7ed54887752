//! The 3D FD engine ([`crate::fd`], physical family: blocking electrodes,
//! insulating side faces) as the forward model of the time traces
//! (`current`, `tip`), on a grid the caller names.
//!
//! The FD solves the same linear problem as the exact engine, so it is
//! linear and time-invariant in V_I: one run under a unit step (V_I = 1
//! from t = 0, the consistent start ψ = 0 with φ the Laplace solution of the
//! electrode data) gives the step response on the step grid u_n = n·dt, and
//! the data's piecewise-linear voltage enters through the same superposition
//! as on the exact path (the `forward` module):
//!
//! ```text
//! y(t_i) = v₀ g(t_i − t₀) + Σ_{k<i} m_k [ρ(t_i − t_k) − ρ(t_i − t_{k+1})]
//! tip:      g_n = tip_FD(u_n),  ρ_n = Σ_{m<n} dt (g_m + g_{m+1})/2   (trapezoid, O(dt²))
//! current:  Q_n = ∬ q_e(+h) dA of the FD,  C_geo = Q_0 (the FD's own geometric capacitance),
//!           ρ_n = Q_n − Q_0 (= L⁻¹[Î_reg/s²], no quadrature),
//!           g_n = (Q_{n+1} − Q_{n−1})/(2 dt)  (= I_reg, only with v₀ ≠ 0),
//!           I(t_i) = C_geo m_{i−1} + the superposition     (as the exact path)
//! tip_FD = ∫₀ᴸ (L − z) M(z) dz/(YI)   [paper Eq (59)], M(z_k) of
//!          fd::diagnostics (paper_eq39 or charge_eigenstress), trapezoid in z
//! ```
//!
//! Every lag t_i − t_k must be a multiple of dt: then the superposition is
//! exact for the discrete scheme too (it is shift-invariant by whole
//! steps), and the FD's error against the exact forward is its own
//! discretisation error — O(h_x² + h_z² + dt²) for TR-BDF2 on smoothly graded
//! grids, the trapezoid in time and in z included (tested with the observed
//! order in `tests/library/identify_fd.rs`).
//!
//! Cost: one FD run of ⌈(t_last − t_first)/dt⌉ (+1 for the current) steps
//! per forward evaluation, whatever the number of samples, and a Poisson
//! solve at every step for the output. A fit evaluates the forward model
//! 2n + 1 times per Levenberg–Marquardt iteration (central differences in
//! n free log-parameters).

use super::data::{DataKind, Dataset};
use super::options::{FdForward, ForwardOptions};
use super::superpose::superpose;
use crate::beam::Beam;
use crate::error::{Error, Result};
use crate::exact::Coupling;
use crate::fd::diagnostics::{electrode_charge_density, fd_moment, fd_moment_charge_eigenstress};
use crate::fd::{integrate, BoundaryFamily, RunOptions};
use crate::mesh::{Grid, Side};
use crate::params::Params;
use crate::signal::VoltageInput;

/// The step index of lag `u` \[s\] on the grid of `dt`, or the error naming it.
fn step_index(u: f64, dt: f64) -> Result<usize> {
    let n = (u / dt).round();
    if u.is_finite() && u >= 0.0 && (u - n * dt).abs() <= 1e-9 * dt.max(u) && n <= 1e9 {
        Ok(n as usize)
    } else {
        Err(Error::invalid(
            "identify.fd.dt",
            dt,
            &format!("a step dividing every lag of the data (lag {u:e} s is not a multiple)"),
        ))
    }
}

/// The per-step series of the FD under a unit step: the tip \[m/V\] or the
/// +h electrode's total charge \[C/V\] at u_n = n·dt, n = 0 ..= steps.
fn step_series(
    p: &Params,
    kind: DataKind,
    opts: &ForwardOptions,
    fd: &FdForward,
    steps: usize,
) -> Result<Vec<f64>> {
    let grid = Grid::new(p, fd.cells, fd.spacing)?;
    let family = BoundaryFamily::Physical {
        input: VoltageInput::Constant { value: 1.0 },
        electrodes: opts.electrode,
        electrode_field: None,
    };
    let times = (0..=steps).map(|n| n as f64 * fd.dt).collect();
    let sol = integrate(&grid, p, family, &RunOptions::new(fd.scheme, fd.dt, times))?;
    let (vy, vz, zs) = (grid.y.volumes(), grid.z.volumes(), grid.z.nodes());
    match kind {
        DataKind::Tip => {
            let beam = Beam::from_params(p, opts.inertia)?;
            sol.psi
                .iter()
                .map(|psi| {
                    let m = match opts.coupling {
                        Coupling::PaperEq39 => fd_moment(p, &grid, psi)?,
                        Coupling::ChargeEigenstress { alpha0 } => {
                            fd_moment_charge_eigenstress(p, &grid, psi, alpha0)?
                        }
                    };
                    // [paper Eq (59)], trapezoid on the z nodes (dual volumes).
                    let tip: f64 = (0..zs.len()).map(|k| vz[k] * (p.l - zs[k]) * m[k]).sum();
                    Ok(tip / beam.yi)
                })
                .collect()
        }
        _ => sol
            .phi
            .iter()
            .zip(&sol.psi)
            .map(|(phi, psi)| {
                let q = electrode_charge_density(&grid, phi, psi, p.kappa_e, Side::High)?;
                Ok(q.indexed_iter()
                    .map(|((j, k), v)| vy[j] * vz[k] * v)
                    .sum::<f64>())
            })
            .collect(),
    }
}

/// The FD prediction of a `current` or `tip` trace at parameters `p` (module doc).
///
/// ```
/// use ipmc3d::exact::Coupling;
/// use ipmc3d::fd::Scheme;
/// use ipmc3d::identify::{fd_trace, predict, DataKind, Dataset, FdForward, ForwardOptions};
/// use ipmc3d::mesh::{Side, Spacing, Stretch};
/// use ipmc3d::params::Params;
/// let p = Params::default();
/// // 0 → 0.1 V in 0.1 s, then held; 1 s in steps of 25 ms.
/// let ts: Vec<f64> = (0..41).map(|i| 0.025 * i as f64).collect();
/// let data = Dataset {
///     kind: DataKind::Tip,
///     file: "ramp".into(),
///     a: ts.iter().map(|t| 0.1 * (t / 0.1).min(1.0)).collect(),
///     b: vec![0.0; 41],
///     lines: vec![0; 41],
///     x: ts,
/// };
/// let opts = ForwardOptions {
///     coupling: Coupling::ChargeEigenstress { alpha0: 1e-3 },
///     ..ForwardOptions::default()
/// };
/// let tanh = Spacing::Tanh { toward: Side::Both, stretch: Stretch::Factor(5.0) };
/// let fd = FdForward {
///     cells: [32, 3, 3],
///     spacing: [tanh, Spacing::Uniform, Spacing::Uniform],
///     scheme: Scheme::TrBdf2,
///     dt: 0.025,
/// };
/// let y_fd = fd_trace(&p, &data, &opts, &fd).unwrap();
/// let y_ex = predict(&p, &data, &opts).unwrap();
/// // 32 x-cells: the held tip within 6 % (the gap falls at order 2 with the cells).
/// assert!((y_fd[40] / y_ex[40] - 1.0).abs() < 0.06, "{} vs {}", y_fd[40], y_ex[40]);
/// ```
pub fn fd_trace(
    p: &Params,
    data: &Dataset,
    opts: &ForwardOptions,
    fd: &FdForward,
) -> Result<Vec<f64>> {
    if data.kind == DataKind::Impedance {
        return Err(Error::invalid(
            "identify.forward",
            "fd for impedance data",
            "current or tip data (impedance rows use the exact engine)",
        ));
    }
    let t0 = data.x[0];
    let last = data
        .x
        .iter()
        .map(|t| step_index(t - t0, fd.dt))
        .collect::<Result<Vec<_>>>()?
        .into_iter()
        .max()
        .unwrap_or(0);
    let dt = fd.dt;
    let index = |u: f64| step_index(u, dt);
    match data.kind {
        DataKind::Tip => {
            let g = step_series(p, DataKind::Tip, opts, fd, last)?;
            let mut rho = vec![0.0; g.len()];
            for n in 1..g.len() {
                rho[n] = rho[n - 1] + 0.5 * dt * (g[n - 1] + g[n]);
            }
            superpose(data, &mut |u| Ok(g[index(u)?]), &mut |u| Ok(rho[index(u)?]))
        }
        _ => {
            let q = step_series(p, DataKind::Current, opts, fd, last + 1)?;
            let c_geo = q[0];
            let mut y = superpose(
                data,
                &mut |u| {
                    let n = index(u)?;
                    Ok(if n == 0 {
                        0.0
                    } else {
                        (q[n + 1] - q[n - 1]) / (2.0 * dt)
                    })
                },
                &mut |u| {
                    let n = index(u)?;
                    Ok(if n == 0 { 0.0 } else { q[n] - c_geo })
                },
            )?;
            for (i, yi) in y.iter_mut().enumerate().skip(1) {
                *yi += c_geo * (data.a[i] - data.a[i - 1]) / (data.x[i] - data.x[i - 1]);
            }
            Ok(y)
        }
    }
}
