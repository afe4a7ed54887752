//! The same 1D manufactured problem posed along x, y and z gives the same
//! error (catches index and stride bugs in the stencil, the transforms and
//! the Thomas sweep).

use ipmc3d::fd::manufactured::{max_error, Mms};
use ipmc3d::fd::{integrate, BoundaryFamily, RunOptions, Scheme};
use ipmc3d::field::Field;
use ipmc3d::mesh::{Grid, Side, Spacing, Stretch};
use std::f64::consts::FRAC_PI_2;

/// Seen: 3.03708e-3 along x, y and z, relative spread 1e-12 (passive axes 6 cells
/// each: with unequal passive counts the pinned passive faces change the error).
#[test]
fn mms_1d_error_same_along_each_axis() {
    // Cube of side 1 (x ∈ [−½, ½]); the 1D field varies along `axis` only
    // (phase π/2 and k = 0 make the other factors 1).
    let p = Mms::unit_params(1.0, 1.0);
    let active = 24;
    let graded = Spacing::Tanh {
        toward: Side::Low,
        stretch: Stretch::Factor(1.5),
    };
    let mut errs = [0.0; 3];
    for (axis, err) in errs.iter_mut().enumerate() {
        let mut k = [0.0; 3];
        let mut ph = [FRAC_PI_2; 3];
        k[axis] = 4.0;
        ph[axis] = 0.4;
        let f = Mms::new(&p, k, ph, 2.0);
        let mut cells = [6, 6, 6];
        let mut sp = [Spacing::Uniform; 3];
        cells[axis] = active;
        sp[axis] = graded;
        let g = Grid::new(&p, cells, sp).unwrap();
        let o = RunOptions::new(Scheme::TrBdf2, 0.02, vec![0.2]);
        let s = integrate(&g, &p, BoundaryFamily::Verification { field: &f }, &o).unwrap();
        *err = max_error(&g, &s.phi[0], 0.2, &|q| f.phi(q)).unwrap();
    }
    println!("errors along x, y, z: {errs:?}");
    assert!(
        errs[0] > 1e-5,
        "the test must see a real error: {}",
        errs[0]
    );
    for e in &errs[1..] {
        // Same arithmetic up to the order of summation in the stencil.
        assert!((e / errs[0] - 1.0).abs() < 1e-9, "{errs:?}");
    }
}
