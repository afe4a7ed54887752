//! The charge-eigenstress coupling σ = α0ρ across engines: the
//! FD's moment M = α0∬xρ dA of its own ρ against the model's closed form
//! with the same electrode data, and the tips' linearity in α0.

use ipmc3d::beam::{solve_arc_length, Beam, Interpolation, MomentCoordinate, Tabulated, Tolerance};
use ipmc3d::exact::{Coupling, ElectrodeProfile, ExactSolution, Inversion, ModeCounts, Quantity};
use ipmc3d::fd::diagnostics::fd_moment_charge_eigenstress;
use ipmc3d::fd::{integrate, BoundaryFamily, RunOptions, Scheme};
use ipmc3d::mesh::{Grid, Side, Spacing, Stretch};
use ipmc3d::model::corrected::ModelReadings;
use ipmc3d::model::potential::{Model, ModelOptions};
use ipmc3d::params::Params;
use ipmc3d::signal::VoltageInput;

fn table1() -> Params {
    Params {
        harmonics: 1,
        ..Params::default()
    }
}

/// Steady 2.3 V (t = 2 s ≈ 13.5 RC), corrected model, the FD holding the
/// model's own electrode trace: max over the z nodes of
/// |M_FD − M_model| / max|M_model| for M = α0∬xρ dA (α0 = 1; M is linear in
/// it). What remains is the FD's grid error in the Debye layers (the layer
/// is 17 nm, the first cell 2 nm / (nx/96)) plus the side faces (insulating
/// in the FD, not met by U1) and e^{−13.5} ≈ 1.4e-6 of charging.
/// Seen: 2.74e-2, 8.74e-3, 3.70e-3 at nx = 48, 96, 192 (falling 3.1×, 2.4×
/// per doubling: the layer error, not yet at its order-2 rate). The bound
/// 5e-3 at nx = 192 is 1.35× the measured value.
#[test]
fn fd_charge_eigenstress_moment_matches_model_steady_same_electrode_data() {
    let p = table1();
    let input = VoltageInput::Constant { value: 2.3 };
    let model = Model::new(&p, input, ModelOptions::corrected()).unwrap();
    let t = 2.0;
    let mut errs = Vec::new();
    for nx in [48usize, 96, 192] {
        let sp = Spacing::Tanh {
            toward: Side::Both,
            stretch: Stretch::FirstCell(2e-9 * 96.0 / nx as f64),
        };
        let grid = Grid::new(&p, [nx, 3, 16], [sp, Spacing::Uniform, Spacing::Uniform]).unwrap();
        let o = RunOptions::new(Scheme::TrBdf2, 0.05, vec![t]);
        let sol = integrate(
            &grid,
            &p,
            BoundaryFamily::Physical {
                input,
                electrodes: ipmc3d::fd::ElectrodeProfile::Model {
                    reading: ModelOptions::corrected().z_factor,
                    volts: 2.3,
                },
                electrode_field: Some(&model),
            },
            &o,
        )
        .unwrap();
        let m_fd = fd_moment_charge_eigenstress(&p, &grid, &sol.psi[0], 1.0).unwrap();
        let zs = grid.z.nodes();
        let m_model: Vec<f64> = zs
            .iter()
            .map(|&z| model.moment_charge_eigenstress(z, t, 1.0).unwrap())
            .collect();
        let scale = m_model.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let err = m_fd
            .iter()
            .zip(&m_model)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
            / scale;
        println!("nx = {nx}: max |M_FD − M_model| / max|M_model| = {err:.3e} (scale {scale:.4e} N·m per Pa·m³/C)");
        errs.push(err);
    }
    assert!(errs[2] < 5e-3, "{errs:?}");
    assert!(
        errs[0] / errs[1] > 2.0 && errs[1] / errs[2] > 2.0,
        "{errs:?}"
    );
}

/// The charge-eigenstress tips of every engine are linear in α0 (the
/// moment is α0 times a field integral; the elastica is linear while
/// κL ≪ 1: here κL ≤ 7e-4, so (κL)² ~ 5e-7), and α0 leaves the paper
/// coupling untouched (it does not enter Eq 39).
#[test]
fn charge_eigenstress_tips_linear_in_alpha0_every_engine() {
    let p = table1();
    let input = VoltageInput::Sine {
        amplitude: 2.3,
        frequency: 0.16,
        phase: 0.0,
    };
    let t = 1.5;
    let model = Model::new(&p, input, ModelOptions::corrected()).unwrap();
    let beam = Beam::from_params(&p, ModelReadings::corrected().inertia).unwrap();
    let tol = Tolerance::new(1e-11).unwrap();
    let zs: Vec<f64> = (0..=32).map(|i| p.l * i as f64 / 32.0).collect();
    let model_tip = |a0: f64| {
        let ms = zs
            .iter()
            .map(|&z| model.moment_charge_eigenstress(z, t, a0).unwrap())
            .collect();
        let m = Tabulated::new(zs.clone(), ms, Interpolation::CubicNatural).unwrap();
        solve_arc_length(&beam, &m, MomentCoordinate::MaterialArcLength, &tol)
            .unwrap()
            .tip_x
    };
    let (a, b) = (model_tip(1e-4), model_tip(1e-3));
    println!(
        "model tip/α0: {:.6e} at 1e-4, {:.6e} at 1e-3",
        a / 1e-4,
        b / 1e-3
    );
    assert!(
        (b / 1e-3 - a / 1e-4).abs() < 1e-5 * (a / 1e-4).abs(),
        "{a} {b}"
    );
    let ex = ExactSolution::new(
        &p,
        ElectrodeProfile::Model {
            reading: ModelOptions::corrected().z_factor,
            volts: 2.3,
        },
        ModeCounts { ny: 1, nz: 16 },
    )
    .unwrap();
    let inv = Inversion::Talbot { nodes: 16 };
    let ex_tip = |a0: f64| {
        let q = Quantity::Tip {
            coupling: Coupling::ChargeEigenstress { alpha0: a0 },
            beam,
        };
        ex.response(&q, &input, t, inv).unwrap()
    };
    let (ea, eb) = (ex_tip(1e-4), ex_tip(1e-3));
    assert!((eb - 10.0 * ea).abs() < 1e-12 * eb.abs(), "{ea} {eb}");
    // Same field, same integral: the FD moment is exactly linear too.
    let g = Grid::uniform(&p, [8, 3, 4]).unwrap();
    let psi =
        ndarray::Array3::from_shape_fn(g.shape(), |(i, _, k)| g.x.nodes()[i] * (1.0 + k as f64));
    let f1 = fd_moment_charge_eigenstress(&p, &g, &psi, 1e-4).unwrap();
    let f2 = fd_moment_charge_eigenstress(&p, &g, &psi, 1e-3).unwrap();
    for (x, y) in f1.iter().zip(&f2) {
        assert!((y - 10.0 * x).abs() <= 1e-13 * y.abs(), "{x} {y}");
    }
    assert!(fd_moment_charge_eigenstress(&p, &g, &psi, 0.0).is_err());
    // The paper coupling carries no α0.
    let paper = Quantity::Tip {
        coupling: Coupling::PaperEq39,
        beam,
    };
    let tp = ex.response(&paper, &input, t, inv).unwrap();
    assert!(tp.abs() > 0.0 && tp.abs() < 1e-3 * eb.abs() / 1e-3, "{tp}");
}
