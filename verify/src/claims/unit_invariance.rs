//! Unit invariance: each formula evaluated in SI and in (mm, ms, mg, mC, K,
//! mmol), the second result converted back to SI. A dimensionally
//! consistent formula gives the same physical value to rounding.

use super::{Claim, LedgerInputs};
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

struct Formula {
    id: &'static str,
    equation: &'static str,
    dim: Dim,
    eval: fn(&Params, f64) -> Result<f64>,
}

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

const FORMULAS: [Formula; 10] = [
    Formula {
        id: "k_eq14",
        equation: "14",
        dim: Dim([0, -1, 0, 0, 0, 0]),
        eval: |p, _| Ok(p.derived()?.k),
    },
    Formula {
        id: "a_eq18",
        equation: "18",
        dim: Dim([-1, 0, 0, 0, 0, 0]),
        eval: |p, _| Ok(p.derived()?.a),
    },
    Formula {
        id: "alpha2_eq24",
        equation: "24",
        dim: Dim([-1, 0, 0, 0, 0, 0]),
        eval: |p, _| Ok(Wavenumbers::new(p, &p.derived()?, 0.5).alpha2),
    },
    Formula {
        id: "alpha3_sq_eq25",
        equation: "25",
        dim: Dim([-2, 0, 0, 0, 0, 0]),
        eval: |p, v| Ok(Wavenumbers::new(p, &p.derived()?, p.a_l.at(v)).alpha3_sq),
    },
    Formula {
        id: "phi_eq20",
        equation: "20, 21",
        dim: Dim::VOLT,
        eval: phi_eq20,
    },
    Formula {
        id: "m_eq52_printed",
        equation: "52, 53, 54",
        dim: Dim::NEWTON_METRE,
        eval: |p, v| m_eq52(p, v, Eq53Reading::Printed),
    },
    Formula {
        id: "m_eq52_with_h",
        equation: "52, 53, 54",
        dim: Dim::NEWTON_METRE,
        eval: |p, v| m_eq52(p, v, Eq53Reading::WithH),
    },
    Formula {
        id: "m_eq51",
        equation: "41, 51",
        dim: Dim::NEWTON_METRE,
        eval: m_eq51,
    },
    Formula {
        id: "i_eq60_printed",
        equation: "60",
        dim: Dim([4, 0, 0, 0, 0, 0]),
        eval: |p, _| Ok(InertiaReading::Eq60Printed.inertia(p.h, p.w, p.l)),
    },
    Formula {
        id: "i_standard",
        equation: "60",
        dim: Dim([4, 0, 0, 0, 0, 0]),
        eval: |p, _| Ok(InertiaReading::Standard.inertia(p.h, p.w, p.l)),
    },
];

pub(super) fn claims(inp: &LedgerInputs) -> Result<Vec<Claim>> {
    let u = UnitSystem::MILLI;
    let p = &inp.params;
    let q = convert_params(p, &u);
    let v = inp.input.peak().max(1e-3);
    let vq = u.from_si(v, Dim::VOLT);
    let mut out = Vec::new();
    for f in &FORMULAS {
        let si = (f.eval)(p, v)?;
        let back = u.to_si((f.eval)(&q, vq)?, f.dim);
        out.push(Claim::measured(
            &format!("units_{}", f.id),
            f.equation,
            "the formula is dimensionally consistent",
            (back - si).abs() / si.abs().max(f64::MIN_POSITIVE),
            UNIT_TOL,
            format!(
                "SI {si:.6e}; evaluated in (mm, ms, mg, mC, K, mmol) and converted back {back:.6e}"
            ),
        ));
    }
    Ok(out)
}
