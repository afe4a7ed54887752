//! Thomas algorithm: scalar tridiagonal and 2×2-block tridiagonal.

/// Solves the tridiagonal system sub\[i\]·u\[i−1\] + diag\[i\]·u\[i\] + sup\[i\]·u\[i+1\] = rhs\[i\]
/// in place in `rhs` (sub\[0\], sup\[n−1\] ignored). No pivoting: the caller
/// guarantees diagonal dominance (all systems of the FD integrator have it).
///
/// ```
/// let mut r = vec![1.0, 0.0, 1.0];
/// ipmc3d::linalg::thomas(&[0.0, -1.0, -1.0], &[2.0, 2.0, 2.0], &[-1.0, -1.0, 0.0], &mut r);
/// assert!(r.iter().all(|v| (v - 1.0).abs() < 1e-15));
/// ```
pub fn thomas(sub: &[f64], diag: &[f64], sup: &[f64], rhs: &mut [f64]) {
    let n = rhs.len();
    let mut cp = vec![0.0; n];
    let mut den = diag[0];
    cp[0] = sup[0] / den;
    rhs[0] /= den;
    for i in 1..n {
        den = diag[i] - sub[i] * cp[i - 1];
        cp[i] = if i + 1 < n { sup[i] / den } else { 0.0 };
        rhs[i] = (rhs[i] - sub[i] * rhs[i - 1]) / den;
    }
    for i in (0..n - 1).rev() {
        rhs[i] -= cp[i] * rhs[i + 1];
    }
}

/// A 2×2 block [\[m00, m01\], \[m10, m11\]].
pub type Block = [f64; 4];

/// The 2×2 block product a·b.
pub(crate) fn mul(a: &Block, b: &Block) -> Block {
    [
        a[0] * b[0] + a[1] * b[2],
        a[0] * b[1] + a[1] * b[3],
        a[2] * b[0] + a[3] * b[2],
        a[2] * b[1] + a[3] * b[3],
    ]
}

/// The 2×2 block times a 2-vector.
pub(crate) fn mulv(a: &Block, v: [f64; 2]) -> [f64; 2] {
    [a[0] * v[0] + a[1] * v[1], a[2] * v[0] + a[3] * v[1]]
}

/// The inverse of a 2×2 block (Cramer's rule; no pivoting).
pub(crate) fn inv(a: &Block) -> Block {
    let det = a[0] * a[3] - a[1] * a[2];
    [a[3] / det, -a[1] / det, -a[2] / det, a[0] / det]
}

/// Block Thomas for A\[i\]·X\[i−1\] + B\[i\]·X\[i\] + C\[i\]·X\[i+1\] = R\[i\] with 2×2
/// blocks; the solution overwrites `r`. Block LU without pivoting (the
/// diagonal blocks of the coupled ψ–φ system stay non-singular).
///
/// ```
/// use ipmc3d::linalg::solve_block2;
/// let id = [1.0, 0.0, 0.0, 1.0];
/// let z = [0.0; 4];
/// let mut r = vec![[1.0, 2.0], [3.0, 4.0]];
/// solve_block2(&[z, z], &[id, [2.0, 0.0, 0.0, 2.0]], &[z, z], &mut r);
/// assert_eq!(r[1], [1.5, 2.0]);
/// ```
pub fn solve_block2(a: &[Block], b: &[Block], c: &[Block], r: &mut [[f64; 2]]) {
    let n = r.len();
    let mut cp: Vec<Block> = vec![[0.0; 4]; n];
    let mut bt = b[0];
    let mut bi = inv(&bt);
    cp[0] = mul(&bi, &c[0]);
    r[0] = mulv(&bi, r[0]);
    for i in 1..n {
        let ac = mul(&a[i], &cp[i - 1]);
        bt = [
            b[i][0] - ac[0],
            b[i][1] - ac[1],
            b[i][2] - ac[2],
            b[i][3] - ac[3],
        ];
        bi = inv(&bt);
        if i + 1 < n {
            cp[i] = mul(&bi, &c[i]);
        }
        let ar = mulv(&a[i], r[i - 1]);
        r[i] = mulv(&bi, [r[i][0] - ar[0], r[i][1] - ar[1]]);
    }
    for i in (0..n - 1).rev() {
        let cx = mulv(&cp[i], r[i + 1]);
        r[i] = [r[i][0] - cx[0], r[i][1] - cx[1]];
    }
}
