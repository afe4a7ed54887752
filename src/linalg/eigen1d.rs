//! Generalized eigendecomposition of a 1D conservative operator (fast
//! diagonalization [Lynch1964]).
//!
//! With M = diag(V) the dual-cell lengths, M·L is symmetric, so
//! L = S Λ S⁻¹ with Sᵀ M S = I and S⁻¹ = Sᵀ M. The symmetric problem
//! M^{1/2} L M^{−1/2} = Q Λ Qᵀ is solved by nalgebra; S = M^{−1/2} Q.
//!
//! # References
//! - `[Lynch1964]` R. E. Lynch, J. R. Rice, D. H. Thomas, *Direct solution of
//!   partial difference equations by tensor product methods*, Numer. Math. 6 (1964).

use nalgebra::{DMatrix, SymmetricEigen};
use ndarray::Array2;

use super::AxisBc;
use crate::fd::Axis;

/// Λ, S and S⁻¹ of one axis operator restricted to its unknowns.
#[derive(Debug, Clone)]
pub struct Eigen1d {
    /// Eigenvalues λ ≤ 0 [1/m²].
    pub values: Vec<f64>,
    /// S: column q is eigenvector q (u = S û).
    pub inverse: Array2<f64>,
    /// S⁻¹ = Sᵀ M (û = S⁻¹ u).
    pub forward: Array2<f64>,
}

impl Eigen1d {
    /// Decomposes the operator of `axis` with closure `bc`.
    pub fn new(axis: &Axis, bc: AxisBc) -> Eigen1d {
        let nodes = axis.nodes().len();
        let idx: Vec<usize> = bc.unknowns(nodes).collect();
        let m = idx.len();
        let (vol, lo, up, face) = (axis.volumes(), axis.lower(), axis.upper(), axis.faces());
        let mut b = DMatrix::<f64>::zeros(m, m);
        for (r, &i) in idx.iter().enumerate() {
            b[(r, r)] = -(lo[i] + up[i]);
            if r + 1 < m {
                let off = face[i] / (vol[i] * vol[i + 1]).sqrt();
                b[(r, r + 1)] = off;
                b[(r + 1, r)] = off;
            }
        }
        let eig = SymmetricEigen::new(b);
        let sq: Vec<f64> = idx.iter().map(|&i| vol[i].sqrt()).collect();
        let mut inverse = Array2::zeros((m, m));
        let mut forward = Array2::zeros((m, m));
        for r in 0..m {
            for q in 0..m {
                let v = eig.eigenvectors[(r, q)];
                inverse[[r, q]] = v / sq[r];
                forward[[q, r]] = v * sq[r];
            }
        }
        Eigen1d {
            values: eig.eigenvalues.iter().copied().collect(),
            inverse,
            forward,
        }
    }
}
