//! Input voltages V_I(t) \[V\] (the paper's Figs 4–6: chirp, PRBS, sine).

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// An input voltage signal. JSON: `{"kind": "sine", "amplitude": 2.3, "frequency": 0.16}`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum VoltageInput {
    /// V(t) = value.
    Constant {
        /// Voltage \[V\].
        value: f64,
    },
    /// V(t) = value for t ≥ t0, else 0.
    Step {
        /// Voltage after the step \[V\].
        value: f64,
        /// Step time \[s\].
        #[serde(default)]
        t0: f64,
    },
    /// V(t) = amplitude·sin(2π·frequency·t + phase). The paper's: 2.3 V, 0.16 Hz (Fig 6).
    Sine {
        /// Peak voltage \[V\].
        amplitude: f64,
        /// Frequency \[Hz\].
        frequency: f64,
        /// Phase \[rad\].
        #[serde(default)]
        phase: f64,
    },
    /// Linear chirp from f0 to f1 over \[0, duration\], then held at f1 (Fig 4).
    Chirp {
        /// Peak voltage \[V\].
        amplitude: f64,
        /// Start frequency \[Hz\].
        f0: f64,
        /// End frequency \[Hz\].
        f1: f64,
        /// Sweep duration \[s\].
        duration: f64,
    },
    /// Pseudo-random binary sequence ±amplitude, one bit every `bit_time`
    /// seconds, bits from SplitMix64 of (seed, bit index) — deterministic (Fig 5).
    Prbs {
        /// Level \[V\].
        amplitude: f64,
        /// Bit duration \[s\].
        bit_time: f64,
        /// Seed.
        seed: u64,
    },
}

impl Default for VoltageInput {
    /// The paper's sine: 2.3 V peak, 0.16 Hz (Fig 6).
    fn default() -> Self {
        VoltageInput::Sine {
            amplitude: 2.3,
            frequency: 0.16,
            phase: 0.0,
        }
    }
}

/// SplitMix64 [Steele2014]: a well-mixed 64-bit hash of `x`.
fn splitmix64(mut x: u64) -> u64 {
    x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    x ^ (x >> 31)
}

/// Phase \[rad\] and instantaneous frequency \[Hz\] of the linear chirp:
/// 2π(f0 t + rate t²/2) over \[0, duration\], then continuing at f1.
fn chirp_phase(f0: f64, f1: f64, duration: f64, t: f64) -> (f64, f64) {
    let tc = t.clamp(0.0, duration);
    let rate = (f1 - f0) / duration;
    let phase = 2.0 * std::f64::consts::PI * (f0 * tc + 0.5 * rate * tc * tc + f1 * (t - tc));
    let freq = if t < duration { f0 + rate * tc } else { f1 };
    (phase, freq)
}

fn check(name: &str, v: f64, positive: bool) -> Result<()> {
    let ok = v.is_finite() && (!positive || v > 0.0);
    if ok {
        Ok(())
    } else if positive {
        Err(Error::invalid(name, v, "finite and > 0"))
    } else {
        Err(Error::invalid(name, v, "a finite number"))
    }
}

impl VoltageInput {
    /// Stable short name of the input's kind (`constant`, `step`, `sine`,
    /// `chirp`, `prbs`), for check names and legends.
    ///
    /// ```
    /// use ipmc3d::signal::VoltageInput;
    /// assert_eq!(VoltageInput::Constant { value: 1.0 }.kind_name(), "constant");
    /// ```
    pub fn kind_name(&self) -> &'static str {
        match self {
            VoltageInput::Constant { .. } => "constant",
            VoltageInput::Step { .. } => "step",
            VoltageInput::Sine { .. } => "sine",
            VoltageInput::Chirp { .. } => "chirp",
            VoltageInput::Prbs { .. } => "prbs",
        }
    }

    /// V_I(t) \[V\].
    ///
    /// ```
    /// use ipmc3d::signal::VoltageInput;
    /// let v = VoltageInput::default(); // 2.3 V, 0.16 Hz
    /// assert!((v.at(1.0 / (4.0 * 0.16)) - 2.3).abs() < 1e-12);
    /// ```
    pub fn at(&self, t: f64) -> f64 {
        use std::f64::consts::PI;
        match *self {
            VoltageInput::Constant { value } => value,
            VoltageInput::Step { value, t0 } => {
                if t >= t0 {
                    value
                } else {
                    0.0
                }
            }
            VoltageInput::Sine {
                amplitude,
                frequency,
                phase,
            } => amplitude * (2.0 * PI * frequency * t + phase).sin(),
            VoltageInput::Chirp {
                amplitude,
                f0,
                f1,
                duration,
            } => {
                let (phase, _) = chirp_phase(f0, f1, duration, t);
                amplitude * phase.sin()
            }
            VoltageInput::Prbs {
                amplitude,
                bit_time,
                seed,
            } => {
                let bit = (t.max(0.0) / bit_time).floor() as u64;
                if splitmix64(seed ^ splitmix64(bit)) & 1 == 1 {
                    amplitude
                } else {
                    -amplitude
                }
            }
        }
    }

    /// dV_I/dt [V/s]: analytic for the smooth signals; 0 for the piecewise
    /// constant ones (their jumps are not differentiable — a scene that needs
    /// ∂t across a jump must say so).
    ///
    /// ```
    /// use ipmc3d::signal::VoltageInput;
    /// let v = VoltageInput::default(); // 2.3 sin(2π·0.16 t)
    /// assert!((v.derivative(0.0) - 2.3 * 2.0 * std::f64::consts::PI * 0.16).abs() < 1e-12);
    /// ```
    pub fn derivative(&self, t: f64) -> f64 {
        use std::f64::consts::PI;
        match *self {
            VoltageInput::Constant { .. }
            | VoltageInput::Step { .. }
            | VoltageInput::Prbs { .. } => 0.0,
            VoltageInput::Sine {
                amplitude,
                frequency,
                phase,
            } => amplitude * 2.0 * PI * frequency * (2.0 * PI * frequency * t + phase).cos(),
            VoltageInput::Chirp {
                amplitude,
                f0,
                f1,
                duration,
            } => {
                let (phase, freq) = chirp_phase(f0, f1, duration, t);
                amplitude * 2.0 * PI * freq * phase.cos()
            }
        }
    }

    /// Checks the signal's parameters; errors name the key.
    pub fn validate(&self) -> Result<()> {
        match *self {
            VoltageInput::Constant { value } => check("input.value", value, false),
            VoltageInput::Step { value, t0 } => {
                check("input.value", value, false)?;
                check("input.t0", t0, false)
            }
            VoltageInput::Sine {
                amplitude,
                frequency,
                phase,
            } => {
                check("input.amplitude", amplitude, false)?;
                check("input.frequency", frequency, true)?;
                check("input.phase", phase, false)
            }
            VoltageInput::Chirp {
                amplitude,
                f0,
                f1,
                duration,
            } => {
                check("input.amplitude", amplitude, false)?;
                check("input.f0", f0, true)?;
                check("input.f1", f1, true)?;
                check("input.duration", duration, true)
            }
            VoltageInput::Prbs {
                amplitude,
                bit_time,
                ..
            } => {
                check("input.amplitude", amplitude, false)?;
                check("input.bit_time", bit_time, true)
            }
        }
    }

    /// Largest |V_I| the signal can reach \[V\].
    pub fn peak(&self) -> f64 {
        match *self {
            VoltageInput::Constant { value } | VoltageInput::Step { value, .. } => value.abs(),
            VoltageInput::Sine { amplitude, .. }
            | VoltageInput::Chirp { amplitude, .. }
            | VoltageInput::Prbs { amplitude, .. } => amplitude.abs(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prbs_deterministic_and_balanced() {
        let s = VoltageInput::Prbs {
            amplitude: 2.3,
            bit_time: 0.5,
            seed: 7,
        };
        let bits: Vec<f64> = (0..2000).map(|k| s.at(0.5 * k as f64 + 0.25)).collect();
        let again: Vec<f64> = (0..2000).map(|k| s.at(0.5 * k as f64 + 0.25)).collect();
        assert_eq!(bits, again);
        let ones = bits.iter().filter(|&&v| v > 0.0).count();
        // Binomial(2000, 1/2): 4 standard deviations = 89.
        assert!((ones as i64 - 1000).abs() < 90, "ones = {ones}");
        // Constant within a bit.
        assert_eq!(s.at(0.51), s.at(0.99));
    }

    #[test]
    fn chirp_instantaneous_frequency_sweeps() {
        let s = VoltageInput::Chirp {
            amplitude: 1.0,
            f0: 0.1,
            f1: 1.0,
            duration: 10.0,
        };
        // Zero crossings per unit time near the end ≈ 2·f1.
        let n = 200_000;
        let (a, b) = (9.0, 10.0);
        let mut crossings = 0;
        let mut prev = s.at(a);
        for i in 1..=n {
            let v = s.at(a + (b - a) * i as f64 / n as f64);
            if (v > 0.0) != (prev > 0.0) {
                crossings += 1;
            }
            prev = v;
        }
        // mean frequency over [9, 10] is 0.1 + 0.09·9.5 = 0.955 Hz → ≈1.9 crossings.
        assert!((1..=3).contains(&crossings), "crossings = {crossings}");
    }

    #[test]
    fn signal_derivative_matches_central_difference() {
        let signals = [
            VoltageInput::default(),
            VoltageInput::Chirp {
                amplitude: 2.3,
                f0: 0.05,
                f1: 1.0,
                duration: 40.0,
            },
        ];
        for s in signals {
            for t in [0.3, 7.7, 39.0, 55.0] {
                let dt = 1e-5; // central difference error ≈ dt²·|V‴|/6 < 1e-8 here
                let fd = (s.at(t + dt) - s.at(t - dt)) / (2.0 * dt);
                assert!((fd - s.derivative(t)).abs() < 1e-7, "{s:?} t = {t}");
            }
        }
    }

    #[test]
    fn signal_validate_names_key() {
        let bad = VoltageInput::Sine {
            amplitude: 1.0,
            frequency: -1.0,
            phase: 0.0,
        };
        assert!(bad
            .validate()
            .unwrap_err()
            .to_string()
            .contains("input.frequency"));
    }
}
