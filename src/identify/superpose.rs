//! The response to a piecewise-linear voltage from any engine's unit step
//! and unit ramp responses (the superposition derived in the module doc of
//! the `forward` module), shared by the exact and the FD forward models.

use std::collections::BTreeMap;

use super::data::Dataset;
use crate::error::{Error, Result};

/// The response to the piecewise-linear voltage of `data` at its sample
/// times (module doc), from the unit step response `step` = g(u) and the
/// unit ramp response `ramp` = ρ(u) of any engine; each is asked once per
/// distinct lag u = t_i − t_k ≥ 0.
pub(crate) fn superpose(
    data: &Dataset,
    step: &mut dyn FnMut(f64) -> Result<f64>,
    ramp: &mut dyn FnMut(f64) -> Result<f64>,
) -> Result<Vec<f64>> {
    let (t, v) = (&data.x, &data.a);
    let n = t.len();
    let span = t[n - 1] - t[0];
    let quantum = (span.max(t[n - 1]) * 1e-12).max(f64::MIN_POSITIVE);
    let key = |u: f64| (u / quantum).round() as i64;
    // Every lag t_i − t_k, k ≤ i, once.
    let mut ramps: BTreeMap<i64, f64> = BTreeMap::new();
    let mut steps: BTreeMap<i64, f64> = BTreeMap::new();
    for i in 0..n {
        let u = t[i] - t[0];
        if let std::collections::btree_map::Entry::Vacant(e) = steps.entry(key(u)) {
            e.insert(step(u)?);
        }
        for tk in &t[..=i] {
            let u = t[i] - tk;
            if let std::collections::btree_map::Entry::Vacant(e) = ramps.entry(key(u)) {
                e.insert(ramp(u)?);
            }
        }
    }
    let get = |m: &BTreeMap<i64, f64>, u: f64| {
        m.get(&key(u)).copied().ok_or_else(|| Error::NonFinite {
            stage: "identify.forward".into(),
            quantity: format!("lag {u:e} s missing from the table"),
            value: f64::NAN,
        })
    };
    (0..n)
        .map(|i| {
            let mut y = v[0] * get(&steps, t[i] - t[0])?;
            for k in 0..i {
                let m = (v[k + 1] - v[k]) / (t[k + 1] - t[k]);
                y += m * (get(&ramps, t[i] - t[k])? - get(&ramps, t[i] - t[k + 1])?);
            }
            Ok(y)
        })
        .collect()
}
