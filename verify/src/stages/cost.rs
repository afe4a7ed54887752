//! The cost model the stages' estimates share: bytes of the arrays the
//! engines allocate, and the measured seconds per unit of work on this
//! machine (2 cores; each constant says where it comes from).

/// Resident memory of the `verify` process before any stage allocates
/// \[bytes\]: code, the bundled font, the rayon pool, the scene. Measured
/// as VmHWM of stages that allocate almost nothing and plot nothing (a beam
/// stage without cases 5.45 MiB, extremes without cases 5.37 MiB, the
/// claims stage at N = 16 6.48 MiB); 7 MiB.
pub const BASELINE_BYTES: f64 = 7.0 * 1024.0 * 1024.0;

/// Extra resident memory of a stage that renders plots \[bytes\]: the
/// 1000×700 RGB bitmap (2.1 MB), the PNG encoder's buffers and the glyph
/// cache. Measured: stability 9.07 MiB and frequency 10.66 MiB peak with
/// ≤ 0.7 MiB of data; 5 MiB.
pub const PLOT_BYTES: f64 = 5.0 * 1024.0 * 1024.0;

/// Bytes of one series evaluation with `n` harmonics per axis on a
/// `g[0]×g[1]×g[2]` tensor grid: the a, c and weight tensors (n³ each), the
/// contraction temporaries n²·g_z and n·g_y·g_z, the result, and the 1D tables.
pub fn series_bytes(n: f64, g: [f64; 3]) -> f64 {
    8.0 * (4.0 * n.powi(3)
        + n * n * g[2]
        + n * g[1] * g[2]
        + g[0] * g[1] * g[2]
        + 6.0 * n * (g[0] + g[1] + g[2]))
}

/// Bytes of one FD run on `cells` with `outputs` stored snapshots (φ and ψ
/// each): ~24 work arrays (φ, ψ, stage vectors, right-hand sides,
/// transforms), 3 more for the model's reference field and the kept finest
/// level, and for PCG the assembled 7-point matrix (value + index per
/// nonzero) and its preconditioner. Cells are counted in f64, so an absurd
/// count cannot wrap.
pub fn fd_bytes(cells: [usize; 3], outputs: usize, pcg: bool) -> f64 {
    let nodes: f64 = cells.iter().map(|&c| c as f64 + 1.0).product();
    let arrays = 27.0 + 2.0 * outputs as f64 + if pcg { 7.0 * 2.0 + 4.0 } else { 0.0 };
    8.0 * nodes * arrays
}

/// Seconds per FD cell-step (one node advanced one time step, TR-BDF2 with
/// the separable solver): measured ≈ 0.6 s per step on 256×64×180 cells
/// (2.99e6 nodes), 2.0e-7 s; rounded up.
pub const SECONDS_PER_CELL_STEP: f64 = 2.5e-7;

/// Seconds per boundary point-harmonic term of the verification family: every
/// step re-evaluates the model's φ, ψ and forcing (with their derivatives) at
/// each boundary node, point-wise over the N³ harmonics. Measured
/// ≈ 20 ms a step on 8³ cells at N = 16 (386 boundary nodes × 4096 terms):
/// 1.3e-8 s.
pub const SECONDS_PER_BOUNDARY_TERM: f64 = 1.3e-8;

/// Seconds per ledger point-harmonic term (one (m, n, p) term of one point
/// evaluation of U2): fitted to the `claims` stage with a full Ψ, 4.8 s at
/// N = 64 and 31 s at N = 128 (with the separable quadrature), T ≈ 1 s + 1.43e-5·N³;
/// with the ledger's ~1.4e4 point-evaluation equivalents per N³, 1.1e-9;
/// rounded up. Re-measured (heavy scenes `ledger-full-psi-n64`, `-n128`,
/// load average 8–10 on the 2 shared cores, so CPU time stands in for the
/// idle wall time): 3.3 s and 26.4 s of CPU, against the predicted 5.1 s and
/// 33.7 s. The cost is N³ only since the moment quadrature of Eq (48)
/// evaluates σ on its tensor grid ([`crate::ledger::tensor`]); point-wise,
/// its y rule of 4N nodes made it N⁴ (over 900 s at N = 128).
pub const SECONDS_PER_LEDGER_TERM: f64 = 1.2e-9;

/// Point-evaluation equivalents of the ledger per N³ (see
/// [`SECONDS_PER_LEDGER_TERM`]).
pub const LEDGER_POINTS: f64 = 1.3e4;

/// Seconds per multiply-add of a series contraction (matrixmultiply on one
/// core reaches ~2 GFLOP/s here; 1e-9 is conservative).
pub const SECONDS_PER_SERIES_TERM: f64 = 1e-9;

/// Seconds per 1D-work unit of the beam, stability and extremes stages (an
/// ODE step or a 1D cell-step): their default scenes take under 1 s.
pub const SECONDS_PER_SMALL_UNIT: f64 = 1e-6;

/// Multiply-adds of one separable contraction of N harmonics on a G grid.
pub fn contraction(n: f64, g: [f64; 3]) -> f64 {
    n.powi(3) * g[2] + n * n * g[1] * g[2] + n * g[0] * g[1] * g[2]
}
