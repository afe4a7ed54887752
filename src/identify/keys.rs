//! The `Params` keys a fit may free: the positive scalars the exact engine
//! reads, each fitted as its logarithm.

use crate::error::{Error, Result};
use crate::params::Params;

/// Keys that can be freed (JSON spelling of [`Params`]), with their unit.
pub const FREE_KEYS: [(&str, &str); 8] = [
    ("d", "m²/s"),
    ("kappa_e", "F/m"),
    ("C_minus", "mol/m³"),
    ("T", "K"),
    ("h", "m"),
    ("W", "m"),
    ("L", "m"),
    ("Y", "Pa"),
];

fn slot<'a>(p: &'a mut Params, key: &str) -> Result<&'a mut f64> {
    Ok(match key {
        "d" => &mut p.d,
        "kappa_e" => &mut p.kappa_e,
        "C_minus" => &mut p.c_minus,
        "T" => &mut p.temperature,
        "h" => &mut p.h,
        "W" => &mut p.w,
        "L" => &mut p.l,
        "Y" => &mut p.young,
        _ => {
            return Err(Error::invalid(
                "identify.free",
                format!("{key:?}"),
                &format!("one of {}", FREE_KEYS.map(|(k, _)| k).join(", ")),
            ))
        }
    })
}

/// The value of `key` in `p`.
pub fn get(p: &Params, key: &str) -> Result<f64> {
    let mut q = p.clone();
    Ok(*slot(&mut q, key)?)
}

/// Sets `key` of `p` to `value`.
pub fn set(p: &mut Params, key: &str, value: f64) -> Result<()> {
    *slot(p, key)? = value;
    Ok(())
}

/// Checks that `key` may be freed.
pub fn check(key: &str) -> Result<()> {
    get(&Params::default(), key).map(|_| ())
}

/// The unit of `key`.
pub fn unit(key: &str) -> &'static str {
    FREE_KEYS
        .iter()
        .find(|(k, _)| *k == key)
        .map_or("", |(_, u)| u)
}
