//! The forward models of a fit: what the exact engine predicts for each
//! [`DataKind`], in the space the residuals are formed in (the traces from
//! the 3D FD instead when [`ForwardOptions::traces`] names it:
//! [`super::fd_forward`], the same superposition on the FD's step response).
//!
//! ```text
//! impedance:  ln|Z(2πi f)| and arg Z(2πi f) [rad]   (ExactSolution::impedance, any electrode)
//! current:    I(t) = C_geo v′(t) + I_reg(t)          (Quantity::CurrentRegular)
//! tip:        tip(t)                                (Quantity::Tip, small deflection [paper Eq (59)])
//! ```
//!
//! A trace's voltage is taken piecewise linear between its samples (v = 0
//! before the first sample, a jump to v₀ there). With g = L⁻¹[H/s] the unit
//! step response and ρ = L⁻¹[H/s²] the unit ramp response, superposition
//! is exact for that input:
//!
//! ```text
//! y(t_i) = v₀ g(t_i − t₀) + Σ_{k<i} m_k [ρ(t_i − t_k) − ρ(t_i − t_{k+1})],
//! m_k = (v_{k+1} − v_k)/(t_{k+1} − t_k)
//! ```
//!
//! g and ρ are inverted by fixed Talbot at each distinct lag t_i − t_k
//! (a uniform trace of N samples has N lags). The current's displacement
//! part C_geo v′ uses the slope of the segment ending at t_i.

use std::f64::consts::PI;

use super::data::{DataKind, Dataset};
use super::fd_forward::fd_trace;
use super::options::{ForwardOptions, TraceEngine};
use super::superpose::superpose;
use crate::beam::Beam;
use crate::error::{finite, Result};
use crate::exact::inversion::talbot_nodes;
use crate::exact::{ExactSolution, Quantity, C64};
use crate::params::Params;

/// The observable of row `i` of `data` in residual space (see the module doc):
/// impedance rows give two entries (ln|Z|, arg Z in rad), traces one.
pub fn observed(data: &Dataset) -> Vec<f64> {
    match data.kind {
        DataKind::Impedance => data
            .a
            .iter()
            .map(|z| z.ln())
            .chain(data.b.iter().map(|ph| ph.to_radians()))
            .collect(),
        DataKind::Current | DataKind::Tip => data.b.clone(),
    }
}

/// The prediction of `data` at parameters `p`, in the order of [`observed`]:
/// the exact engine, or for traces the FD when `opts.traces` names it
/// ([`super::fd_forward`]).
pub fn predict(p: &Params, data: &Dataset, opts: &ForwardOptions) -> Result<Vec<f64>> {
    if let (TraceEngine::Fd(fd), DataKind::Current | DataKind::Tip) = (&opts.traces, data.kind) {
        let out = fd_trace(p, data, opts, fd)?;
        for v in &out {
            finite("identify.forward (fd)", data.kind.name(), *v)?;
        }
        return Ok(out);
    }
    let ex = ExactSolution::new(p, opts.electrode, opts.modes)?;
    let out = match data.kind {
        DataKind::Impedance => {
            let zs = data
                .x
                .iter()
                .map(|&f| ex.impedance(C64::new(0.0, 2.0 * PI * f)))
                .collect::<Result<Vec<_>>>()?;
            zs.iter()
                .map(|z| z.norm().ln())
                .chain(zs.iter().map(|z| z.arg()))
                .collect()
        }
        DataKind::Current => {
            let mut y = trace(&ex, &Quantity::CurrentRegular, data, opts.talbot_nodes)?;
            let c_geo = ex.geometric_capacitance();
            for (i, yi) in y.iter_mut().enumerate().skip(1) {
                *yi += c_geo * (data.a[i] - data.a[i - 1]) / (data.x[i] - data.x[i - 1]);
            }
            y
        }
        DataKind::Tip => {
            let beam = Beam::from_params(p, opts.inertia)?;
            let q = Quantity::Tip {
                coupling: opts.coupling,
                beam,
            };
            trace(&ex, &q, data, opts.talbot_nodes)?
        }
    };
    for v in &out {
        finite("identify.forward", data.kind.name(), *v)?;
    }
    Ok(out)
}

/// L⁻¹[H(s)/s^power](u) by fixed Talbot (0 for u ≤ 0).
fn inverse(ex: &ExactSolution, q: &Quantity, u: f64, power: i32, nodes: usize) -> Result<f64> {
    if u <= 0.0 {
        return Ok(0.0);
    }
    let mut acc = 0.0;
    for (s, w) in talbot_nodes(u, nodes) {
        acc += (w * ex.transfer(q, s)? / s.powi(power)).re;
    }
    Ok(acc)
}

/// The exact engine's response of `q` to the piecewise-linear voltage of
/// `data`: step and ramp responses by Talbot at every distinct lag.
fn trace(ex: &ExactSolution, q: &Quantity, data: &Dataset, nodes: usize) -> Result<Vec<f64>> {
    superpose(data, &mut |u| inverse(ex, q, u, 1, nodes), &mut |u| {
        inverse(ex, q, u, 2, nodes)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::{ElectrodeProfile, Inversion, ModeCounts};
    use crate::signal::VoltageInput;

    /// A trace sampled from a step input at t₀ = 0 (v = 1 from the first
    /// sample on) reproduces the engine's own step response (both Talbot:
    /// only the superposition is under test; 1e-9 of the peak).
    #[test]
    fn trace_of_a_step_matches_engine_step_response() {
        let p = Params::default();
        let opts = ForwardOptions {
            electrode: ElectrodeProfile::Linear { a_l: 0.5 },
            modes: ModeCounts { ny: 1, nz: 8 },
            ..ForwardOptions::default()
        };
        let ts: Vec<f64> = (0..20).map(|i| 0.02 * i as f64).collect();
        let d = Dataset {
            kind: DataKind::Tip,
            file: "t".into(),
            x: ts.clone(),
            a: vec![1.0; ts.len()],
            b: vec![0.0; ts.len()],
            lines: vec![0; ts.len()],
        };
        let y = predict(&p, &d, &opts).unwrap();
        let ex = ExactSolution::new(&p, opts.electrode, opts.modes).unwrap();
        let beam = Beam::from_params(&p, opts.inertia).unwrap();
        let q = Quantity::Tip {
            coupling: opts.coupling,
            beam,
        };
        let input = VoltageInput::Constant { value: 1.0 };
        let peak = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(peak > 0.0);
        for (t, yi) in ts.iter().zip(&y) {
            let r = ex
                .response(&q, &input, *t, Inversion::Talbot { nodes: 24 })
                .unwrap();
            assert!((r - yi).abs() <= 1e-9 * peak, "t = {t}: {r} vs {yi}");
        }
    }

    /// A ramp of slope m is m·ρ: linear in the slope, and the piecewise
    /// superposition of a ramp split into many segments equals one segment
    /// (to the Talbot accuracy, 1e-8 of the peak).
    #[test]
    fn trace_of_a_ramp_is_independent_of_its_sampling() {
        let p = Params::default();
        let opts = ForwardOptions::default();
        let mk = |ts: Vec<f64>| Dataset {
            kind: DataKind::Current,
            file: "r".into(),
            a: ts.iter().map(|t| 2.0 * t).collect(),
            b: vec![0.0; ts.len()],
            lines: vec![0; ts.len()],
            x: ts,
        };
        let fine = mk((0..=10).map(|i| 0.05 * i as f64).collect());
        let coarse = mk(vec![0.0, 0.5]);
        let yf = predict(&p, &fine, &opts).unwrap();
        let yc = predict(&p, &coarse, &opts).unwrap();
        let peak = yf.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(
            (yf[10] - yc[1]).abs() <= 1e-8 * peak,
            "{} vs {}",
            yf[10],
            yc[1]
        );
    }
}
