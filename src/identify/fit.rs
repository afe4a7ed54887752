//! The fit: weighted residuals in log-parameters, Levenberg–Marquardt,
//! then the Gauss–Newton covariance and the weakest direction.
//!
//! ```text
//! θ_i = ln p_i (i ∈ free),  r_j(θ) = (model_j(θ) − data_j)/σ_j,   min ½‖r‖²
//! J = ∂r/∂θ (central differences, step 1e-5 in θ: error ~1e-10 relative)
//! J = U S Vᵀ,  Cov(θ) = s² V S⁻² Vᵀ,  s² = 1 with `noise`, else χ²/(m − n)
//! std(p_i) = p_i √Cov_ii,    corr_ij = Cov_ij/√(Cov_ii Cov_jj)
//! weakest: v = V[:, n−1] (smallest S), e = v/max|v_k| (largest e > 0),
//!          relative_std of Π p_k^{e_k} = s/(S_{n−1} max|v_k|)
//! ```
//!
//! Derivatives are central differences in θ, not complex steps: the exact
//! engine is complex-valued already (its impedance is a complex function of
//! s, evaluated in `C64`), and a complex step in a parameter would need a
//! second, independent imaginary unit (bicomplex numbers) through every
//! kernel. The model is analytic in θ, so the difference error is
//! O(δ²) ≈ 1e-10 relative, far below the 1e-2 statistics it feeds.

use nalgebra::{DMatrix, DVector};

use super::data::{DataKind, Dataset};
use super::forward::{observed, predict};
use super::keys;
use super::lm::{minimise, LmOptions};
use super::options::ForwardOptions;
use crate::error::{Error, Result};
use crate::params::Params;

/// The relative 1σ above which the weakest direction is not identifiable.
pub const IDENTIFIABLE_RELATIVE_STD: f64 = 0.3;

/// Cap on reported log-standard deviations (a rank-deficient Jacobian).
pub const STD_CAP: f64 = 1e12;

/// What to fit.
#[derive(Debug, Clone, PartialEq)]
pub struct FitSetup {
    /// Every parameter not freed takes this value.
    pub base: Params,
    /// The freed keys ([`keys::FREE_KEYS`]), in report order.
    pub free: Vec<String>,
    /// Start values of the freed keys (the others start at `base`).
    pub start: Vec<(String, f64)>,
    /// Relative noise σ (see [`noise_sigmas`]); `None`: weights from the residuals.
    pub noise: Option<f64>,
    /// Forward-model options.
    pub forward: ForwardOptions,
    /// Stopping rules.
    pub lm: LmOptions,
}

/// The weakest direction of the fit.
#[derive(Debug, Clone, PartialEq)]
pub struct WeakestDirection {
    /// Exponent per freed key (largest |e| = 1).
    pub exponents: Vec<f64>,
    /// 1σ relative uncertainty of Π p_k^{e_k}.
    pub relative_std: f64,
    /// `relative_std` ≤ [`IDENTIFIABLE_RELATIVE_STD`].
    pub identifiable: bool,
    /// A sentence naming the combination and its uncertainty.
    pub sentence: String,
}

/// The outcome of a fit.
#[derive(Debug, Clone, PartialEq)]
pub struct FitResult {
    /// Freed keys.
    pub keys: Vec<String>,
    /// Estimates.
    pub values: Vec<f64>,
    /// 1σ of each estimate (p·σ_θ).
    pub std: Vec<f64>,
    /// Covariance of the log-parameters θ.
    pub cov_log: Vec<Vec<f64>>,
    /// Correlation matrix (free order).
    pub correlation: Vec<Vec<f64>>,
    /// The least-determined combination.
    pub weakest: WeakestDirection,
    /// χ²/(m − n).
    pub chi2_per_dof: f64,
    /// LM iterations.
    pub iterations: usize,
    /// Cost history.
    pub history: Vec<f64>,
    /// The weights came from the given noise (else from the residuals).
    pub noise_given: bool,
    /// Per dataset: the fitted model in the residual space of [`observed`].
    pub fitted: Vec<Vec<f64>>,
    /// Per dataset: the normalised residuals (model − data)/σ.
    pub normalised_residuals: Vec<Vec<f64>>,
    /// The parameters at the estimate.
    pub params: Params,
}

/// σ of each observable of `data` for relative noise `relative`: impedance
/// rows σ on ln|Z| and on arg Z \[rad\]; traces σ·max|y| (relative to full scale).
pub fn noise_sigmas(data: &Dataset, relative: f64) -> Vec<f64> {
    let obs = observed(data);
    match data.kind {
        DataKind::Impedance => vec![relative; obs.len()],
        _ => {
            let full = obs.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            vec![relative * full.max(f64::MIN_POSITIVE); obs.len()]
        }
    }
}

fn with_theta(setup: &FitSetup, theta: &DVector<f64>) -> Result<Params> {
    let mut p = setup.base.clone();
    for (k, t) in setup.free.iter().zip(theta.iter()) {
        keys::set(&mut p, k, t.exp())?;
    }
    Ok(p)
}

/// Fits `setup.free` to `data`.
pub fn fit(setup: &FitSetup, data: &[Dataset]) -> Result<FitResult> {
    let n = setup.free.len();
    let rows: usize = data.iter().map(Dataset::len).sum();
    let m: usize = data.iter().map(Dataset::residual_count).sum();
    if n == 0 || rows < n {
        return Err(Error::invalid(
            "identify.free",
            n,
            &format!("1 ..= {rows} keys (at least as many data points as free parameters)"),
        ));
    }
    let mut p0 = setup.base.clone();
    for (k, v) in &setup.start {
        keys::set(&mut p0, k, *v)?;
    }
    let theta0 = setup
        .free
        .iter()
        .map(|k| {
            let v = keys::get(&p0, k)?;
            if v.is_finite() && v > 0.0 {
                Ok(v.ln())
            } else {
                Err(Error::invalid(
                    k,
                    v,
                    "finite and > 0 (fitted as its logarithm)",
                ))
            }
        })
        .collect::<Result<Vec<_>>>()?;
    let obs: Vec<Vec<f64>> = data.iter().map(observed).collect();
    let sig: Vec<Vec<f64>> = data
        .iter()
        .map(|d| noise_sigmas(d, setup.noise.unwrap_or(1.0)))
        .collect();
    let model = |theta: &DVector<f64>| -> Result<Vec<Vec<f64>>> {
        let p = with_theta(setup, theta)?;
        data.iter()
            .map(|d| predict(&p, d, &setup.forward))
            .collect()
    };
    let residuals = |theta: &DVector<f64>| -> Result<DVector<f64>> {
        let y = model(theta)?;
        let mut r = Vec::with_capacity(m);
        for ((yd, od), sd) in y.iter().zip(&obs).zip(&sig) {
            for ((a, b), s) in yd.iter().zip(od).zip(sd) {
                r.push((a - b) / s);
            }
        }
        Ok(DVector::from_vec(r))
    };
    let jacobian = |theta: &DVector<f64>, _r: &DVector<f64>| -> Result<DMatrix<f64>> {
        let h = 1e-5;
        let mut j = DMatrix::zeros(m, n);
        for c in 0..n {
            let mut tp = theta.clone();
            let mut tm = theta.clone();
            tp[c] += h;
            tm[c] -= h;
            let col = (residuals(&tp)? - residuals(&tm)?) / (2.0 * h);
            j.set_column(c, &col);
        }
        Ok(j)
    };
    let out = minimise(
        "identify (Levenberg–Marquardt)",
        DVector::from_vec(theta0),
        &residuals,
        &jacobian,
        setup.lm,
    )?;
    let dof = (m.saturating_sub(n)).max(1) as f64;
    let chi2 = out.residuals.norm_squared();
    let chi2_per_dof = chi2 / dof;
    let s2 = if setup.noise.is_some() {
        1.0
    } else {
        chi2_per_dof
    };
    let no_svd = || Error::NonFinite {
        stage: "identify".into(),
        quantity: "SVD of the Jacobian".into(),
        value: f64::NAN,
    };
    let svd = nalgebra::linalg::SVD::try_new(
        out.jacobian.clone(),
        false,
        true,
        5.0 * f64::EPSILON,
        10_000,
    )
    .ok_or_else(no_svd)?;
    let v_t = svd.v_t.ok_or_else(no_svd)?;
    let sv = &svd.singular_values;
    let smax = sv.max();
    let inv2: Vec<f64> = sv
        .iter()
        .map(|&s| {
            let s = s.max(smax * 1e-22);
            (s2 / (s * s)).min(STD_CAP * STD_CAP)
        })
        .collect();
    let mut cov = vec![vec![0.0; n]; n];
    for (i, row) in cov.iter_mut().enumerate() {
        for (j, c) in row.iter_mut().enumerate() {
            *c = (0..n).map(|k| v_t[(k, i)] * v_t[(k, j)] * inv2[k]).sum();
        }
    }
    let std_log: Vec<f64> = (0..n).map(|i| cov[i][i].sqrt().min(STD_CAP)).collect();
    let correlation = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| (cov[i][j] / (std_log[i] * std_log[j])).clamp(-1.0, 1.0))
                .collect()
        })
        .collect();
    let kmin = (0..sv.len())
        .min_by(|&a, &b| sv[a].total_cmp(&sv[b]))
        .unwrap_or(0);
    let v: Vec<f64> = (0..n).map(|i| v_t[(kmin, i)]).collect();
    let vmax_i = (0..n)
        .max_by(|&a, &b| v[a].abs().total_cmp(&v[b].abs()))
        .unwrap_or(0);
    let scale = v[vmax_i];
    let exponents: Vec<f64> = v.iter().map(|x| x / scale).collect();
    let relative_std = (inv2[kmin].sqrt() / scale.abs()).min(STD_CAP);
    let identifiable = relative_std <= IDENTIFIABLE_RELATIVE_STD;
    let combo = setup
        .free
        .iter()
        .zip(&exponents)
        .filter(|(_, e)| e.abs() >= 0.005)
        .map(|(k, e)| format!("{k}^{e:.2}"))
        .collect::<Vec<_>>()
        .join(" · ");
    let sentence = if identifiable {
        format!(
            "identifiable: the weakest combination {combo} is fixed to {:.3} (1σ, relative)",
            relative_std
        )
    } else {
        format!(
            "not identifiable: the data do not fix the combination {combo} (1σ relative {:.3e} > {IDENTIFIABLE_RELATIVE_STD}); only the other combinations of {} are determined",
            relative_std,
            setup.free.join(", ")
        )
    };
    let params = with_theta(setup, &out.theta)?;
    let values: Vec<f64> = out.theta.iter().map(|t| t.exp()).collect();
    let std = values.iter().zip(&std_log).map(|(v, s)| v * s).collect();
    let fitted = model(&out.theta)?;
    let mut normalised_residuals = vec![];
    let mut off = 0;
    for d in data {
        let c = d.residual_count();
        normalised_residuals.push(out.residuals.as_slice()[off..off + c].to_vec());
        off += c;
    }
    Ok(FitResult {
        keys: setup.free.clone(),
        values,
        std,
        cov_log: cov,
        correlation,
        weakest: WeakestDirection {
            exponents,
            relative_std,
            identifiable,
            sentence,
        },
        chi2_per_dof,
        iterations: out.iterations,
        history: out.history,
        noise_given: setup.noise.is_some(),
        fitted,
        normalised_residuals,
        params,
    })
}
