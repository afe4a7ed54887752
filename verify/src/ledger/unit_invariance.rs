//! Unit invariance: each formula evaluated in SI and in (mm, ms, mg, mC, K,
//! mmol), the second result converted back to SI. A dimensionally
//! consistent formula gives the same physical value to rounding.

use super::decl::{
    pin, ClaimDecl,
    Judgement::{HoldsIf, InScope, OutOfScope},
    Outcome, Topic,
};
use super::{LedgerInputs, Verdict};
use crate::error::Result;
use ipmc3d::model::potential::{Model, ModelOptions};
use ipmc3d::model::printed_moment::{Eq53Reading, PrintedMoment};
use ipmc3d::model::reading::ZFactorReading;
use ipmc3d::model::wavenumbers::Wavenumbers;
use ipmc3d::params::{InertiaReading, Params};
use ipmc3d::signal::VoltageInput;
use ipmc3d::units::{convert_params, Dim, UnitSystem};

/// Relative change of a physical result under the change of units.
pub const UNIT_TOL: f64 = 1e-9;

/// What the unit claims share: the parameters and the voltage in SI and
/// in the milli system.
pub(super) struct Ctx {
    p: Params,
    v: f64,
    q: Params,
    vq: f64,
}

/// A formula of the parameters and the voltage.
type Formula = fn(&Params, f64) -> Result<f64>;

impl Ctx {
    /// `f` in SI against `f` in the milli system converted back (its result
    /// of dimension `dim`).
    fn invariance(&self, dim: Dim, f: Formula) -> Result<Outcome> {
        let si = f(&self.p, self.v)?;
        let back = MILLI.to_si(f(&self.q, self.vq)?, dim);
        Ok(Outcome::measured(
            (back - si).abs() / si.abs().max(f64::MIN_POSITIVE),
            format!(
                "SI {si:.6e}; evaluated in (mm, ms, mg, mC, K, mmol) and converted back {back:.6e}"
            ),
        ))
    }
}

const MILLI: UnitSystem = UnitSystem::MILLI;

fn context(inp: &LedgerInputs) -> Result<Ctx> {
    let p = &inp.params;
    let v = inp.input.peak().max(1e-3);
    Ok(Ctx {
        q: convert_params(p, &MILLI),
        vq: MILLI.from_si(v, Dim::VOLT),
        p: p.clone(),
        v,
    })
}

const UNITS: &str = "implicit in every formula: a physical law gives the same physical value in any consistent units";
const CONSISTENT: &str = "the formula is dimensionally consistent";

pub(super) const TOPIC: Topic<Ctx> = Topic {
    name: "unit_invariance",
    context,
    claims: &[
        ClaimDecl {
            id: "units_k_eq14",
            equations: "14",
            statement: CONSISTENT,
            paper: UNITS,
            regime: "any units",
            judgement: InScope,
            threshold: UNIT_TOL,
            pin: pin(Verdict::Holds, 0.0),
            eval: |c| c.invariance(Dim([0, -1, 0, 0, 0, 0]), |p, _| Ok(p.derived()?.k)),
        },
        ClaimDecl {
            id: "units_a_eq18",
            equations: "18",
            statement: CONSISTENT,
            paper: UNITS,
            regime: "any units",
            judgement: InScope,
            threshold: UNIT_TOL,
            pin: pin(Verdict::Holds, 0.0),
            eval: |c| c.invariance(Dim([-1, 0, 0, 0, 0, 0]), |p, _| Ok(p.derived()?.a)),
        },
        ClaimDecl {
            id: "units_alpha2_eq24",
            equations: "24",
            statement: CONSISTENT,
            paper: UNITS,
            regime: "any units",
            judgement: InScope,
            threshold: UNIT_TOL,
            pin: pin(Verdict::Holds, 0.0),
            eval: |c| c.invariance(Dim([-1, 0, 0, 0, 0, 0]), |p, _| Ok(Wavenumbers::new(p, &p.derived()?, 0.5).alpha2)),
        },
        ClaimDecl {
            id: "units_alpha3_sq_eq25",
            equations: "25",
            statement: CONSISTENT,
            paper: UNITS,
            regime: "any units",
            judgement: InScope,
            threshold: UNIT_TOL,
            pin: pin(Verdict::Holds, 0.0),
            eval: |c| c.invariance(Dim([-2, 0, 0, 0, 0, 0]), |p, v| Ok(Wavenumbers::new(p, &p.derived()?, p.a_l.at(v)).alpha3_sq)),
        },
        ClaimDecl {
            id: "units_phi_eq20",
            equations: "20, 21",
            statement: CONSISTENT,
            paper: UNITS,
            regime: "any units",
            judgement: InScope,
            threshold: UNIT_TOL,
            pin: pin(Verdict::Holds, 0.0),
            eval: |c| c.invariance(Dim::VOLT, phi_eq20),
        },
        ClaimDecl {
            id: "units_m_eq52_printed",
            equations: "52, 53, 54",
            statement: CONSISTENT,
            paper: UNITS,
            regime: "any units; Eq (53) as printed",
            judgement: InScope,
            threshold: UNIT_TOL,
            pin: pin(Verdict::Fails, 0.999),
            eval: |c| c.invariance(Dim::NEWTON_METRE, |p, v| m_eq52(p, v, Eq53Reading::Printed)),
        },
        ClaimDecl {
            id: "units_m_eq52_with_h",
            equations: "52, 53, 54",
            statement: CONSISTENT,
            paper: UNITS,
            regime: "any units",
            judgement: HoldsIf("an h restored in Eq (53) (1 − α̂1h·coth α̂1h)"),
            threshold: UNIT_TOL,
            pin: pin(Verdict::HoldsIf, 0.0),
            eval: |c| c.invariance(Dim::NEWTON_METRE, |p, v| m_eq52(p, v, Eq53Reading::WithH)),
        },
        ClaimDecl {
            id: "units_m_eq51",
            equations: "41, 51",
            statement: CONSISTENT,
            paper: UNITS,
            regime: "any units",
            judgement: InScope,
            threshold: UNIT_TOL,
            pin: pin(Verdict::Holds, 0.0),
            eval: |c| c.invariance(Dim::NEWTON_METRE, m_eq51),
        },
        ClaimDecl {
            id: "units_i_eq60_printed",
            equations: "60",
            statement: CONSISTENT,
            paper: UNITS,
            regime: "any units; Eq (60) as printed",
            judgement: InScope,
            threshold: UNIT_TOL,
            pin: pin(Verdict::Fails, 999.0),
            eval: |c| c.invariance(Dim([4, 0, 0, 0, 0, 0]), |p, _| Ok(InertiaReading::Eq60Printed.inertia(p.h, p.w, p.l))),
        },
        ClaimDecl {
            id: "units_i_standard",
            equations: "60",
            statement: CONSISTENT,
            paper: UNITS,
            regime: "any units",
            judgement: OutOfScope("W(2h)³/12 is the textbook second moment, not a formula of the paper: a control for the unit test"),
            threshold: UNIT_TOL,
            pin: pin(Verdict::OutOfScope, 0.0),
            eval: |c| c.invariance(Dim([4, 0, 0, 0, 0, 0]), |p, _| Ok(InertiaReading::Standard.inertia(p.h, p.w, p.l))),
        },
    ],
};

fn phi_eq20(p: &Params, v: f64) -> Result<f64> {
    let opts = ModelOptions {
        z_factor: ZFactorReading::CornerConsistent,
        ..ModelOptions::default()
    };
    let m = Model::new(p, VoltageInput::Constant { value: v }, opts)?;
    let d = m.derived();
    let pt = ipmc3d::field::Point::new(p.h - 2.0 / d.a, 0.4 * p.w, 0.6 * p.l, 0.0);
    Ok(m.eval(pt)?.phi)
}

fn m_eq52(p: &Params, v: f64, r: Eq53Reading) -> Result<f64> {
    Ok(PrintedMoment::new(p, &p.derived()?, r).eq52(0.5 * p.l, v)?)
}

fn m_eq51(p: &Params, v: f64) -> Result<f64> {
    let opts = ModelOptions {
        z_factor: ZFactorReading::Eq53Consistent,
        ..ModelOptions::default()
    };
    Ok(Model::new(p, VoltageInput::Constant { value: v }, opts)?
        .moment_separable(0.5 * p.l, 0.0)?)
}
