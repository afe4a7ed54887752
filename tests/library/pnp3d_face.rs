//! The 3D PNP's electrode data on the face nodes ([`FaceProfile`]): a table
//! equal to a profile reproduces the profile's run; a y-independent table
//! linear in z is the linear A(z); the model's Y·Z trace at small V is its
//! linear FD counterpart with the same electrode data to O(V²).

use ndarray::Array2;

use super::pnp3d::{fd_linear_field, max_rel};
use ipmc3d::convergence::{ConvergenceTable, RateFormula};
use ipmc3d::fd::{ElectrodeProfile, Scheme};
use ipmc3d::mesh::Grid;
use ipmc3d::model::reading::ZFactorReading;
use ipmc3d::params::Params;
use ipmc3d::pnp::{DoubleLayer, FaceProfile, Options3d, Pnp3d, StepOptions3d, Stern};
use ipmc3d::signal::VoltageInput;

/// The model's Y·Z trace at the paper's 2.3 V (a_L and α̂3 at that voltage).
const MODEL_TRACE: ElectrodeProfile = ElectrodeProfile::Model {
    reading: ZFactorReading::CornerConsistent,
    volts: 2.3,
};

/// Largest relative difference of c, ϕ and the charge samples of two runs.
fn run_gap(a: &ipmc3d::pnp::Run3d, b: &ipmc3d::pnp::Run3d) -> f64 {
    let q = |r: &ipmc3d::pnp::Run3d| r.samples.iter().map(|s| s.q_upper).collect::<Vec<_>>();
    max_rel(&a.field.c, &b.field.c)
        .max(max_rel(&a.field.phi, &b.field.phi))
        .max(max_rel(&q(a), &q(b)))
}

/// A table sampled on the face from the uniform and the linear profile's
/// formula, E = 1 and E = 1 + (a_L − 1) z/L, gives the profile's run, with
/// fixed TR-BDF2 steps at 2.3 V and with the adaptive driver: the electrode
/// data are the same numbers, so the runs agree to rounding (seen: 0, bit
/// for bit; bound 1e-12).
#[test]
fn pnp3d_face_table_reproduces_uniform_and_linear_runs() {
    let p = Params::default();
    let g = Grid::electrode_graded(&p, [40, 3, 4], 5e-9).unwrap();
    let (ys, zs) = (g.y.nodes(), g.z.nodes());
    let a_l = p.a_l.at(1.0);
    let input = VoltageInput::Constant { value: 2.3 };
    let dts = [1e-6, 3e-6, 9e-6];
    for (profile, e) in [
        (
            ElectrodeProfile::Uniform,
            Box::new(|_: f64| 1.0) as Box<dyn Fn(f64) -> f64>,
        ),
        (
            ElectrodeProfile::Linear { a_l },
            Box::new(move |z: f64| 1.0 + (a_l - 1.0) * z / p.l),
        ),
    ] {
        let table = Array2::from_shape_fn((ys.len(), zs.len()), |(_, k)| e(zs[k]));
        let by_profile = Pnp3d::new(&p, &g, profile).unwrap();
        let by_table =
            Pnp3d::with_face(&p, &g, FaceProfile::from_values(&g, table).unwrap()).unwrap();
        let o = Options3d::default();
        let run = |s: &Pnp3d| s.run_steps(&input, &dts, Scheme::TrBdf2, &o).unwrap();
        let fixed = run_gap(&run(&by_profile), &run(&by_table));
        let times = [1e-5, 1e-4];
        let ad = |s: &Pnp3d| {
            s.run_adaptive(&input, &times, &StepOptions3d::default())
                .unwrap()
        };
        let (a, b) = (ad(&by_profile), ad(&by_table));
        let adaptive = a.fields.iter().zip(&b.fields).fold(0.0f64, |m, (x, y)| {
            m.max(max_rel(&x.c, &y.c)).max(max_rel(&x.phi, &y.phi))
        });
        println!(
            "{}: fixed {fixed:.3e}, adaptive {adaptive:.3e}",
            profile.name()
        );
        assert!(
            fixed <= 1e-12 && adaptive <= 1e-12,
            "{fixed:e} {adaptive:e}"
        );
    }
}

/// A y-independent table linear in z, written as the interpolation
/// a_L·z/L + (1 − z/L) (equal to 1 + (a_L − 1) z/L to rounding), is the
/// linear A(z) run, here with a Stern layer (δ = 1), whose electrode rows
/// carry the data into Poisson's boundary rows: seen 3.9e-17, bound 1e-12.
/// The same table with a y-variation 1 + 0.2 cos(πy/W) moves the run by
/// far more (seen 0.17; bound > 1e-3): the test sees the y-dependence.
#[test]
fn pnp3d_face_linear_in_z_is_the_linear_profile_with_stern() {
    let p = Params::default();
    let g = Grid::electrode_graded(&p, [40, 4, 4], 5e-9).unwrap();
    let a_l = 0.3;
    let dl = DoubleLayer {
        stern: Some(Stern { delta: 1.0 }),
        ..DoubleLayer::default()
    };
    let input = VoltageInput::Constant { value: 2.3 };
    let run = |s: Pnp3d| {
        s.with_double_layer(dl)
            .unwrap()
            .run(
                &input,
                1e-5,
                3,
                Scheme::BackwardEuler,
                &Options3d::default(),
            )
            .unwrap()
    };
    let linear = run(Pnp3d::new(&p, &g, ElectrodeProfile::Linear { a_l }).unwrap());
    let table = FaceProfile::from_fn(&g, |_, z| a_l * (z / p.l) + (1.0 - z / p.l)).unwrap();
    let same = run(Pnp3d::with_face(&p, &g, table).unwrap());
    let pi = std::f64::consts::PI;
    let varied = FaceProfile::from_fn(&g, |y, z| {
        (1.0 + 0.2 * (pi * y / p.w).cos()) * (a_l * (z / p.l) + (1.0 - z / p.l))
    })
    .unwrap();
    let other = run(Pnp3d::with_face(&p, &g, varied).unwrap());
    let (gap, moved) = (run_gap(&linear, &same), run_gap(&linear, &other));
    println!("linear in z: {gap:.3e}; with the y-variation: {moved:.3e}");
    assert!(gap <= 1e-12, "{gap:e}");
    assert!(moved > 1e-3, "{moved:e}");
}

/// The model's Y·Z trace (U1 at 2.3 V, varying in y and z) against the
/// linear physical FD holding the same electrode data on the same grid and
/// steps (backward Euler, as the linear-A(z) test in `pnp3d.rs`): the
/// relative charge difference is the nonlinearity alone, odd in V, so it
/// vanishes at rate 2 in V (the tolerance of that test: |rate − 2| ≤ 0.1);
/// the c field differs by its even part, O(V²) against c − 1 = O(V): rate 1.
/// At 1 mV (0.039 RT/F) the charge difference is the rate-2 extrapolation
/// of the smallest level's within 10 %. Seen: charge 1.36e-3, 3.42e-4,
/// 8.56e-5 (rates 1.995, 1.999);
/// field 0.122, 0.061, 0.031 (rates 0.995, 1.000); at 1 mV 3.355e-6 against
/// the extrapolated 3.354e-6.
#[test]
fn pnp3d_model_trace_small_voltage_limit_against_linear_fd() {
    let p = Params::default();
    let g = Grid::electrode_graded(&p, [60, 4, 8], 5e-9).unwrap();
    let s3 = Pnp3d::new(&p, &g, MODEL_TRACE).unwrap();
    let (ny, nz) = s3.face().shape();
    let (a0, a_mid) = (s3.face().at(0, nz / 2), s3.face().at(ny / 2, nz / 2));
    assert!(
        (a0 / a_mid - 1.0).abs() > 1e-3,
        "Y·Z varies in y: {a0} {a_mid}"
    );
    let vt = s3.scales().thermal_voltage;
    let (dt, steps) = (0.5, 2);
    let mut o = Options3d::default();
    o.newton.tol = 1e-4;
    let diffs = |volts: f64| {
        let input = VoltageInput::Constant { value: volts };
        let run = s3
            .run(&input, dt, steps, Scheme::BackwardEuler, &o)
            .unwrap();
        let q = run.samples.last().unwrap().q_upper;
        let fd = fd_linear_field(&p, &g, &s3, MODEL_TRACE, (volts, dt, steps));
        let ql = s3.sample(&fd).q_upper;
        let dc: Vec<f64> = fd.c.iter().map(|c| c - 1.0).collect();
        let field = run
            .field
            .c
            .iter()
            .zip(&fd.c)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
            / dc.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        ((q / ql - 1.0).abs(), field)
    };
    let levels = [0.8, 0.4, 0.2];
    let (dq, dc): (Vec<f64>, Vec<f64>) = levels.iter().map(|v| diffs(v * vt)).unzip();
    let rate = |d: &[f64]| {
        ConvergenceTable::from_column("V/V_T", "diff", RateFormula::Log2, &levels, d)
            .unwrap()
            .orders(0)
    };
    let (rq, rc) = (rate(&dq), rate(&dc));
    let (q_mv, _) = diffs(1e-3);
    let predicted = dq[2] * (1e-3 / (0.2 * vt)).powi(2);
    println!("Y·Z small-V: charge {dq:?} rates {rq:.3?}; field {dc:.3?} rates {rc:.3?}; 1 mV {q_mv:.3e} (rate-2 extrapolation {predicted:.3e})");
    assert!(dq.windows(2).all(|w| w[1] < w[0]) && dc.windows(2).all(|w| w[1] < w[0]));
    assert!((rq[rq.len() - 1] - 2.0).abs() < 0.1, "{rq:?}");
    assert!((rc[rc.len() - 1] - 1.0).abs() < 0.1, "{rc:?}");
    assert!(
        (q_mv / predicted - 1.0).abs() < 0.1,
        "{q_mv:e} vs {predicted:e}"
    );
}

/// A table of the wrong shape, a non-finite value and a sheet-resistance
/// electrode (no static profile) are typed refusals naming the key.
#[test]
fn pnp3d_face_bad_data_refused_typed() {
    let p = Params::default();
    let g = Grid::electrode_graded(&p, [20, 3, 3], 5e-9).unwrap();
    let name = |e: ipmc3d::Error| match e {
        ipmc3d::Error::InvalidParameter { name, .. } => name,
        other => panic!("expected InvalidParameter, got {other:?}"),
    };
    let wrong = FaceProfile::from_values(&g, Array2::ones((4, 3))).unwrap_err();
    assert_eq!(name(wrong), "pnp3d.face_profile");
    let nan = FaceProfile::from_fn(&g, |y, _| if y > 0.0 { f64::NAN } else { 1.0 }).unwrap_err();
    assert_eq!(name(nan), "pnp3d.face_profile");
    let other = Grid::electrode_graded(&p, [20, 4, 3], 5e-9).unwrap();
    let face = FaceProfile::from_profile(&p, &other, ElectrodeProfile::Uniform).unwrap();
    assert_eq!(
        name(Pnp3d::with_face(&p, &g, face).err().unwrap()),
        "pnp3d.face_profile"
    );
    let sheet = ElectrodeProfile::SheetResistance {
        ohm_per_square: 1.0,
    };
    assert_eq!(name(Pnp3d::new(&p, &g, sheet).err().unwrap()), "electrodes");
}
