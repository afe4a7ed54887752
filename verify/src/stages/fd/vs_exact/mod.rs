//! The physical family against the exact 3D solution (`fd.exact`):
//! the same linear blocking-electrode problem solved by the FD on every
//! refinement level and by `ipmc3d::exact` (cosine modes × the closed-form
//! Laplace-domain solution in x), so FD − exact is the FD's own error.
//!
//! Norms are taken over the nodes off the electrode planes (the FD holds the
//! electrode data there; the exact cosine series of a sloped profile is
//! truncated there), relative to V/2 with V the largest |V_I| seen:
//!
//! - `max`: the whole box. With attenuated electrodes the data slope
//!   ∂zE = (a_L − 1)/L meets the insulating faces z = 0, L (∂zφ = 0) at the
//!   four edges x = ±h, z ∈ {0, L}. There the solution has an r·log r corner
//!   singularity (the Dirichlet–Neumann corner with non-compatible data:
//!   φ_z ≠ 0 on the Dirichlet side, φ_z = 0 on the Neumann side), its second
//!   derivatives are unbounded like log r, and the node nearest the edge
//!   sees an O(h) error: the whole-box max norm converges at order 1.
//! - `max_interior`: z ∈ (L/4, 3L/4), away from those edges: order 2.
//! - `l2`: volume-weighted over the box; the corner error lives on O(h²) of
//!   the area, so the L2 norm converges at order 2.
//!
//! The temporal check runs one grid at several dt with a transient input and
//! measures the volume-weighted L2 error against the exact transient (max
//! over the comparison times): order = the scheme's declared order while the
//! time error dominates the grid's spatial floor.

mod norms;
mod space;
mod time;

use super::common::error_maps;
use super::config::{FdElectrode, FdExactConfig};
use crate::error::Result;
use crate::stages::{Ctx, Scene};
use ipmc3d::exact::{ElectrodeProfile as ExactElectrodes, ExactSolution, ModeCounts};
use ipmc3d::fd::ElectrodeProfile;
use ipmc3d::signal::VoltageInput;

/// The electrode data both engines are run with.
struct Electrodes {
    /// `fd.electrode = "linear"`: the attenuated profile A(z).
    attenuate: bool,
    /// The constant a_L (validated at load).
    a_l: f64,
    fd: ElectrodeProfile,
    exact: ExactElectrodes,
    /// z modes of the exact engine (1 for uniform data).
    nz: usize,
}

impl Electrodes {
    fn new(s: &Scene, cfg: &FdExactConfig) -> Electrodes {
        let a_l = s.params.a_l.at(0.0);
        let attenuate = s.fd.electrode == FdElectrode::Linear;
        let (fd, exact, nz) = if attenuate {
            (
                ElectrodeProfile::Linear { a_l },
                ExactElectrodes::Linear { a_l },
                cfg.modes_z,
            )
        } else {
            (ElectrodeProfile::Uniform, ExactElectrodes::Uniform, 1)
        };
        Electrodes {
            attenuate,
            a_l,
            fd,
            exact,
            nz,
        }
    }
}

/// Runs the comparison (the scene's input on every level of the plan, then
/// the temporal sequence of `cfg.time`).
pub(super) fn run(ctx: &mut Ctx, cfg: &FdExactConfig) -> Result<()> {
    let s = ctx.scene;
    let el = Electrodes::new(s, cfg);
    let t0 = std::time::Instant::now();
    let ex = ExactSolution::new(&s.params, el.exact, ModeCounts { ny: 1, nz: el.nz })?;
    let setup = t0.elapsed().as_secs_f64();
    let space = space::space_sequence(s, cfg, &ex, el.fd, setup)?;
    let (Some(last), Some(finest)) = (space.rows.last(), &space.finest) else {
        return Ok(());
    };
    space::emit_checks(ctx, &space.rows, last, finest, el.attenuate);
    space::plot(ctx, &space.rows)?;
    ctx.series("fd", "fd_vs_exact_space", &space.rows)?;
    error_maps(
        ctx,
        &finest.grid,
        &finest.phi,
        &finest.exact,
        "exact",
        "exact",
    )?;
    let i0 = initial_current(s, cfg, &ex)?;
    emit_current_check(ctx, &ex, i0, el.attenuate, el.a_l);
    if let Some(tm) = &cfg.time {
        time::time_order(ctx, cfg, &ex, tm, el.fd)?;
    }
    Ok(())
}

/// The exact electrode current per volt just after a 1 V step, its δ split
/// off: I_reg(t0) at t0 = 1e-6/K.
fn initial_current(s: &Scene, cfg: &FdExactConfig, ex: &ExactSolution) -> Result<f64> {
    let k = ipmc3d::params::Derived::new(&s.params).k;
    let t0 = 1e-6 / k;
    let unit = VoltageInput::Constant { value: 1.0 };
    Ok(ex.response(
        &ipmc3d::exact::Quantity::CurrentRegular,
        &unit,
        t0,
        ipmc3d::exact::Inversion::Talbot {
            nodes: cfg.talbot_nodes,
        },
    )?)
}

/// `fd_exact_current_initial_rel`: I_reg(0⁺) = E_00/R_bulk per volt.
fn emit_current_check(ctx: &mut Ctx, ex: &ExactSolution, i0: f64, attenuate: bool, a_l: f64) {
    let e00 = if attenuate { 0.5 * (1.0 + a_l) } else { 1.0 };
    let r_bulk = ex.low_frequency().r_bulk;
    ctx.check(
        "fd_exact_current_initial_rel",
        (i0 * r_bulk / e00 - 1.0).abs(),
        format!("exact electrode current after a 1 V step with its δ (weight C_geo = {:.6e} F) split off: |I_reg(t)·R_bulk/E_00 − 1| at t = 1e-6/K (expected (2/√π)√(d t)/h + O(K t): the diffusion layers at the blocking electrodes)", ex.geometric_capacitance()),
    );
}
