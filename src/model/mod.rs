//! The paper's closed-form model.
//!
//! So far: the triple sine series U2 [paper Eqs (22), (27)–(29)] — the 1D
//! sine bases and their closed-form integrals ([`basis`]), the polynomial Ψ
//! ([`psi`]), the coefficients a_mnp ([`coefficients`]) and the point and
//! tensor-grid evaluators ([`series`]).

pub mod basis;
pub mod coefficients;
pub mod psi;
pub mod series;
