//! The discrete operator: Scharfetter–Gummel fluxes, the Poisson rows, the
//! residual of one implicit stage and its exact block-tridiagonal Jacobian.
//!
//! ```text
//! F_{i+½} = −[B(−δᵢ) c_{i+1} − B(δᵢ) cᵢ]/Δᵢ,   δᵢ = ϕ_{i+1} − ϕᵢ   [ScharfetterGummel1969]
//! Rᶜᵢ = m·Vᵢ(cᵢ − rᵢ) + θk (F_{i+½} − F_{i−½} − sᶜᵢ),    F_{−½} = F_{n+½} = 0 (blocking)
//! Rᵠᵢ = −(ϕ_{i+1} − ϕᵢ)/Δᵢ + (ϕᵢ − ϕ_{i−1})/Δ_{i−1} − Vᵢ(cᵢ − 1) − sᵠᵢ   (interior)
//! Rᵠ₀ = ϕ₀ + v/2,   Rᵠₙ = ϕₙ − v/2                                       (electrodes)
//! ```
//!
//! F is exact for a constant flux through a cell with linear ϕ; F = 0 ⇔
//! c_{i+1}/cᵢ = e^{−δᵢ}, so the discrete equilibrium is exactly Boltzmann.
//!
//! With the options of [`super::DoubleLayer`] (derived in
//! [`super::double_layer`]): a steric limit ν uses the effective potential
//! ψ = ϕ − ln(1 − νc) in δᵢ = ψ_{i+1} − ψᵢ (zero flux ⇔ Bikerman), and a
//! Stern layer δ turns the electrode rows into Robin rows:
//!
//! ```text
//! Rᵠ₀ = ϕ₀ + v/2 + δ q̃₋,   q̃₋ = −(ϕ₁ − ϕ₀)/Δ₀ − V₀(c₀ − 1)
//! Rᵠₙ = ϕₙ − v/2 + δ q̃₊,   q̃₊ = (ϕₙ − ϕₙ₋₁)/Δₙ₋₁ − Vₙ(cₙ − 1)
//! ```
//!
//! A Faradaic leak of scaled conductance g = 1/r̃ (`Stage::leak`) replaces
//! the blocking electrode faces by the linear reaction fluxes
//!
//! ```text
//! F_{−½} = g η₋,   F_{n+½} = −g η₊,   η₋ = −v/2 − μ₀,   η₊ = v/2 − μₙ
//! μᵢ = ϕᵢ + ln cᵢ − ln(1 − νcᵢ) + ln(1 − ν)      (cation electrochemical potential)
//! ```

use super::bernoulli::{bernoulli, bernoulli_derivative};
use super::double_layer::DoubleLayer;
use super::scales::Mesh;
/// A 2×2 block [\[∂Rᶜ/∂c, ∂Rᶜ/∂ϕ\], \[∂Rᵠ/∂c, ∂Rᵠ/∂ϕ\]] (layout of [`crate::linalg::solve_block2`]).
pub(crate) type Block = [f64; 4];

/// One implicit stage m·V(c − r) = θk·(rate) with Poisson at voltage v.
pub(crate) struct Stage<'a> {
    pub mesh: &'a Mesh,
    /// Mass coefficient m (1 for a time stage).
    pub mass: f64,
    /// θ·k (nondimensional).
    pub theta_k: f64,
    /// Right-hand side r of the c rows.
    pub rhs: &'a [f64],
    /// Nondimensional voltage v: ϕ(±a h) = ±v/2.
    pub v: f64,
    /// Cell-integrated sources (c rows, ϕ rows), if any.
    pub source: Option<&'a (Vec<f64>, Vec<f64>)>,
    /// Double-layer options (Stern rows, steric flux).
    pub layer: DoubleLayer,
    /// Scaled Faradaic conductance g = 1/r̃ of each electrode (0: blocking).
    pub leak: f64,
}

/// The cation's electrochemical potential μ(c, ϕ) (0 in the bulk, c = 1, ϕ = 0)
/// and ∂μ/∂c = 1/(c(1 − νc)).
fn mu(nu: f64, c: f64, phi: f64) -> (f64, f64) {
    let m = phi + c.ln() - (-nu * c).ln_1p() + (-nu).ln_1p();
    (m, 1.0 / (c * (1.0 - nu * c)))
}

/// The electrode-face fluxes (F_{−½}, F_{n+½}) of a leak g at voltage v
/// (both 0 for g = 0, the blocking electrodes).
pub(crate) fn leak_fluxes(
    layer: &DoubleLayer,
    g: f64,
    v: f64,
    c: &[f64],
    phi: &[f64],
) -> (f64, f64) {
    if g == 0.0 {
        return (0.0, 0.0);
    }
    let (n, nu) = (c.len() - 1, layer.nu());
    let eta_lo = -0.5 * v - mu(nu, c[0], phi[0]).0;
    let eta_up = 0.5 * v - mu(nu, c[n], phi[n]).0;
    (g * eta_lo, -g * eta_up)
}

/// The SG argument δᵢ: ϕ_{i+1} − ϕᵢ, or ψ_{i+1} − ψᵢ with ψ = ϕ − ln(1 − νc).
fn drop(layer: &DoubleLayer, c: &[f64], phi: &[f64], i: usize) -> f64 {
    match layer.steric {
        None => phi[i + 1] - phi[i],
        Some(s) => phi[i + 1] - phi[i] - (-s.nu * c[i + 1]).ln_1p() + (-s.nu * c[i]).ln_1p(),
    }
}

/// Face fluxes F_{i+½}, i = 0 … n−1.
pub(crate) fn fluxes(mesh: &Mesh, layer: &DoubleLayer, c: &[f64], phi: &[f64], out: &mut Vec<f64>) {
    out.clear();
    out.extend((0..mesh.dx.len()).map(|i| {
        let d = drop(layer, c, phi, i);
        -(bernoulli(-d) * c[i + 1] - bernoulli(d) * c[i]) / mesh.dx[i]
    }));
}

/// The leak of a stage: scaled conductance g (0: blocking) at voltage v.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Leak {
    pub g: f64,
    pub v: f64,
}

/// dc/dτ at every node: (−(F_{i+½} − F_{i−½}) + sᶜᵢ)/Vᵢ, the electrode faces
/// carrying the `leak` fluxes.
pub(crate) fn rate(
    mesh: &Mesh,
    layer: &DoubleLayer,
    leak: Leak,
    c: &[f64],
    phi: &[f64],
    src: Option<&(Vec<f64>, Vec<f64>)>,
) -> Vec<f64> {
    let mut f = Vec::new();
    fluxes(mesh, layer, c, phi, &mut f);
    let n = mesh.dx.len();
    let (f_lo, f_up) = leak_fluxes(layer, leak.g, leak.v, c, phi);
    (0..=n)
        .map(|i| {
            let up = if i < n { f[i] } else { f_up };
            let lo = if i > 0 { f[i - 1] } else { f_lo };
            let s = src.map_or(0.0, |s| s.0[i]);
            (lo - up + s) / mesh.vol[i]
        })
        .collect()
}

impl Stage<'_> {
    /// The residual (Rᶜ, Rᵠ) per node.
    pub fn residual(&self, c: &[f64], phi: &[f64], out: &mut Vec<[f64; 2]>) {
        let m = self.mesh;
        let n = m.dx.len();
        let mut f = Vec::with_capacity(n);
        fluxes(m, &self.layer, c, phi, &mut f);
        let delta = self.layer.delta();
        let (f_lo, f_up) = leak_fluxes(&self.layer, self.leak, self.v, c, phi);
        out.clear();
        for i in 0..=n {
            let up = if i < n { f[i] } else { f_up };
            let lo = if i > 0 { f[i - 1] } else { f_lo };
            let (sc, sp) = self.source.map_or((0.0, 0.0), |s| (s.0[i], s.1[i]));
            let rc = self.mass * m.vol[i] * (c[i] - self.rhs[i]) + self.theta_k * (up - lo - sc);
            let rp = if i == 0 {
                let r = phi[0] + 0.5 * self.v;
                match self.layer.stern {
                    None => r,
                    Some(_) => r + delta * charge_lower(m, c, phi),
                }
            } else if i == n {
                let r = phi[n] - 0.5 * self.v;
                match self.layer.stern {
                    None => r,
                    Some(_) => r + delta * charge_upper(m, c, phi),
                }
            } else {
                -(phi[i + 1] - phi[i]) / m.dx[i] + (phi[i] - phi[i - 1]) / m.dx[i - 1]
                    - m.vol[i] * (c[i] - 1.0)
                    - sp
            };
            out.push([rc, rp]);
        }
    }

    /// The exact Jacobian as 2×2 blocks (sub, diag, sup) over unknowns (cᵢ, ϕᵢ).
    pub(crate) fn jacobian(
        &self,
        c: &[f64],
        phi: &[f64],
        a: &mut Vec<Block>,
        b: &mut Vec<Block>,
        cc: &mut Vec<Block>,
    ) {
        let m = self.mesh;
        let n = m.dx.len();
        let tk = self.theta_k;
        a.clear();
        b.clear();
        cc.clear();
        a.resize(n + 1, [0.0; 4]);
        cc.resize(n + 1, [0.0; 4]);
        b.extend((0..=n).map(|i| [self.mass * m.vol[i], 0.0, 0.0, 0.0]));
        let nu = self.layer.nu();
        for j in 0..n {
            let d = drop(&self.layer, c, phi, j);
            let inv = 1.0 / m.dx[j];
            let g = (bernoulli_derivative(-d) * c[j + 1] + bernoulli_derivative(d) * c[j]) * inv;
            let (mut dfdc_l, mut dfdc_r) = (bernoulli(d) * inv, -bernoulli(-d) * inv);
            if self.layer.steric.is_some() {
                // ∂δ/∂cⱼ = −ν/(1 − νcⱼ), ∂δ/∂c_{j+1} = ν/(1 − νc_{j+1}); ∂F/∂δ = g.
                dfdc_l -= g * nu / (1.0 - nu * c[j]);
                dfdc_r += g * nu / (1.0 - nu * c[j + 1]);
            }
            // Row j gets +θk·dF, row j+1 gets −θk·dF.
            b[j][0] += tk * dfdc_l;
            b[j][1] += -tk * g;
            cc[j][0] += tk * dfdc_r;
            cc[j][1] += tk * g;
            a[j + 1][0] -= tk * dfdc_l;
            a[j + 1][1] -= -tk * g;
            b[j + 1][0] -= tk * dfdc_r;
            b[j + 1][1] -= tk * g;
        }
        if self.leak > 0.0 {
            // F_{n+½} = −g(v/2 − μₙ) enters row n with +θk, F_{−½} = g(−v/2 − μ₀)
            // row 0 with −θk: both add θk·g·(∂μ/∂c, 1) to the diagonal block.
            for i in [0, n] {
                let dmu = mu(nu, c[i], phi[i]).1;
                b[i][0] += tk * self.leak * dmu;
                b[i][1] += tk * self.leak;
            }
        }
        for i in 0..=n {
            if i == 0 || i == n {
                b[i][3] = 1.0;
                if let Some(st) = self.layer.stern {
                    let (d, inv) = (st.delta, 1.0 / m.dx[if i == 0 { 0 } else { n - 1 }]);
                    b[i][3] += d * inv;
                    b[i][2] = -d * m.vol[i];
                    if i == 0 {
                        cc[0][3] = -d * inv;
                    } else {
                        a[n][3] = -d * inv;
                    }
                }
            } else {
                b[i][2] = -m.vol[i];
                b[i][3] = 1.0 / m.dx[i] + 1.0 / m.dx[i - 1];
                a[i][3] = -1.0 / m.dx[i - 1];
                cc[i][3] = -1.0 / m.dx[i];
            }
        }
    }
}

/// Solves the Poisson rows for ϕ at fixed c (consistent initial/after-jump
/// state), with the Stern Robin rows if `delta` is given.
pub(crate) fn poisson(
    mesh: &Mesh,
    c: &[f64],
    v: f64,
    src_phi: Option<&[f64]>,
    delta: Option<f64>,
) -> Vec<f64> {
    let n = mesh.dx.len();
    let mut sub = vec![0.0; n + 1];
    let mut diag = vec![1.0; n + 1];
    let mut sup = vec![0.0; n + 1];
    let mut r = vec![0.0; n + 1];
    r[0] = -0.5 * v;
    r[n] = 0.5 * v;
    for i in 1..n {
        sub[i] = -1.0 / mesh.dx[i - 1];
        sup[i] = -1.0 / mesh.dx[i];
        diag[i] = 1.0 / mesh.dx[i] + 1.0 / mesh.dx[i - 1];
        r[i] = mesh.vol[i] * (c[i] - 1.0) + src_phi.map_or(0.0, |s| s[i]);
    }
    if let Some(d) = delta {
        let (i0, i1) = (1.0 / mesh.dx[0], 1.0 / mesh.dx[n - 1]);
        diag[0] = 1.0 + d * i0;
        sup[0] = -d * i0;
        r[0] += d * mesh.vol[0] * (c[0] - 1.0);
        diag[n] = 1.0 + d * i1;
        sub[n] = -d * i1;
        r[n] += d * mesh.vol[n] * (c[n] - 1.0);
    }
    crate::linalg::thomas(&sub, &diag, &sup, &mut r);
    r
}

/// Nondimensional charge per area on the electrode at ξ = +a h, from the
/// half-cell Poisson balance: q̃₊ = (ϕₙ − ϕₙ₋₁)/Δₙ₋₁ − Vₙ(cₙ − 1) (= ∂ξϕ at the face).
pub(crate) fn charge_upper(mesh: &Mesh, c: &[f64], phi: &[f64]) -> f64 {
    let n = mesh.dx.len();
    (phi[n] - phi[n - 1]) / mesh.dx[n - 1] - mesh.vol[n] * (c[n] - 1.0)
}

/// Nondimensional charge per area on the electrode at ξ = −a h:
/// q̃₋ = −∂ξϕ(−a h) = −(ϕ₁ − ϕ₀)/Δ₀ − V₀(c₀ − 1).
pub(crate) fn charge_lower(mesh: &Mesh, c: &[f64], phi: &[f64]) -> f64 {
    -(phi[1] - phi[0]) / mesh.dx[0] - mesh.vol[0] * (c[0] - 1.0)
}
