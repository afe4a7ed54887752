//! The model's rows: its closed form has no charging dynamics, so its
//! charge and tip per volt are in phase with V at every frequency.

use std::f64::consts::PI;

use super::config::FrequencySource;
use super::row::row;
use crate::error::Result;
use crate::report::FrequencyRow;
use crate::stages::Scene;
use ipmc3d::beam::Beam;
use ipmc3d::exact::C64;
use ipmc3d::field::Point;
use ipmc3d::model::potential::Model;
use ipmc3d::quadrature::Rule;
use ipmc3d::signal::VoltageInput;

/// Gauss points per axis for the model's electrode average and tip integral.
const MODEL_QUAD: usize = 16;

/// The model's rows, their largest phase deviation from −90° \[deg\] and
/// the note that explains them.
pub(super) struct ModelRows {
    pub rows: Vec<FrequencyRow>,
    pub phase_dev_deg: f64,
    pub note: String,
}

/// The model's electrode charge per area per volt (odd part in V, t = 0,
/// averaged over the electrode) and its small-deflection tip per volt.
fn model_per_volt(s: &Scene, beam: &Beam) -> Result<(f64, f64)> {
    let p = &s.params;
    let build = |v: f64| Model::new(p, VoltageInput::Constant { value: v }, s.model);
    let (mp, mm) = (build(1.0)?, build(-1.0)?);
    let ry = Rule::gauss_legendre(MODEL_QUAD, 0.0, p.w);
    let rz = Rule::gauss_legendre(MODEL_QUAD, 0.0, p.l);
    let mut q = 0.0;
    for (&y, &wy) in ry.nodes.iter().zip(&ry.weights) {
        for (&z, &wz) in rz.nodes.iter().zip(&rz.weights) {
            let pt = Point::new(p.h, y, z, 0.0);
            let g = 0.5 * (mp.eval(pt)?.grad_phi[0] - mm.eval(pt)?.grad_phi[0]);
            q += wy * wz * p.kappa_e * g;
        }
    }
    q /= p.w * p.l;
    let mut tip = 0.0;
    for (&z, &wz) in rz.nodes.iter().zip(&rz.weights) {
        let m = 0.5 * (mp.moment_separable(z, 0.0)? - mm.moment_separable(z, 0.0)?);
        tip += wz * (p.l - z) * m;
    }
    Ok((q, tip / beam.yi))
}

/// The model's rows at `fs`: Z = V/(iωQ), the tip per volt in phase with V.
pub(super) fn rows(scene: &Scene, fs: &[f64], beam: &Beam) -> Result<ModelRows> {
    let p = &scene.params;
    let area = p.w * p.l;
    let (q, tip) = model_per_volt(scene, beam)?;
    let note = format!(
        "model: no charging dynamics — charge {q:e} C/(m²·V) in phase with V, Z = V/(iωQ) a pure capacitance {:e} F (phase −90° for q > 0), tip {tip:e} m/V in phase with V (0° or 180°); moment from the model's own Eq (51) reading, not the exact coupling",
        q * area
    );
    let mut rows = Vec::with_capacity(fs.len());
    let mut phase_dev_deg: f64 = 0.0;
    for &f in fs {
        let s = C64::new(0.0, 2.0 * PI * f);
        let z = 1.0 / (s * q * area);
        phase_dev_deg = phase_dev_deg.max((z.arg().to_degrees() + 90.0).abs());
        rows.push(row(
            FrequencySource::Model,
            f,
            z,
            q.abs(),
            C64::new(tip, 0.0),
        ));
    }
    Ok(ModelRows {
        rows,
        phase_dev_deg,
        note,
    })
}
