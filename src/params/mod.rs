//! The paper's parameters: Table 1 (physical), Table 2 (fitted), and the
//! constants the paper uses but never gives a value for.
//!
//! JSON keys are the paper's symbols (`F`, `kappa_e`, `C_minus`, `K_hat`, …),
//! SI units throughout. Every field has a default; a scene overrides by key.
//! [`Params::validate`] checks every range once, at the boundary; downstream
//! code trusts a validated `Params`.
//!
//! # Defaults for what the paper leaves unspecified
//!
//! | key | default | why |
//! |---|---|---|
//! | `K_hat` | a² = K/d (Eq 18) | the separation constant of ∇²U1 = K̂U1; with K̂ = a² the U1 profile is the Debye layer of Eq (17) and Eq (30) |
//! | `lambda` | K − d·K̂ | the only λ for which k1·e^{−λt}·U1 solves Eq (16) (0 when K̂ = a²) |
//! | `k1` | 1 | the only value for which Eq (20) meets the corner values of Eq (19) |
//! | `a_L` | constant 0.5 | inside (0, 1] and below 4W/L ≈ 0.857, where α̂3² of Eq (25) stays positive |
//! | `Upsilon`, `gamma` | all 0 | Table 2 gives only their combinations Υ̂2, Υ̂5, Υ̂6 and b_mnp; zero makes U2 vanish, scenes that exercise the series set them |
//! | `harmonics` | 16 | harmonics per axis of Eq (22) (m, n, p = 0 … 15) |
//! | `delta_V` | 0 | DESIGN.md: Table 1 scales are for ΔV = 0 |

mod attenuation;
mod derived;

pub use attenuation::Attenuation;
pub use derived::{Derived, InertiaReading};

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// Upper limit on harmonics per axis (memory and run-time guard; the
/// coefficient tensor holds harmonics³ numbers).
pub const MAX_HARMONICS: usize = 256;

/// All model parameters, SI units. Keys are the paper's symbols.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(default, deny_unknown_fields)]
pub struct Params {
    /// Faraday constant F \[C/mol\] (Table 1).
    #[serde(rename = "F")]
    pub faraday: f64,
    /// Gas constant R \[J/(mol·K)\] (Table 1).
    #[serde(rename = "R")]
    pub gas_constant: f64,
    /// Absolute temperature T \[K\] (Table 1).
    #[serde(rename = "T")]
    pub temperature: f64,
    /// Effective dielectric constant κe \[F/m\] (Table 1).
    pub kappa_e: f64,
    /// Anion concentration C⁻ \[mol/m³\] (Table 1).
    #[serde(rename = "C_minus")]
    pub c_minus: f64,
    /// Ionic diffusivity d \[m²/s\] (Table 1).
    pub d: f64,
    /// Volumetric change ΔV \[m³/mol\] (Eq 6; 0 for the Table 1 scales).
    #[serde(rename = "delta_V")]
    pub delta_v: f64,
    /// Young's modulus Y \[Pa\] (Table 1).
    #[serde(rename = "Y")]
    pub young: f64,
    /// Half-thickness h \[m\] (Table 1: 0.0889 mm).
    pub h: f64,
    /// Width W \[m\] (Table 1).
    #[serde(rename = "W")]
    pub w: f64,
    /// Length L \[m\] (Table 1).
    #[serde(rename = "L")]
    pub l: f64,
    /// μ of Eqs (23)–(24), must exceed 1 (Table 2).
    pub mu: f64,
    /// Separation constant K̂ \[1/m²\] of Eqs (23), (26), (27); `null` = a².
    #[serde(rename = "K_hat")]
    pub k_hat: Option<f64>,
    /// Amplitude k1 of Eq (20) \[dimensionless\].
    pub k1: f64,
    /// Decay rate λ \[1/s\] of Eq (20); `null` = K − d·K̂.
    pub lambda: Option<f64>,
    /// Attenuation a_L(V_I) of Eq (19).
    #[serde(rename = "a_L")]
    pub a_l: Attenuation,
    /// Υ1 … Υ8 of Eq (29) (units make each term of Ψ a potential \[V\]).
    #[serde(rename = "Upsilon")]
    pub upsilon: [f64; 8],
    /// γ1 … γ3 of Eq (29).
    pub gamma: [f64; 3],
    /// Harmonics per axis of the triple series Eq (22).
    pub harmonics: usize,
    /// Membrane resistance r_M(h) of Eq (34) (Table 2).
    #[serde(rename = "r_M")]
    pub r_m: f64,
    /// Transverse electrode resistance r_ew(W) of Eq (35) (Table 2).
    pub r_ew: f64,
    /// Longitudinal electrode resistance r_el(L) of Eq (36) (Table 2).
    pub r_el: f64,
    /// Coupling coefficient σ0 of Eq (39) (Table 2).
    pub sigma_0: f64,
    /// b_mnp of Eq (54) (Table 2's "B_mnp").
    pub b_mnp: f64,
    /// Υ̂2 of Eq (54) (Table 2).
    #[serde(rename = "Upsilon_hat_2")]
    pub upsilon_hat_2: f64,
    /// Υ̂5 of Eq (54) (Table 2).
    #[serde(rename = "Upsilon_hat_5")]
    pub upsilon_hat_5: f64,
    /// Υ̂6 of Eq (54) (Table 2).
    #[serde(rename = "Upsilon_hat_6")]
    pub upsilon_hat_6: f64,
    /// k_f of Eq (68) (Table 2).
    pub k_f: f64,
    /// τ_f \[s\] of Eq (68) (Table 2).
    pub tau_f: f64,
    /// k_g of Eq (69) (Table 2).
    pub k_g: f64,
    /// τ_g \[s\] of Eq (69) (Table 2).
    pub tau_g: f64,
}

impl Default for Params {
    /// Table 1 and Table 2 of the paper, plus the documented defaults above.
    fn default() -> Self {
        Params {
            faraday: 96458.0,
            gas_constant: 8.3143,
            temperature: 293.0,
            kappa_e: 1.34e-6,
            c_minus: 1200.0,
            d: 1.03e-11,
            delta_v: 0.0,
            young: 5.71e8,
            h: 0.0889e-3,
            w: 6.0e-3,
            l: 28.0e-3,
            mu: 2.4,
            k_hat: None,
            k1: 1.0,
            lambda: None,
            a_l: Attenuation::default(),
            upsilon: [0.0; 8],
            gamma: [0.0; 3],
            harmonics: 16,
            r_m: 0.15,
            r_ew: 0.175,
            r_el: 0.11,
            sigma_0: 0.10,
            b_mnp: 0.003,
            upsilon_hat_2: 0.04,
            upsilon_hat_5: 0.03,
            upsilon_hat_6: 5e-3,
            k_f: 0.5,
            tau_f: 44.0,
            k_g: 4.5,
            tau_g: 0.07,
        }
    }
}

fn positive(name: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(name, v, "finite and > 0"))
    }
}

fn finite(name: &str, v: f64) -> Result<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(Error::invalid(name, v, "a finite number"))
    }
}

fn non_negative(name: &str, v: f64) -> Result<()> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(name, v, "finite and >= 0"))
    }
}

impl Params {
    /// Checks every parameter against its allowed range; the error names the
    /// key, the value and the range.
    pub fn validate(&self) -> Result<()> {
        positive("F", self.faraday)?;
        positive("R", self.gas_constant)?;
        positive("T", self.temperature)?;
        positive("kappa_e", self.kappa_e)?;
        positive("C_minus", self.c_minus)?;
        positive("d", self.d)?;
        if !(self.delta_v.is_finite() && self.delta_v >= 0.0 && self.delta_v * self.c_minus < 1.0) {
            return Err(Error::invalid(
                "delta_V",
                self.delta_v,
                &format!(
                    "[0, 1/C_minus) = [0, {:e}) m³/mol so that K > 0 (Eq 14)",
                    1.0 / self.c_minus
                ),
            ));
        }
        positive("Y", self.young)?;
        positive("h", self.h)?;
        positive("W", self.w)?;
        positive("L", self.l)?;
        if !(self.mu.is_finite() && self.mu > 1.0) {
            return Err(Error::invalid("mu", self.mu, "> 1 (Eq 24: ln(1 − 1/μ²))"));
        }
        if let Some(k) = self.k_hat {
            positive("K_hat", k)?;
        }
        finite("k1", self.k1)?;
        if let Some(l) = self.lambda {
            finite("lambda", l)?;
        }
        self.a_l.validate()?;
        for (i, v) in self.upsilon.iter().enumerate() {
            finite(&format!("Upsilon[{i}]"), *v)?;
        }
        for (i, v) in self.gamma.iter().enumerate() {
            finite(&format!("gamma[{i}]"), *v)?;
        }
        if self.harmonics == 0 || self.harmonics > MAX_HARMONICS {
            return Err(Error::invalid(
                "harmonics",
                self.harmonics,
                &format!("1 ..= {MAX_HARMONICS}"),
            ));
        }
        non_negative("r_M", self.r_m)?;
        non_negative("r_ew", self.r_ew)?;
        non_negative("r_el", self.r_el)?;
        if self.r_m == 0.0 && self.r_ew == 0.0 && self.r_el == 0.0 {
            return Err(Error::invalid(
                "r_M, r_ew, r_el",
                0.0,
                "not all zero (Eq 38: r̂ > 0)",
            ));
        }
        finite("sigma_0", self.sigma_0)?;
        finite("b_mnp", self.b_mnp)?;
        finite("Upsilon_hat_2", self.upsilon_hat_2)?;
        finite("Upsilon_hat_5", self.upsilon_hat_5)?;
        finite("Upsilon_hat_6", self.upsilon_hat_6)?;
        finite("k_f", self.k_f)?;
        positive("tau_f", self.tau_f)?;
        finite("k_g", self.k_g)?;
        positive("tau_g", self.tau_g)?;
        Ok(())
    }

    /// Validates and computes the derived constants in one step.
    pub fn derived(&self) -> Result<Derived> {
        self.validate()?;
        Ok(Derived::new(self))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn params_default_is_valid() {
        Params::default().validate().unwrap();
    }

    #[test]
    fn params_json_keys_are_paper_symbols() {
        let p: Params =
            serde_json::from_str(r#"{"h": 1e-4, "K_hat": 1e6, "C_minus": 1000}"#).unwrap();
        assert_eq!(p.h, 1e-4);
        assert_eq!(p.k_hat, Some(1e6));
        assert_eq!(p.c_minus, 1000.0);
        let err = serde_json::from_str::<Params>(r#"{"hh": 1.0}"#).unwrap_err();
        assert!(err.to_string().contains("unknown field `hh`"), "{err}");
    }

    #[test]
    fn params_validate_names_key_value_and_range() {
        let cases: Vec<(Params, &str, &str)> = vec![
            (
                Params {
                    h: -1e-4,
                    ..Params::default()
                },
                "`h`",
                "> 0",
            ),
            (
                Params {
                    l: 0.0,
                    ..Params::default()
                },
                "`L`",
                "> 0",
            ),
            (
                Params {
                    mu: 1.0,
                    ..Params::default()
                },
                "`mu`",
                "> 1",
            ),
            (
                Params {
                    harmonics: 0,
                    ..Params::default()
                },
                "`harmonics`",
                "1 ..= 256",
            ),
            (
                Params {
                    harmonics: 100_000,
                    ..Params::default()
                },
                "`harmonics`",
                "1 ..= 256",
            ),
            (
                Params {
                    a_l: Attenuation::Constant(1.5),
                    ..Params::default()
                },
                "`a_L`",
                "(0, 1]",
            ),
            (
                Params {
                    k_hat: Some(-1.0),
                    ..Params::default()
                },
                "`K_hat`",
                "> 0",
            ),
            (
                Params {
                    delta_v: 1.0,
                    ..Params::default()
                },
                "`delta_V`",
                "K > 0",
            ),
            (
                Params {
                    tau_f: 0.0,
                    ..Params::default()
                },
                "`tau_f`",
                "> 0",
            ),
            (
                Params {
                    d: f64::NAN,
                    ..Params::default()
                },
                "`d`",
                "> 0",
            ),
            (
                Params {
                    r_m: 0.0,
                    r_ew: 0.0,
                    r_el: 0.0,
                    ..Params::default()
                },
                "r̂ > 0",
                "not all zero",
            ),
        ];
        for (p, key, range) in cases {
            let msg = p.validate().unwrap_err().to_string();
            assert!(msg.contains(key), "expected {key} in: {msg}");
            assert!(msg.contains(range), "expected {range} in: {msg}");
        }
    }
}
