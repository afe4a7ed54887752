//! Deterministic parallel reductions shared by the Krylov solvers
//! ([`super::Pcg`], [`super::gmres()`]).
//!
//! Every inner product is summed in chunks of fixed length ([`DOT_CHUNK`]) in
//! parallel, then the chunk sums in chunk order, so the result — and hence
//! every iterate built from it — is bitwise the same for any number of
//! threads.

use rayon::prelude::*;

/// Entries per partial sum of [`dot`]: fixed, so the summation order does not
/// depend on the number of threads.
pub(crate) const DOT_CHUNK: usize = 4096;

/// Σ aᵢbᵢ in a fixed order (chunk sums in parallel, summed in chunk order).
///
/// ```
/// let a = vec![1.0; 10_000];
/// assert_eq!(ipmc3d::linalg::dot(&a, &a), 10_000.0);
/// ```
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    let partial: Vec<f64> = a
        .par_chunks(DOT_CHUNK)
        .zip(b.par_chunks(DOT_CHUNK))
        .map(|(x, y)| x.iter().zip(y).map(|(x, y)| x * y).sum::<f64>())
        .collect();
    partial.iter().sum()
}
