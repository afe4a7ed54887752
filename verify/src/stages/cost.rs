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
/// stage time of a step (two for TR-BDF2) re-evaluates the model's φ, ψ and
/// forcing (with their derivatives) at each boundary node, point-wise over
/// the N³ harmonics. Measured ≈ 20 ms a step on 8³ cells at N = 16 (386
/// boundary nodes × 4096 terms): 1.3e-8 s. Checked against the committed
/// `series-vs-fd` (N = 8) and `u1-vs-fd` (N = 1) finest levels, the same
/// 64×32×32 grid and 32 TR-BDF2 steps: 5.08 s against 1.10 s, 4.0 s for
/// 10242 boundary nodes × 512 terms × 65 stage times, 1.2e-8 s.
pub const SECONDS_PER_BOUNDARY_TERM: f64 = 1.3e-8;

/// Seconds of one point-wise evaluation of the model's φ apart from its
/// harmonic terms ([`SECONDS_PER_BOUNDARY_TERM`] each), or of the
/// manufactured solution: the committed `u1-vs-fd` (N = 1) spent 0.7 s
/// outside its levels' runs, for the max and L2 error norms of the model and
/// the manufactured run on 81699 nodes (3.3e5 points): 2e-6 s.
pub const SECONDS_PER_MODEL_POINT: f64 = 2e-6;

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

/// Seconds of one rendered 1000×700 plot panel (drawing, PNG encoding,
/// writing): the `beam-references` beam stage took 7 ms for ~60 elastica
/// solves of ~10 µs each (its report's `tolerance_sweep.seconds`) and one
/// plot; 6 ms.
pub const SECONDS_PER_PLOT: f64 = 6e-3;

/// Seconds per node of one Newton iteration of the 1D PNP's time stepping
/// (Scharfetter–Gummel assembly and the 2×2 block-tridiagonal solve), the
/// unit the `linearisation` and `double_layer` estimates count in. Their
/// committed default runs (load ≈ 1.8): 1.31 s for 3201 nodes × ≈ 2040
/// iterations, 0.40 s for 2001 nodes × ≈ 1720 (see [`pnp1d`] for the
/// counts): 2.0e-7 and 1.2e-7; the larger, so neither is under-predicted.
pub const SECONDS_PER_PNP1D_NODE_ITERATION: f64 = 2.0e-7;

/// What the 1D PNP's solves cost, in Newton iterations of its time stepping
/// per node ([`SECONDS_PER_PNP1D_NODE_ITERATION`]). The adaptive runs'
/// counts are `StepStats::newton_iterations` (deterministic; on the sweep
/// axis of 2000 and 3200 cells at Table 1–2); the others are the solve's
/// time over one time-stepping iteration's (0.6–0.9 ms on 2001 nodes),
/// timed on 2001 nodes in two runs minutes apart at load 6–8, so they carry
/// that load's noise (≈ 1.5×).
pub mod pnp1d {
    /// The 2.3 V step from rest to t = 1 s, adaptive TR-BDF2 with the
    /// default tolerances: 621 and 610 iterations (86 steps).
    pub const STEP_RUN: f64 = 620.0;
    /// One period of the paper's 2.3 V, 0.16 Hz sine from rest: 1382 and
    /// 1305 iterations (≈ 150 steps, ~20 Newton failures retried).
    pub const SINE_PERIOD: f64 = 1350.0;
    /// One steady state continued from the previous voltage (the
    /// Poisson–Boltzmann Newton on ϕ alone): 2.2 ms against 0.9 ms.
    pub const STEADY: f64 = 2.5;
    /// The small-signal analysis at one bias (steady state, linearised
    /// operator, slowest pole): 27 ms against 0.9 ms.
    pub const SMALL_SIGNAL: f64 = 30.0;
    /// One small-signal impedance Z(iω) per area: 0.4 ms against 0.9 ms.
    pub const IMPEDANCE: f64 = 0.5;
    /// The steady state with a Faradaic leak at the paper's 2.3 V: Newton
    /// from the blocking state stalls there, so it time-steps to steady
    /// state (`Pnp1d::run_to_steady`): 0.88 s against 0.9 ms.
    pub const LEAK_AT_PAPER_VOLTS: f64 = 1000.0;

    /// The work of a 1D PNP stage: `node_iterations` (nodes × the counts
    /// above) at [`super::SECONDS_PER_PNP1D_NODE_ITERATION`], plus its
    /// `plots` figures.
    pub fn work(node_iterations: f64, plots: usize) -> super::super::Work {
        super::super::Work {
            units: node_iterations,
            unit: "1D PNP node-iterations",
            seconds: node_iterations * super::SECONDS_PER_PNP1D_NODE_ITERATION
                + plots as f64 * super::SECONDS_PER_PLOT,
        }
    }
}

/// Seconds per elastica solve (Dormand–Prince in arc length, one moment
/// table): 4.5–13 µs at tolerances 1e-4 … 1e-12 (the committed
/// `beam-references` report, `tolerance_sweep.seconds`); 1e-5.
pub const SECONDS_PER_ELASTICA_SOLVE: f64 = 1e-5;

/// Seconds per point of a moment table M(z_k, t) from the model (the x
/// quadrature of Eq 51 at one z, or Eq 52 at one z): the `table1-physical`
/// trajectories, 1203 samples of two 33-point tables and two elastica
/// solves each, took 0.10 s with their plot: ≈ 0.9 µs a point; 1e-6.
pub const SECONDS_PER_MOMENT_POINT: f64 = 1e-6;

/// Seconds per mode-node term of the exact engine's field on a grid
/// (`ExactSolution::fields_on_grid`: per z mode and fixed-Talbot node, the
/// closed-form x profile at every x node): the committed `fd-vs-exact`
/// report's `seconds_exact`, 0.056 s … 0.434 s for 4001 modes × 24 nodes ×
/// 17 … 129 x nodes; 3.5e-8.
pub const SECONDS_PER_EXACT_MODE_NODE: f64 = 3.5e-8;

/// Seconds per evaluation of one data row by the exact engine at one
/// Laplace-domain point (an impedance row, or one fixed-Talbot node of a
/// trace row), uniform electrodes: the committed `identify-synthetic`
/// identify stage, 0.079 s for ≈ 62 forward evaluations × 1015 points and
/// five plots: 0.8 µs; 1e-6.
pub const SECONDS_PER_EXACT_EVAL: f64 = 1e-6;
