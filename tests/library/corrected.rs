//! The corrected model ([`ipmc3d::model::corrected`]): its closed-form moment
//! against the quadrature of Eq (51), and the complete orthogonal x-basis of
//! U2 (S_N → Ψ, with its rate).

use crate::series_common::*;

/// The model of `p` driven by `input` under the corrected preset.
fn corrected_model(p: &Params, input: VoltageInput) -> Model {
    Model::new(p, input, ModelOptions::corrected()).unwrap()
}

use ipmc3d::convergence::{ConvergenceTable, RateFormula};
use ipmc3d::fd::{integrate, BoundaryFamily, RunOptions, Scheme};
use ipmc3d::field::{Field, Point};
use ipmc3d::mesh::Grid;
use ipmc3d::model::coefficients::{CoefficientReading, Coefficients, GramSolve};
use ipmc3d::model::corrected::{self, ModelPreset, ModelReadings};
use ipmc3d::model::face_limit::FaceData;
use ipmc3d::model::potential::{Model, ModelOptions};
use ipmc3d::model::printed_moment::{Eq53Reading, PrintedMoment};
use ipmc3d::model::psi::{Psi, PsiReading};
use ipmc3d::model::series::{SeriesQuantity, U2Series};
use ipmc3d::params::{InertiaReading, Params};
use ipmc3d::signal::VoltageInput;

/// The corrected closed form (Eq 53 with h, the sinh α̂3z term and k1e^{−λt})
/// against Eq (51) by graded Gauss quadrature of σ (16 points per panel).
/// Seen at Table 1 values, V = 2.3 V, z ∈ {0, 0.05, 0.3, 0.6, 0.95, 1}·L:
/// relative differences 6e-13 … 4.1e-11, with 16 or 24 points per panel
/// alike and in no common direction: the quadrature's rounding floor (σ
/// peaks 5e3 Debye lengths from the mid-plane), so the limit is 1e-10. The
/// test keeps 3 of the 6 z (the quadrature is ~3 s per z under load). Closed
/// form and exact separable sum agree to 1e-13.
/// Also at k1 = 2, λ = 1/s, where the time factor 2e^{−0.5} shows.
#[test]
fn corrected_moment_matches_eq51_quadrature() {
    // Ψ = 0: one harmonic keeps the (zero) U2 sum out of the point evaluations.
    let base = Params {
        harmonics: 1,
        ..Params::default()
    };
    let forced = Params {
        k1: 2.0,
        lambda: Some(1.0),
        ..base.clone()
    };
    for p in [base, forced] {
        let m = corrected_model(&p, VoltageInput::Constant { value: 2.3 });
        let pm = PrintedMoment::new(&p, m.derived(), Eq53Reading::Corrected);
        let mut worst: f64 = 0.0;
        for z in [0.0, 0.3 * p.l, 0.95 * p.l] {
            let t = 0.5;
            let closed = pm.with_time_factor(z, t, 2.3).unwrap();
            let quad = m.moment_quadrature(z, t, 16).unwrap();
            println!(
                "z = {z:.4}: closed {closed:.6e}, |closed − quad|/|quad| = {:.2e}",
                (closed - quad).abs() / quad.abs()
            );
            let exact = m.moment_separable(z, t).unwrap();
            assert!(closed.abs() > 0.0);
            worst = worst.max((closed - quad).abs() / quad.abs());
            assert!(
                (closed - exact).abs() <= 1e-13 * exact.abs(),
                "z = {z}: closed {closed:e} vs separable {exact:e}"
            );
            assert_eq!(corrected::moment(&m, z, t).unwrap(), closed);
        }
        assert!(worst < 1e-10, "closed form vs quadrature: {worst:e}");
        println!(
            "k1 = {}: corrected Eq 53 vs Eq 51 quadrature {worst:.2e}",
            p.k1
        );
    }
}

/// The printed Eq (53) and the with-h reading both miss the sinh α̂3z term
/// for the corner-consistent z-factor; the corrected one does not.
#[test]
fn corrected_moment_restores_the_dropped_term() {
    let p = Params::default();
    let m = corrected_model(&p, VoltageInput::Constant { value: 2.3 });
    let z = 0.5 * p.l;
    let exact = m.moment_separable(z, 0.0).unwrap();
    let with_h = PrintedMoment::new(&p, m.derived(), Eq53Reading::WithH)
        .with_time_factor(z, 0.0, 2.3)
        .unwrap();
    let fixed = PrintedMoment::new(&p, m.derived(), Eq53Reading::Corrected)
        .with_time_factor(z, 0.0, 2.3)
        .unwrap();
    assert!((fixed - exact).abs() < 1e-13 * exact.abs());
    assert!(
        (with_h - exact).abs() > 0.1 * exact.abs(),
        "{with_h} vs {exact}"
    );
}

/// The preset and the readings bundle.
#[test]
fn corrected_preset_readings() {
    assert_eq!(ModelPreset::Corrected.options(), ModelOptions::corrected());
    assert_eq!(ModelPreset::Printed.options(), ModelOptions::default());
    let r = ModelReadings::corrected();
    assert_eq!(r.inertia, InertiaReading::Standard);
    assert_eq!(r.options.coefficients, CoefficientReading::CompleteSine);
    assert_eq!(
        ModelReadings::printed().inertia,
        InertiaReading::Eq60Printed
    );
}

/// ‖Ψ − S_N‖/‖Ψ‖ on the moderate box by Parseval (the basis is orthogonal
/// with norms h, W/2, L/2): ‖Ψ − S_N‖² = ‖Ψ‖² − (hWL/4)Σc², ‖Ψ‖² from
/// products of monomial integrals. Exact up to rounding of the difference.
fn parseval_error(c: &Coefficients, psi: &Psi) -> f64 {
    let [bx, by, bz] = c.bases();
    let mut f2 = 0.0;
    for a in psi.terms() {
        for b in psi.terms() {
            f2 += a.coef
                * b.coef
                * bx.monomial_integral((a.px + b.px) as u32)
                * by.monomial_integral((a.py + b.py) as u32)
                * bz.monomial_integral((a.pz + b.pz) as u32);
        }
    }
    let s2: f64 = c.c().iter().map(|v| v * v).sum::<f64>() * H * W * L / 4.0;
    ((f2 - s2).max(0.0) / f2).sqrt()
}

/// Parseval against direct Gauss quadrature of (S_N − Ψ)² (grid evaluator),
/// N = 4 and 8: the two agree to 1e-9 relative (quadrature exact for the
/// polynomial × trigonometric integrand at 6 panels × 12 points).
#[test]
fn complete_basis_parseval_matches_quadrature() {
    let psi = test_psi(PsiReading::Printed);
    for n in [4, 8] {
        let c = moderate(n, &psi, CoefficientReading::CompleteSine);
        assert_eq!(c.gram_solve(), GramSolve::Diagonal);
        assert_eq!(c.gram_condition(), 1.0);
        let want = parseval_error(&c, &psi);
        let s = U2Series::new(c);
        let (xs, wx) = composite_rule(-H, H, 6, 12);
        let (ys, wy) = composite_rule(0.0, W, 6, 12);
        let (zs, wz) = composite_rule(0.0, L, 6, 12);
        let sn = s.grid(&xs, &ys, &zs, SeriesQuantity::Source).unwrap();
        let (mut e2, mut f2) = (0.0, 0.0);
        for ((i, j, l), v) in sn.indexed_iter() {
            let w = wx[i] * wy[j] * wz[l];
            let f = psi.value(xs[i], ys[j], zs[l]);
            e2 += w * (v - f).powi(2);
            f2 += w * f * f;
        }
        let got = (e2 / f2).sqrt();
        assert!(
            (got - want).abs() < 1e-9 * want,
            "N = {n}: quad {got:e} vs Parseval {want:e}"
        );
    }
}

/// S_N → Ψ itself on the complete basis (all of Ψ, both parities), at the
/// rate N^(−1/2) that sine series of functions not vanishing on the faces
/// allow (coefficients ∝ 1/j per axis, tail Σ_{j>N} j⁻² ∝ 1/N). Seen
/// (relative L², Eq 29 with every term, moderate box): N = 8: 0.445,
/// 16: 0.324, 32: 0.233, 64: 0.166, 128: 0.118; observed orders 0.455, 0.477,
/// 0.489, 0.494 → 1/2. The printed basis never reaches Ψ (it tends to
/// 2Ψ_odd, `tests/library/series_projection.rs`).
#[test]
fn complete_basis_series_converges_to_psi() {
    let psi = test_psi(PsiReading::Printed);
    let ns = [8usize, 16, 32, 64, 128];
    let errs: Vec<f64> = ns
        .iter()
        .map(|&n| parseval_error(&moderate(n, &psi, CoefficientReading::CompleteSine), &psi))
        .collect();
    let nf: Vec<f64> = ns.iter().map(|&n| n as f64).collect();
    let orders = ConvergenceTable::from_column("n", "error", RateFormula::CountRatio, &nf, &errs)
        .unwrap()
        .orders(0);
    println!("complete basis ‖Ψ − S_N‖/‖Ψ‖ {errs:?}, orders {orders:?}");
    assert!(errs.windows(2).all(|w| w[1] < w[0]), "{errs:?}");
    let last = orders[orders.len() - 1];
    assert!((last - 0.5).abs() < 0.02, "order {last}: {orders:?}");
    assert!(errs[errs.len() - 1] < 0.12, "{errs:?}");
}

/// The corrected model against the exact linear blocking-electrode solution
/// (`ipmc3d::exact`) at 2.3 V, with the model's own electrode data
/// E = Y(y)·Z(z) (corner-consistent) and the paper's coupling (Eq 39), so that
/// the remaining differences are the physics the closed form leaves out:
/// - steady state (t = 20 s ≫ RC = 0.148 s): the side faces — the exact field
///   meets insulating y and z faces, the model's U1 is one product mode
///   that does not;
/// - early time (t = RC): the charging dynamics — the model's charge follows
///   V_I(t) instantly.
///
/// Printed numbers are the measurement; the assertions bracket them.
#[test]
fn corrected_model_against_exact_engine() {
    use ipmc3d::exact::{
        Coupling, ElectrodeProfile, ExactSolution, Inversion, ModeCounts, Quantity,
    };
    use ipmc3d::model::reading::ZFactorReading;
    let p = Params {
        harmonics: 1,
        ..Params::default()
    };
    let v = 2.3;
    let step = VoltageInput::Step { value: v, t0: 0.0 };
    let model = corrected_model(&p, step);
    let prof = ElectrodeProfile::Model {
        reading: ZFactorReading::CornerConsistent,
        volts: v,
    };
    let inv = Inversion::Talbot { nodes: 32 };
    let mut diffs = Vec::new();
    let mut rc_ratio = 0.0;
    for n in [16usize, 64, 256] {
        let ex = ExactSolution::new(&p, prof, ModeCounts { ny: n, nz: n }).unwrap();
        let z = 0.5 * p.l;
        let q = Quantity::Moment {
            z,
            coupling: Coupling::PaperEq39,
        };
        let m_model = model.moment_separable(z, 20.0).unwrap();
        let m_steady = ex.response(&q, &step, 20.0, inv).unwrap();
        let m_rc = ex.response(&q, &step, 0.1476, inv).unwrap();
        let steady = (m_model - m_steady).abs() / m_steady.abs();
        println!(
            "modes {n}²: M(L/2) model {m_model:.6e}, exact steady {m_steady:.6e} (rel diff {steady:.3e}), exact at t = RC {m_rc:.6e} (ratio to steady {:.4})",
            m_rc / m_steady
        );
        diffs.push(steady);
        rc_ratio = m_rc / m_steady;
    }
    // Steady: the distance falls ∝ 1/modes (7.2e-2, 1.7e-2, 4.2e-3): it is
    // the exact engine's mode truncation, and the limit (Richardson, order 1)
    // is |4.2e-3 − (1.7e-2 − 4.2e-3)/3| ≲ 1e-4.
    assert!(
        diffs[2] < 6e-3 && diffs[0] / diffs[1] > 3.5 && diffs[1] / diffs[2] > 3.5,
        "{diffs:?}"
    );
    let limit = diffs[2] - (diffs[1] - diffs[2]) / 3.0;
    assert!(limit.abs() < 3e-4, "{limit}");
    // Charging: at t = RC the exact moment is 1 − e^{−1} = 0.632 of its steady
    // value; the model's is already 1.
    assert!((rc_ratio - 0.632).abs() < 0.005, "{rc_ratio}");
    // Electrode profile: with uniform electrodes the paper's coupling gives
    // M ≡ 0 exactly (∫x∂xψ = 0, no z-gradient); with the linear profile
    // a_L = 0.5 the exact steady moment is printed beside the model's.
    let z = 0.5 * p.l;
    let q = Quantity::Moment {
        z,
        coupling: Coupling::PaperEq39,
    };
    let uni = ExactSolution::new(&p, ElectrodeProfile::Uniform, ModeCounts { ny: 16, nz: 16 })
        .unwrap()
        .response(&q, &step, 20.0, inv)
        .unwrap();
    let lin = ExactSolution::new(
        &p,
        ElectrodeProfile::Linear { a_l: 0.5 },
        ModeCounts { ny: 16, nz: 256 },
    )
    .unwrap()
    .response(&q, &step, 20.0, inv)
    .unwrap();
    let m_model = model.moment_separable(z, 20.0).unwrap();
    println!("uniform electrodes: exact M = {uni:e}; linear a_L = 0.5: exact M = {lin:.6e}, model/linear = {:.4}", m_model / lin);
    assert!(uni.abs() < 1e-6 * m_model.abs(), "{uni}");
}

/// The charge-eigenstress coupling σ = α0ρ in the model
/// (`Model::moment_charge_eigenstress`) against the exact engine's
/// `Coupling::ChargeEigenstress` with the same electrode data, steady 2.3 V,
/// and against Gauss quadrature of α0∬xρ dA. α0 = 1 Pa·m³/C here only to fix
/// a scale: M is linear in α0 (no literature value is assumed).
#[test]
fn charge_eigenstress_moment_model_exact_quadrature() {
    use ipmc3d::exact::{
        Coupling, ElectrodeProfile, ExactSolution, Inversion, ModeCounts, Quantity,
    };
    use ipmc3d::field::Point;
    use ipmc3d::model::reading::ZFactorReading;
    use ipmc3d::quadrature::Rule;
    let p = Params {
        harmonics: 1,
        ..Params::default()
    };
    let v = 2.3;
    let step = VoltageInput::Step { value: v, t0: 0.0 };
    let model = corrected_model(&p, step);
    let z = 0.5 * p.l;
    let m = model.moment_charge_eigenstress(z, 20.0, 1.0).unwrap();
    // quadrature of x·ρ over the section, graded on the Debye layer
    let a1 = model.u1(20.0).unwrap().wavenumbers().alpha1_sq.sqrt();
    let rx = Rule::graded_both_ends(-p.h, p.h, 1.0 / a1, 16);
    let ry = Rule::composite(0.0, p.w, 2, 16);
    let mut quad = 0.0;
    for (&y, &wy) in ry.nodes.iter().zip(&ry.weights) {
        for (&x, &wx) in rx.nodes.iter().zip(&rx.weights) {
            quad += wx * wy * x * model.eval(Point::new(x, y, z, 20.0)).unwrap().rho;
        }
    }
    let q_err = (m - quad).abs() / quad.abs();
    let prof = ElectrodeProfile::Model {
        reading: ZFactorReading::CornerConsistent,
        volts: v,
    };
    let q = Quantity::Moment {
        z,
        coupling: Coupling::ChargeEigenstress { alpha0: 1.0 },
    };
    let ex = ExactSolution::new(&p, prof, ModeCounts { ny: 64, nz: 64 }).unwrap();
    let m_ex = ex
        .response(&q, &step, 20.0, Inversion::Talbot { nodes: 32 })
        .unwrap();
    println!(
        "charge eigenstress, α0 = 1: model {m:.6e}, quadrature rel diff {q_err:.2e}, exact (64² modes) {m_ex:.6e}, rel diff {:.3e}",
        (m - m_ex).abs() / m_ex.abs()
    );
    assert!(q_err < 1e-10, "{q_err}");
    assert!((m - m_ex).abs() < 1e-3 * m_ex.abs(), "{m} vs {m_ex}");
    assert!(model.moment_charge_eigenstress(z, 20.0, f64::NAN).is_err());
}

/// Steady tips at 2.3 V of the corrected model (standard I, Eq 63 in arc
/// length) for both couplings. Seen: paper coupling (Eq 39) 0.338 µm; charge
/// eigenstress δ/α0 = −1.425e-2 m per (Pa·m³/C) in the small-deflection limit
/// (α0 = 1e-3 Pa·m³/C gives κL ≈ 7e-4, δ = −14.3 µm): no α0 is assumed, the
/// tip for a given α0 is this times α0 while κL = α0·|M/α0|·L/YI ≪ 1 (the
/// sign: σ = α0ρ with α0 > 0 bends toward the anode).
#[test]
fn corrected_tips_at_2v3_both_couplings() {
    use ipmc3d::beam::{
        solve_arc_length, Beam, Interpolation, MomentCoordinate, Tabulated, Tolerance,
    };
    let p = Params {
        harmonics: 1,
        ..Params::default()
    };
    let model = corrected_model(&p, VoltageInput::Constant { value: 2.3 });
    let beam = Beam::from_params(&p, ModelReadings::corrected().inertia).unwrap();
    let tol = Tolerance::new(1e-10).unwrap();
    let zs: Vec<f64> = (0..=64).map(|i| p.l * i as f64 / 64.0).collect();
    let tip = |ms: Vec<f64>| {
        let m = Tabulated::new(zs.clone(), ms, Interpolation::CubicNatural).unwrap();
        solve_arc_length(&beam, &m, MomentCoordinate::MaterialArcLength, &tol)
            .unwrap()
            .tip_x
    };
    let paper = tip(zs
        .iter()
        .map(|&z| model.moment_separable(z, 0.0).unwrap())
        .collect());
    let alpha0 = 1e-3;
    let eig = tip(zs
        .iter()
        .map(|&z| model.moment_charge_eigenstress(z, 0.0, alpha0).unwrap())
        .collect());
    println!("tip at 2.3 V: paper coupling {paper:.4e} m; charge eigenstress δ/α0 = {:.4e} m per Pa·m³/C", eig / alpha0);
    assert!(paper.abs() > 1e-8 && paper.abs() < 1e-5, "{paper}");
    assert!(eig.abs() > 1e3 * paper.abs() * alpha0, "{eig}");
}

/// The model's φ_N, ψ_N (with the chosen face data) and, optionally, its own
/// Eq (16) defect tabulated on a grid's nodes: a static field for the FD
/// verification family (the scene's parameters have λ = 0 and a constant
/// input, so nothing depends on t).
struct NodeField {
    nodes: [Vec<f64>; 3],
    phi: ndarray::Array3<f64>,
    psi: ndarray::Array3<f64>,
    forcing: Option<ndarray::Array3<f64>>,
}

impl NodeField {
    fn new(m: &Model, g: &Grid, data: FaceData, forced: bool) -> Self {
        let (xs, ys, zs) = (g.x.nodes(), g.y.nodes(), g.z.nodes());
        let (phi, psi) = m.grid_face_data(xs, ys, zs, 0.0, data).unwrap();
        let forcing = forced.then(|| m.eq16_defect_grid(xs, ys, zs, 0.0).unwrap());
        NodeField {
            nodes: [xs.to_vec(), ys.to_vec(), zs.to_vec()],
            phi,
            psi,
            forcing,
        }
    }

    fn index(&self, p: Point) -> [usize; 3] {
        let mut idx = [0; 3];
        for (a, v) in [p.x, p.y, p.z].into_iter().enumerate() {
            idx[a] = self.nodes[a].binary_search_by(|n| n.total_cmp(&v)).unwrap();
        }
        idx
    }
}

impl Field for NodeField {
    fn phi(&self, p: Point) -> ipmc3d::Result<f64> {
        Ok(self.phi[self.index(p)])
    }
    fn psi(&self, p: Point) -> ipmc3d::Result<f64> {
        Ok(self.psi[self.index(p)])
    }
    fn forcing(&self, p: Point) -> ipmc3d::Result<f64> {
        Ok(self.forcing.as_ref().map_or(0.0, |f| f[self.index(p)]))
    }
}

/// The series-limit parameters (a·h ≈ 5.3, harmonic Ψ = Υ1x + Υ5xz, λ = 0).
fn fd_params(n: usize, psi: bool) -> Params {
    let mut p = Params {
        h: 1e-4,
        w: 2e-4,
        l: 4e-4,
        c_minus: 1e-3,
        harmonics: n,
        ..Params::default()
    };
    if psi {
        p.upsilon[0] = 2e3;
        p.upsilon[4] = 5e6;
    }
    p
}

/// The steady FD field (backward Euler, dt ≫ 1/K) with the model as data,
/// and max |φ_FD − φ_N| / max |φ_N|.
fn fd_steady(
    m: &Model,
    p: &Params,
    cells: [usize; 3],
    data: FaceData,
    forced: bool,
) -> (ndarray::Array3<f64>, f64) {
    let g = Grid::uniform(p, cells).unwrap();
    let f = NodeField::new(m, &g, data, forced);
    let o = RunOptions::new(Scheme::BackwardEuler, 1e6, vec![4e6]);
    let s = integrate(&g, p, BoundaryFamily::Verification { field: &f }, &o).unwrap();
    let phi_n = m
        .grid(g.x.nodes(), g.y.nodes(), g.z.nodes(), 0.0, false)
        .unwrap();
    let scale = phi_n.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let err = s.phi[0]
        .iter()
        .zip(phi_n.iter())
        .fold(0.0f64, |a, (u, v)| a.max((u - v).abs()));
    (s.phi[0].clone(), err / scale)
}

fn gaps(m: &Model, p: &Params, data: FaceData, forced: bool) -> Vec<f64> {
    FD_GRIDS
        .iter()
        .map(|&c| fd_steady(m, p, c, data, forced).1)
        .collect()
}

/// Observed orders of a sequence of grids refined by 2 ([`ConvergenceTable`]).
fn log2_orders(e: &[f64]) -> Vec<f64> {
    let levels: Vec<f64> = (0..e.len()).map(|k| k as f64).collect();
    ConvergenceTable::from_column("level", "gap", RateFormula::Log2, &levels, e)
        .unwrap()
        .orders(0)
}

const FD_GRIDS: [[usize; 3]; 3] = [[8, 8, 16], [16, 16, 32], [32, 32, 64]];

/// The corrected U2 against the FD verification family, like for like
/// (`ipmc3d::model::face_limit`, "What a truncation solves"): no truncation
/// solves Eq (16) (every term carries the common e^{−λt}), but φ_N is the
/// exact solution of Eq (16) forced by its own defect d·K̂·k1e^{−λt}·∇²S_N
/// with its own face traces, so the FD with that forcing converges to φ_N at
/// order 2. Without the forcing it does not (termwise face data: the gap
/// even grows). Seen (grids 8×8×16 → 32×32×64, max |φ_FD − φ_N|/max|φ_N|):
/// N = 4 forced 0.0706, 0.0167, 0.00412 (orders 2.08, 2.02); N = 8 forced
/// 0.124, 0.0314, 0.00767 (1.98, 2.03); N = 4 unforced termwise 0.394,
/// 0.455, 0.461. U1 alone (Ψ = 0): 0.0159, 0.00447, 0.00123 (1.83, 1.86;
/// the scene corrected-vs-fd, one level finer, sees 1.99).
#[test]
fn corrected_u2_fd_forced_by_its_defect_converges_at_order_2() {
    for n in [4usize, 8] {
        let p = fd_params(n, true);
        let m = corrected_model(&p, VoltageInput::Constant { value: 1.0 });
        let e = gaps(&m, &p, FaceData::Termwise, true);
        let q = log2_orders(&e);
        println!("N = {n}: forced {e:?}, orders {q:?}");
        assert!(e[2] < 0.01, "N = {n}: {e:?}");
        assert!(
            (q[1] - 2.0).abs() < 0.1,
            "N = {n}: orders {q:?}, errors {e:?}"
        );
        if n == 4 {
            let free = gaps(&m, &p, FaceData::Termwise, false);
            assert!(free.iter().all(|&g| g > 0.35), "unforced termwise {free:?}");
        }
    }
    let p = fd_params(1, false);
    let m = corrected_model(&p, VoltageInput::Constant { value: 1.0 });
    let e = gaps(&m, &p, FaceData::Termwise, false);
    let q = log2_orders(&e);
    assert!(q[0] > 1.75 && q[1] > q[0] && q[1] < 2.1, "U1: {e:?}, {q:?}");
}

/// The N → ∞ claim on the corrected basis: U2_N = S_N = 0 on every face, so
/// the one-sided limit face data ψ = k1e^{−λt}K̂(U1 − Ψ) do not depend on N
/// and the FD field with them is one field (same to rounding for N = 4, 8,
/// 16); its gap to φ_N falls with N. Seen on 32×32×64: 0.156, 0.0678, 0.0237
/// (N = 4, 8, 16; rates 1.2, 1.5).
#[test]
fn corrected_u2_fd_limit_field_is_one_field() {
    let cells = FD_GRIDS[2];
    let mut fields = Vec::new();
    let mut g = Vec::new();
    for n in [4usize, 8, 16] {
        let p = fd_params(n, true);
        let m = corrected_model(&p, VoltageInput::Constant { value: 1.0 });
        let (phi, gap) = fd_steady(&m, &p, cells, FaceData::OneSidedLimit, false);
        fields.push(phi);
        g.push(gap);
    }
    println!("limit gaps {g:?}");
    let scale = fields[0].iter().fold(0.0f64, |a, v| a.max(v.abs()));
    for f in &fields[1..] {
        let d = f
            .iter()
            .zip(fields[0].iter())
            .fold(0.0f64, |a, (u, v)| a.max((u - v).abs()));
        assert!(d <= 1e-12 * scale, "{d:e} vs {scale:e}");
    }
    assert!(g[1] < 0.5 * g[0] && g[2] < 0.5 * g[1], "{g:?}");
}
