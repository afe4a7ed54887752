//! A scalar potential field φ(x, y, z, t) on the h×W×L box, with ψ = ∇²φ.
//!
//! Two implementations at least: the paper's closed form (`model`) and the
//! manufactured solutions of the FD tests. The FD *verification* boundary
//! family takes φ and ψ on the six faces and at t = 0 from a `Field`.

use crate::error::Result;

/// A point of space-time: x ∈ \[−h, h\], y ∈ \[0, W\], z ∈ \[0, L\] \[m\], t \[s\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    /// Across the thickness \[m\].
    pub x: f64,
    /// Across the width \[m\].
    pub y: f64,
    /// Along the length \[m\].
    pub z: f64,
    /// Time \[s\].
    pub t: f64,
}

impl Point {
    /// A point (x, y, z, t).
    pub fn new(x: f64, y: f64, z: f64, t: f64) -> Self {
        Point { x, y, z, t }
    }
}

/// A potential field with its Laplacian, evaluated pointwise.
///
/// An evaluation that can fail (a formula leaving its domain) returns the
/// typed error; it never turns it into NaN.
pub trait Field: Sync {
    /// φ \[V\].
    fn phi(&self, p: Point) -> Result<f64>;
    /// ψ = ∇²φ \[V/m²\].
    fn psi(&self, p: Point) -> Result<f64>;
    /// Forcing s of ψ_t = d∇²ψ − Kψ + s [V/(m²·s)]: zero for a field that is
    /// claimed to solve Eq (16); non-zero for a manufactured solution.
    fn forcing(&self, _p: Point) -> Result<f64> {
        Ok(0.0)
    }
}
