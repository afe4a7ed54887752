//! The longitudinal surface-voltage attenuation a_L(V_I) \[paper Eq (19)\].
//!
//! The paper defines a_L only as "a continuous function of V_I(t) with values
//! in (0, 1]" and never gives it. ipmc3d offers a constant (the default) and a
//! saturating law; both are validated to stay inside (0, 1].

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// a_L(V_I): the fraction of the clamp voltage that reaches the tip z = L.
///
/// JSON: a bare number is a constant (`"a_L": 0.5`); the saturating law is
/// `"a_L": {"a0": 0.8, "a_inf": 0.3, "v_ref": 1.0}`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(untagged, deny_unknown_fields)]
pub enum Attenuation {
    /// a_L(V) = value for every V.
    Constant(f64),
    /// a_L(V) = a_inf + (a0 − a_inf)·exp(−|V|/v_ref): ideal electrodes at
    /// small voltage, more surface-resistance loss at large voltage.
    Saturating {
        /// a_L at V = 0 (in (0, 1]).
        a0: f64,
        /// a_L as |V| → ∞ (in (0, 1]).
        a_inf: f64,
        /// Voltage scale of the transition \[V\] (> 0).
        v_ref: f64,
    },
}

impl Default for Attenuation {
    /// 0.5: below the threshold 4W/L ≈ 0.857 of Table 1 above which
    /// α̂3² of Eq (25) turns negative, so the default model is the hyperbolic one.
    fn default() -> Self {
        Attenuation::Constant(0.5)
    }
}

fn in_unit_interval(v: f64) -> bool {
    v.is_finite() && v > 0.0 && v <= 1.0
}

impl Attenuation {
    /// a_L at input voltage `v` \[V\].
    pub fn at(&self, v: f64) -> f64 {
        match *self {
            Attenuation::Constant(a) => a,
            Attenuation::Saturating { a0, a_inf, v_ref } => {
                a_inf + (a0 - a_inf) * (-v.abs() / v_ref).exp()
            }
        }
    }

    /// Checks the law stays in (0, 1].
    pub fn validate(&self) -> Result<()> {
        match *self {
            Attenuation::Constant(a) if !in_unit_interval(a) => {
                Err(Error::invalid("a_L", a, "(0, 1]"))
            }
            Attenuation::Saturating { a0, .. } if !in_unit_interval(a0) => {
                Err(Error::invalid("a_L.a0", a0, "(0, 1]"))
            }
            Attenuation::Saturating { a_inf, .. } if !in_unit_interval(a_inf) => {
                Err(Error::invalid("a_L.a_inf", a_inf, "(0, 1]"))
            }
            Attenuation::Saturating { v_ref, .. } if !(v_ref.is_finite() && v_ref > 0.0) => {
                Err(Error::invalid("a_L.v_ref", v_ref, "> 0 V"))
            }
            _ => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    #[test]
    fn attenuation_saturating_limits() {
        let law = Attenuation::Saturating {
            a0: 0.8,
            a_inf: 0.3,
            v_ref: 1.0,
        };
        assert_eq!(law.at(0.0), 0.8);
        assert_abs_diff_eq!(law.at(50.0), 0.3, epsilon = 1e-15);
        assert_abs_diff_eq!(law.at(-1.0), (0.3 + 0.5 * (-1.0f64).exp()), epsilon = 1e-15);
    }

    #[test]
    fn attenuation_validate_rejects_outside_unit_interval() {
        for bad in [0.0, -0.1, 1.0001, f64::NAN] {
            let err = Attenuation::Constant(bad).validate().unwrap_err();
            assert!(err.to_string().contains("a_L"), "{err}");
            assert!(err.to_string().contains("(0, 1]"), "{err}");
        }
        assert!(Attenuation::Constant(1.0).validate().is_ok());
    }

    #[test]
    fn attenuation_json_number_or_object() {
        let a: Attenuation = serde_json::from_str("0.25").unwrap();
        assert_eq!(a, Attenuation::Constant(0.25));
        let b: Attenuation =
            serde_json::from_str(r#"{"a0": 0.9, "a_inf": 0.4, "v_ref": 2.0}"#).unwrap();
        assert_eq!(b.at(0.0), 0.9);
    }
}
