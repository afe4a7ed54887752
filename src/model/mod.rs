//! The paper's closed-form model \[paper Eqs (13)–(58)\].
//!
//! φ = k1·e^{−λt}·\[U1 + U2\] (Eq 20): U1 ([`u1`], Eq 21) is a product of
//! hyperbolic modes evaluated in overflow-safe ratio form ([`hyperbolic`]);
//! U2 (Eq 22) is a triple sine series — the 1D sine bases and their
//! closed-form integrals ([`basis`]), the polynomial Ψ ([`psi`]), the
//! coefficients a_mnp ([`coefficients`]) and the point and tensor-grid
//! evaluators ([`series`]). Ambiguous formulas are [`reading`]s.

pub mod basis;
pub mod coefficients;
pub mod corrected;
pub mod face_limit;
pub mod hyperbolic;
pub mod potential;
pub mod printed_moment;
pub mod psi;
pub mod reading;
pub mod series;
pub mod stress;
pub mod stress_moment;
pub mod u1;
pub mod wavenumbers;

/// A scalar and the analytic derivatives later equations need:
/// ∇f, ∇²f and ∇(∇²f) (the third-derivative sums of Eqs 43–45).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FieldValue {
    /// f.
    pub value: f64,
    /// (∂x f, ∂y f, ∂z f).
    pub grad: [f64; 3],
    /// ∇²f.
    pub laplacian: f64,
    /// (∂x ∇²f, ∂y ∇²f, ∂z ∇²f).
    pub grad_laplacian: [f64; 3],
}
