//! `fd.side_faces = "model"` end to end: the physical family with the
//! model's trace on all six faces reaches the model's φ (its continuum
//! steady state, U1 with Υ = 0) to the grid's order-2 error, while the
//! insulating side faces leave the side-face mismatch.

use crate::reliability_common::{check_value, fresh_dir, report, run};

/// Resolvable parameters (a·h ≈ 5.3), Υ = 0 so φ_model = U1; 1 V constant;
/// backward Euler with dt = 4000 s ≫ the charging time h/(a d) ≈ 170 s and
/// the face cells' diffusion time Δy²/d ≈ 25 s, 12 steps: the steady state.
fn scene(name: &str, side_faces: &str) -> String {
    format!(
        r#"{{"name": "{name}", "stages": ["fd"],
  "params": {{"h": 1e-4, "W": 2e-4, "L": 4e-4, "C_minus": 1e-3, "harmonics": 1}},
  "input": {{"kind": "constant", "value": 1.0}}, "model": {{"z_factor": "corner_consistent"}},
  "validity": {{"expect_invalid": true, "reason": "1 V = 40 RT/F with C⁻ = 1e-3 mol/m³"}},
  "fd": {{"boundary": "physical", "electrode": "model", "side_faces": "{side_faces}",
         "grids": [[24, 12, 24]], "scheme": "backward_euler", "dt": 4000.0, "t_end": 48000.0,
         "manufactured": false}}}}"#
    )
}

/// Measured: 2.13e-3 of V/2 with the model's side traces (the grid error of
/// `tests/library/fd_traces.rs` at these cells, to 1e-13), 2.23e-2 with
/// insulating side faces (the model's ∂nφ ≠ 0 there). Asserted: below
/// 2.5e-3, and the insulating error above 5 times it.
#[test]
fn model_side_faces_reach_the_model() {
    let dir = fresh_dir("side-faces");
    std::fs::create_dir_all(&dir).unwrap();
    let mut err = Vec::new();
    for sf in ["model", "insulating"] {
        let name = format!("sf-{sf}");
        let file = dir.join(format!("{name}.json"));
        std::fs::write(&file, scene(&name, sf)).unwrap();
        let out = dir.join("out");
        let o = run(&[
            "--scene".as_ref(),
            file.as_os_str(),
            "--out".as_ref(),
            out.as_os_str(),
        ]);
        assert_eq!(
            o.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        err.push(check_value(&report(&out, &name), "fd_model_error_max"));
    }
    eprintln!(
        "fd_model_error_max: model side faces {:e}, insulating {:e}",
        err[0], err[1]
    );
    assert!(err[0] < 2.5e-3, "{err:?}");
    assert!(err[1] > 5.0 * err[0], "{err:?}");
    let _ = std::fs::remove_dir_all(dir);
}
