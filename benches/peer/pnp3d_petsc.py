"""The 3D cation-only Poisson–Nernst–Planck problem on PETSc, written
independently of ipmc3d's `Pnp3d`, for `mpirun -np P`.

Usage:

    mpirun -np 2 /usr/bin/python3 benches/peer/pnp3d_petsc.py CASE_DIR/case.json \
        --json OUT.json [--levels 0,1] [--max-steps N] [PETSc options]
    /usr/bin/python3 benches/peer/pnp3d_petsc.py report DIR RESULTS.json

`report` reads DIR/<case>/{case,ipmc3d,petsc_np1,petsc_np2}.json and
DIR/scale_*/petsc_np*.json, and writes the `pnp3d` key of RESULTS.json
(other keys untouched); see `report()` for the measures.

CASE_DIR/case.json is written by `cargo run --release --example pnp3d_ref`:
the node coordinates of the three axes [m], the scales, the input V(t), the
electrode profile A(z), the double-layer options (δ, ν), the step sequences
(one per dt level) and the probe nodes. Nothing else of ipmc3d is read.

Model (nondimensional: ξ = a·x, c = C⁺/C⁻, ϕ = φF/RT, τ = K·t, K = d a²)
on the box [−a h, a h] × [0, a W] × [0, a L]:

    ∂τc = −∇·J,   J = −(∇c + c∇ψ),   ψ = ϕ − ln(1 − νc)   (Bikerman ν; ν = 0 dilute)
    −∇²ϕ = c − 1
    x = ±h:  J·n = 0,  ϕ ± δ ∂ξϕ = ±v(t)/2 · A(z)          (Stern δ; δ = 0 Dirichlet)
    v = V(t)/(RT/F),   A(z) = 1 (uniform) or 1 + (a_L − 1) z/L (linear)
    y, z faces: J·n = 0, ∂nϕ = 0;   c(·, 0) = 1

Discretisation: vertex-centred finite volumes on the tensor grid (graded x).
Per axis, node ξ_i, cell width Δ_i = ξ_{i+1} − ξ_i, dual length
V_i = (Δ_{i−1} + Δ_i)/2 (half cells at the ends); dual cell volume
V_p = V^x_i V^y_j V^z_k. Through the face between p and its upper neighbour
q along one axis (face area A_f = product of the other two dual lengths) the
Scharfetter–Gummel flux per area

    F_pq = −[B(−δ) c_q − B(δ) c_p] / Δ,   δ = ψ_q − ψ_p,   B(s) = s/(eˢ − 1),

the exact flux of a cell with linear ψ and constant J (zero flux ⇔ the
Boltzmann/Bikerman ratio c_q/(1 − νc_q) = e^{−δ} c_p/(1 − νc_p)). Rows, each
divided by the in-plane dual area V^y_j V^z_k so that a state constant in
(y, z) has the rows of the 1D problem:

    c-row:  V^x_i ∂τc_p + Σ_faces (A_f/(V^y V^z)) (±F)_out = 0
    ϕ-row:  P_p := Σ_nb (A_f/(V^y V^z)) (ϕ_p − ϕ_nb)/Δ − V^x_i (c_p − 1) = 0   (0 < i < n_x)
    electrode planes i = 0, n_x:  ϕ_p ∓ v/2·A(z_k) + δ P_p = 0

(P_p at an electrode node is its half-cell Gauss balance, the charge per
area q̃ of that electrode: ϕ + δ q̃ = v/2 is the Robin row of the Stern
layer.) Electrode charge on x = +h: q = (q₀/a²) Σ_jk V^y_j V^z_k
[(ϕ_n − ϕ_{n−1})/Δ_{n−1} − V^x_n (c_n − 1)] [C], q₀ = κe a RT/F. Moment per
α0 (the charge-eigenstress moment σ = α0 ρ, M = α0 W ∫ x ρ dx of a field
uniform in y, z, here averaged over the length): M/α0 = (1/L) ∫ x ρ dV
[C], ρ = F C⁻ (c − 1), trapezoid weights.

Time and solves: PETSc TS BDF of order 2 (variable-step BDF2, L-stable
(A-stable, stiffly decaying); the time derivative enters only the c-rows,
so the Poisson rows are the algebraic part of an index-1 DAE, handled by
the implicit form F(t, u, u̇) = 0), with the steps of the exported
sequence, no adaptivity. Every step: SNES Newton with a backtracking line
search (rtol 1e-12 or atol 1e-10 on the scaled rows: the rounding floor of
the 3 V rows is ~1e-12). The Jacobian is assembled
analytically (the exact derivatives of the SG flux: ∂F/∂c_p = B(δ)/Δ − g s_p,
∂F/∂c_q = −B(−δ)/Δ + g s_q, ∂F/∂ϕ_q = −∂F/∂ϕ_p = g,
g = (B′(−δ) c_q + B′(δ) c_p)/Δ, s = ν/(1 − νc)), solved by LU with MUMPS
(KSP preonly, PC lu; `-pc_factor_mat_solver_type superlu_dist` or any
other PETSc option can be appended on the command line). It matches
PETSc's finite-difference Jacobian (-snes_test_jacobian) to ~1e-10. The initial ϕ
solves Poisson with c = 1 and the electrode data at t = 0.

With a steric limit (ν > 0) the default unknowns are (y, ϕ), y = −ln(1 −
νc)/ν (see Problem.conc), stepped by run_level_bdf2: the same
variable-step BDF2 applied to c (conservative), one SNES solve per step
with full Newton steps, atol 1e-13. The unknown c (`--unknown c
--stepper ts`: TS BDF2, the reduced-space VI Newton vinewtonrsls with the
bounds 0 ≤ c ≤ (1 − 1e-15)/ν) fails on steady_3v_layer twice over: the
line search cuts the full step to λ = 0.1 from t ≈ 1.5 ms (its merit
‖F‖ rises for λ = 1; no iterate near a bound), 50 iterations without
convergence at step 23; and with full steps (`--stepper bdf2`) Newton in
c overshoots the lattice once the layer saturates (ln(1 − νc) is concave
in c; DIVERGED_DTOL at step 25, t = 11 ms). See benches/peer/README.md.
The Jacobian in y is that in c
times dc/dy = 1 − νc on the first unknown's column, in the combined form
(no 1/(1 − νc)); central differences along random directions at a state
with 1 − νc down to e⁻¹⁵ and |ϕ| up to 40 match it to 2.5e-11 (PETSc's
one-sided -snes_test_jacobian: 9.1e-8, its O(h) truncation).

The DMDA is created with sizes (n_z, n_y, n_x) and 2 dof (c, ϕ), so that
its natural ordering is ipmc3d's (x slowest, z fastest); each rank holds a
box of nodes with one ghost layer (star stencil).

Output JSON: per level the times, V, q₊ per step, at the end the moment,
c and ϕ at the probe nodes, min c, wall time of the time loop, Newton and
linear iteration counts, peak resident memory summed over the ranks, the
rank count and the load average.
"""

import argparse
import json
import resource
import sys
import time

import numpy as np

REPORT = len(sys.argv) > 1 and sys.argv[1] in ("report", "report-update")


def parse():
    """Own options first; everything unknown goes to PETSc."""
    p = argparse.ArgumentParser()
    p.add_argument("case", help="case.json written by the pnp3d_ref example")
    p.add_argument("--json", required=True, help="output JSON")
    p.add_argument("--levels", default=None, help="comma-separated dt levels (default: all)")
    p.add_argument("--max-steps", type=int, default=None, help="stop each level after N steps")
    p.add_argument("--unknown", choices=["c", "y"], default=None,
                   help="first unknown: c, or y = -ln(1 - nu c)/nu (default: y with a steric limit, else c)")
    p.add_argument("--stepper", choices=["ts", "bdf2"], default=None,
                   help="PETSc TS BDF2, or the BDF2 loop of run_level_bdf2 (default: bdf2 for y, else ts)")
    return p.parse_known_args()


if not REPORT:
    import petsc4py

    OPTS, PETSC_ARGS = parse()
    petsc4py.init([sys.argv[0]] + PETSC_ARGS)
    from petsc4py import PETSc  # noqa: E402
    from mpi4py import MPI  # noqa: E402

    COMM = PETSc.COMM_WORLD
    MCOMM = COMM.tompi4py()


def log(*a):
    if COMM.rank == 0:
        print(*a, flush=True)


def bern(s):
    """B(s) = s/(eˢ − 1), series near 0, exact limits B(s) → −s (s → −∞), 0 (s → ∞)."""
    s = np.asarray(s, dtype=float)
    out = np.empty_like(s)
    small = np.abs(s) < 1e-5
    x = s[small]
    out[small] = 1.0 - x / 2.0 + x * x / 12.0
    x = s[~small]
    with np.errstate(over="ignore"):
        out[~small] = x / np.expm1(x)
    return out


def dbern(s):
    """B′(s) = B(s)(1 − B(−s))/s (no cancellation on either side), series near 0."""
    s = np.asarray(s, dtype=float)
    out = np.empty_like(s)
    small = np.abs(s) < 1e-2
    x = s[small]
    out[small] = -0.5 + x / 6.0 - x ** 3 / 180.0 + x ** 5 / 5040.0
    x = s[~small]
    out[~small] = bern(x) * (1.0 - bern(-x)) / x
    return out


class Axis:
    """Nondimensional axis: nodes ξ, cell widths Δ, dual lengths V."""

    def __init__(self, nodes_m, a):
        self.x = np.asarray(nodes_m, dtype=float)
        xi = self.x * a
        self.d = np.diff(xi)
        self.v = np.zeros(len(xi))
        self.v[:-1] += 0.5 * self.d
        self.v[1:] += 0.5 * self.d
        self.w = self.v / a  # physical trapezoid weights [m]

    def __len__(self):
        return len(self.x)


class Problem:
    """The discrete PNP problem of one case on a DMDA."""

    def __init__(self, case):
        sc = case["scales"]
        self.sc = sc
        a = sc["a_per_m"]
        self.K = sc["k_per_s"]
        self.ax = [Axis(case["nodes_m"][k], a) for k in "xyz"]
        nx, ny, nz = (len(v) for v in self.ax)
        self.shape = (nx, ny, nz)
        dl = case["double_layer"]
        self.delta = dl["stern_delta"]
        self.nu = float(dl["steric_nu"] or 0.0)
        # First unknown per node: c itself, or y = −ln(1 − νc)/ν (freelog; see conc()).
        self.freelog = False
        self.inp = case["input"]
        el = case["electrodes"]
        zrel = self.ax[2].x / sc["l_m"]
        self.az = 1.0 + (el["a_l"] - 1.0) * zrel if el["kind"] == "linear" else np.ones(nz)
        self.da = PETSc.DMDA().create(dim=3, dof=2, sizes=(nz, ny, nx), stencil_width=1,
                                      stencil_type=PETSc.DMDA.StencilType.STAR, comm=COMM)
        # Owned and ghosted boxes in (x, y, z) order (the DMDA's is z, y, x).
        (zs, ze), (ys, ye), (xs, xe) = self.da.getRanges()
        (gzs, gze), (gys, gye), (gxs, gxe) = self.da.getGhostRanges()
        self.g0 = (gxs, gys, gzs)
        self.gshape = (gxe - gxs, gye - gys, gze - gzs)
        self.own = (slice(xs - gxs, xe - gxs), slice(ys - gys, ye - gys), slice(zs - gzs, ze - gzs))
        self.orng = ((xs, xe), (ys, ye), (zs, ze))
        # Geometry on the ghost box: dual lengths per node, widths per face.
        gl = [(gxs, gxe), (gys, gye), (gzs, gze)]
        self.gv = [self.ax[k].v[lo:hi] for k, (lo, hi) in enumerate(gl)]
        self.gd = [self.ax[k].d[lo:hi - 1] for k, (lo, hi) in enumerate(gl)]
        vx = self.gv[0][:, None, None]
        # Lateral weights A_f/(V^y V^z) of the y and z faces: V^x/V^y, V^x/V^z.
        self.wt = [np.ones(self.gshape),
                   vx / self.gv[1][None, :, None] * np.ones(self.gshape),
                   vx / self.gv[2][None, None, :] * np.ones(self.gshape)]
        self.vx = vx * np.ones(self.gshape)
        gi = np.arange(2 * np.prod(self.gshape), dtype=PETSc.IntType)
        self.gidx = self.da.getLGMap().apply(gi).reshape(self.gshape + (2,))
        ix = np.arange(gxs, gxe)[:, None, None] * np.ones(self.gshape, dtype=int)
        self.elec = (ix == 0) | (ix == nx - 1)
        self.sign = np.where(ix == nx - 1, 1.0, -1.0)
        self.azg = (np.ones(self.gshape) * self.az[gzs:gze][None, None, :])
        self.loc = self.da.createLocalVec()
        self.init_mode = False
        self.pattern = None

    # -- input ---------------------------------------------------------------
    def volts(self, t):
        i = self.inp
        if i["kind"] == "constant":
            return i["value"]
        if i["kind"] == "sine":
            return i["amplitude"] * np.sin(2 * np.pi * i["frequency"] * t + i["phase"])
        raise ValueError(f"input.kind {i['kind']}: allowed constant, sine")

    def phi_e(self, t):
        """Electrode data ±v/2·A(z) on the ghost box (used on the electrode planes)."""
        v = self.volts(t) / self.sc["thermal_voltage_v"]
        return self.sign * 0.5 * v * self.azg

    # -- fields --------------------------------------------------------------
    def local(self, X):
        """(c, ϕ) on the ghost box, shape (gx, gy, gz) each."""
        self.da.globalToLocal(X, self.loc)
        u = self.loc.getArray(readonly=True).reshape(self.gshape + (2,))
        return u[..., 0].copy(), u[..., 1].copy()

    def conc(self, u):
        """c, ln(1 − νc) and dc/du of the first unknown u on the ghost box.

        Unknown c (freelog False): the steric term is evaluated at νc ≤ 1 −
        1e-15 (BDF's predictor can start Newton outside the lattice; the
        monitor checks every accepted step). Unknown y = −ln(1 − νc)/ν
        (freelog True): ln(1 − νc) = −νy, c = (1 − e^{−νy})/ν, dc/dy =
        e^{−νy} = 1 − νc, with no cancellation however close c is to 1/ν (at
        3 V, 1 − νc ~ 1e-11 at the electrode, which c itself resolves to only
        ~1e-5 relative), every y is a state inside the lattice (c < 1/ν),
        and y = c + O(νc²): the dilute unknown where the cation is depleted.
        In y the Bikerman equilibrium ln c + νy + ϕ = const is linear at
        saturation (c ≈ 1/ν) and the dilute one (ln y + ϕ) at depletion, so
        Newton needs no bounds at either end.
        """
        if self.freelog:
            if not self.nu:
                return u, np.zeros_like(u), np.ones_like(u)
            lnf = -self.nu * u
            return -np.expm1(lnf) / self.nu, lnf, np.exp(lnf)
        if self.nu:
            cap = (1.0 - 1e-15) / self.nu
            return u, np.log1p(-self.nu * np.minimum(u, cap)), np.ones_like(u)
        return u, np.zeros_like(u), np.ones_like(u)

    def faces(self, u, phi, k):
        """Per face along axis k (lower node p, upper q): F, ∂F/∂u_p, ∂F/∂u_q, g = ∂F/∂ϕ_q."""
        lo = [slice(None)] * 3
        hi = [slice(None)] * 3
        lo[k], hi[k] = slice(0, -1), slice(1, None)
        lo, hi = tuple(lo), tuple(hi)
        shp = [1, 1, 1]
        shp[k] = -1
        d = self.gd[k].reshape(shp)
        c, lnf, _ = self.conc(u)
        cp, cq = c[lo], c[hi]
        s = phi[hi] - phi[lo] - lnf[hi] + lnf[lo]  # ψ_q − ψ_p
        bp, bm = bern(s), bern(-s)
        f = -(bm * cq - bp * cp) / d
        g = (dbern(-s) * cq + dbern(s) * cp) / d
        if self.freelog:
            # Chain rule through c(y) (dc/dy = 1 − νc = e^{−νy}) and ln(1 − νc) = −νy:
            # ∂F/∂y_p = B(δ)(1 − νc_p)/Δ − νg, ∂F/∂y_q = −B(−δ)(1 − νc_q)/Δ + νg.
            fp, fq = np.exp(lnf[lo]), np.exp(lnf[hi])
            return f, bp * fp / d - self.nu * g, -bm * fq / d + self.nu * g, g
        dcp, dcq = bp / d, -bm / d
        if self.nu:
            cap = (1.0 - 1e-15) / self.nu
            lp, lq = np.minimum(cp, cap), np.minimum(cq, cap)
            dcp = dcp - g * np.where(cp < cap, self.nu / (1.0 - self.nu * lp), 0.0)
            dcq = dcq + g * np.where(cq < cap, self.nu / (1.0 - self.nu * lq), 0.0)
        return f, dcp, dcq, g

    def padded(self, f, k):
        """Face array along k padded with zero flux past both ends: [in, out] of each node."""
        pad = [(0, 0)] * 3
        pad[k] = (1, 1)
        fp = np.pad(f, pad)
        lo = [slice(None)] * 3
        hi = [slice(None)] * 3
        lo[k], hi[k] = slice(0, -1), slice(1, None)
        return fp[tuple(lo)], fp[tuple(hi)]

    def rows(self, t, u, phi, cdot):
        """The residual rows on the ghost box (valid on the owned nodes); cdot = ∂c/∂t."""
        c = self.conc(u)[0]
        div = np.zeros(self.gshape)
        lap = np.zeros(self.gshape)
        for k in range(3):
            f = self.faces(u, phi, k)[0]
            fin, fout = self.padded(f, k)
            div += self.wt[k] * (fout - fin)
            shp = [1, 1, 1]
            shp[k] = -1
            gphi = np.diff(phi, axis=k) / self.gd[k].reshape(shp)  # (ϕ_q − ϕ_p)/Δ
            gin, gout = self.padded(gphi, k)
            lap += self.wt[k] * (gin - gout)  # Σ (ϕ_p − ϕ_nb)/Δ
        pois = lap - self.vx * (c - 1.0)
        rc = self.vx * cdot / self.K + div
        if self.init_mode:
            rc = c - 1.0
        rp = np.where(self.elec, phi - self.phi_e(t) + (self.delta or 0.0) * pois, pois)
        return rc, rp

    def u_at(self, c):
        """The first unknown at concentration c (a number)."""
        if not (self.freelog and self.nu):
            return c
        return -np.log1p(-self.nu * c) / self.nu

    def ifunction(self, ts, t, X, Xdot, F):
        assert not self.freelog, "TS needs the unknown c (the y unknown is stepped by run_level_bdf2)"
        cd = self.da.getVecArray(Xdot)
        cdot = np.zeros(self.gshape)
        cdot[self.own] = np.asarray(cd[:, :, :, 0]).transpose(2, 1, 0)
        self.residual(t, X, cdot, F)

    def residual(self, t, X, cdot, F):
        """F(X) with the given ∂c/∂t (ghost-box array, owned part used)."""
        u, phi = self.local(X)
        rc, rp = self.rows(t, u, phi, cdot)
        out = self.da.getVecArray(F)
        out[:, :, :, 0] = rc[self.own].transpose(2, 1, 0)
        out[:, :, :, 1] = rp[self.own].transpose(2, 1, 0)

    # -- Jacobian ------------------------------------------------------------
    def entries(self, t, u, phi, shift):
        """(row, col, value) of shift·∂F/∂u̇ + ∂F/∂u for the owned rows, fixed order."""
        rows, cols, vals = [], [], []
        o = self.own
        ic, ip = self.gidx[..., 0], self.gidx[..., 1]
        elec = self.elec[o]
        dlt = self.delta or 0.0

        def add(r, cl, v, mask=None):
            r, cl, v = r[o], cl[o], np.broadcast_to(v, self.gshape)[o]
            if mask is not None:
                r, cl, v = r[mask], cl[mask], v[mask]
            rows.append(r.ravel())
            cols.append(cl.ravel())
            vals.append(v.ravel())

        # Mass (c-rows) and Poisson −V^x (ϕ-rows, scaled by δ on the electrodes),
        # times dc/du on the first unknown's column.
        dcdu = self.conc(u)[2]
        mass = shift * self.vx / self.K * dcdu
        if self.init_mode:
            mass = dcdu
        add(ic, ic, mass)
        pw = np.where(self.elec, dlt, 1.0)
        add(ip, ic, -self.vx * pw * dcdu)
        add(ip, ip, np.where(self.elec, 1.0, 0.0))
        for k in range(3):
            f, dcp, dcq, g = self.faces(u, phi, k)
            shp = [1, 1, 1]
            shp[k] = -1
            lap = 1.0 / self.gd[k].reshape(shp) * np.ones(f.shape)
            # Per node: the face to the upper neighbour (node = p, out) and the
            # face to the lower neighbour (node = q, in). Padding marks absent faces.
            for side in ("up", "down"):
                pad = [(0, 0)] * 3
                pad[k] = (0, 1) if side == "up" else (1, 0)
                has = np.pad(np.ones(f.shape, bool), pad)
                P = lambda a: np.pad(a, pad)  # noqa: E731
                nb = np.roll(np.arange(self.gshape[k]), -1 if side == "up" else 1)
                take = lambda a: np.take(a, nb, axis=k)  # noqa: E731
                w = self.wt[k]
                sg = 1.0 if side == "up" else -1.0
                # For "up" the node is p and the neighbour q; for "down" the node is q.
                d_self = P(dcp) if side == "up" else P(dcq)
                d_nb = P(dcq) if side == "up" else P(dcp)
                g_self = -P(g) if side == "up" else P(g)
                g_nb = P(g) if side == "up" else -P(g)
                m = has[o]
                # Kept (as zeros) in the initial solve: one sparsity pattern.
                sf = 0.0 if self.init_mode else sg
                add(ic, ic, sf * w * d_self, m)
                add(ic, take(ic), sf * w * d_nb, m)
                add(ic, ip, sf * w * g_self, m)
                add(ic, take(ip), sf * w * g_nb, m)
                L = P(lap) * w * pw
                add(ip, ip, L, m)
                add(ip, take(ip), -L, m)
        return np.concatenate(rows), np.concatenate(cols), np.concatenate(vals)

    def csr(self, t, c, phi, shift):
        r, cl, v = self.entries(t, c, phi, shift)
        rstart = self.rstart
        if self.pattern is None:
            key = (r - rstart).astype(np.int64) * self.N + cl.astype(np.int64)
            uniq, inv = np.unique(key, return_inverse=True)
            lr = (uniq // self.N).astype(PETSc.IntType)
            indptr = np.searchsorted(lr, np.arange(self.nloc + 1)).astype(PETSc.IntType)
            self.pattern = (indptr, (uniq % self.N).astype(PETSc.IntType), inv, len(uniq))
        indptr, idx, inv, nnz = self.pattern
        data = np.bincount(inv, weights=v, minlength=nnz)
        return indptr, idx, data

    def ijacobian(self, ts, t, X, Xdot, shift, J, P):
        u, phi = self.local(X)
        indptr, idx, data = self.csr(t, u, phi, shift)
        P.zeroEntries()
        P.setValuesCSR(indptr, idx, data)
        P.assemble()
        if J != P:
            J.assemble()

    def matrix(self):
        X = self.da.createGlobalVec()
        self.N = X.getSize()
        self.nloc = X.getLocalSize()
        self.rstart = X.getOwnershipRange()[0]
        X.set(0.0)
        u, phi = self.local(X)
        u[:] = self.u_at(1.0)
        indptr, idx, data = self.csr(0.0, u, phi, 1.0)
        A = PETSc.Mat().createAIJ(size=((self.nloc, self.N), (self.nloc, self.N)),
                                  csr=(indptr, idx, data), comm=COMM)
        A.setOption(PETSc.Mat.Option.NEW_NONZERO_ALLOCATION_ERR, True)
        return A

    # -- outputs -------------------------------------------------------------
    def charge(self, X):
        """Electrode charge on x = +h [C]."""
        u, phi = self.local(X)
        c = self.conc(u)[0]
        nx = self.shape[0]
        sc = self.sc
        (xs, xe), (ys, ye), (zs, ze) = self.orng
        s = 0.0
        if xe == nx:
            gi = nx - 1 - self.g0[0]
            oy, oz = self.own[1], self.own[2]
            qt = (phi[gi, oy, oz] - phi[gi - 1, oy, oz]) / self.ax[0].d[-1] \
                - self.ax[0].v[-1] * (c[gi, oy, oz] - 1.0)
            wyz = self.ax[1].v[ys:ye][:, None] * self.ax[2].v[zs:ze][None, :]
            s = float(np.sum(wyz * qt))
        return MCOMM.allreduce(s) * sc["q0_c_m2"] / sc["a_per_m"] ** 2

    def outputs(self, X, probes):
        """Moment per α0 [C], min c, and (c, ϕ) at the probe nodes."""
        u, phi = self.local(X)
        c = self.conc(u)[0]
        o = self.own
        (xs, xe), (ys, ye), (zs, ze) = self.orng
        wx = (self.ax[0].w * self.ax[0].x)[xs:xe][:, None, None]
        wy = self.ax[1].w[ys:ye][None, :, None]
        wz = self.ax[2].w[zs:ze][None, None, :]
        m = float(np.sum(wx * wy * wz * (c[o] - 1.0)))
        mom = MCOMM.allreduce(m) * self.sc["rho0_c_m3"] / self.sc["l_m"]
        cmin = MCOMM.allreduce(float(np.min(c[o])), op=MPI.MIN)
        pv = np.zeros((len(probes), 2))
        for n, (i, j, k) in enumerate(probes):
            if xs <= i < xe and ys <= j < ye and zs <= k < ze:
                g = (i - self.g0[0], j - self.g0[1], k - self.g0[2])
                pv[n] = (c[g], phi[g])
        pv = MCOMM.allreduce(pv)
        return mom, cmin, [{"ijk": list(p), "c": float(a), "phi": float(b)}
                           for p, (a, b) in zip(probes, pv)]


def initial(prob, A):
    """c = 1, ϕ from Poisson with the electrode data at t = 0 (one Newton step, linear)."""
    X = prob.da.createGlobalVec()
    arr = prob.da.getVecArray(X)
    arr[:, :, :, 0] = prob.u_at(1.0)
    arr[:, :, :, 1] = 0.0
    prob.init_mode = True
    snes = PETSc.SNES().create(comm=COMM)
    F = X.duplicate()
    Z = X.duplicate()
    Z.set(0.0)

    def fn(snes, X, F):
        prob.residual(0.0, X, np.zeros(prob.gshape), F)

    def jac(snes, X, J, P):
        prob.ijacobian(None, 0.0, X, Z, 0.0, J, P)

    snes.setFunction(fn, F)
    snes.setJacobian(jac, A)
    snes.setType("newtonls")
    snes.setTolerances(rtol=1e-14, atol=1e-13, max_it=5)
    ksp = snes.getKSP()
    ksp.setType("preonly")
    ksp.getPC().setType("lu")
    ksp.getPC().setFactorSolverType("mumps")
    snes.setOptionsPrefix("init_")
    snes.setFromOptions()
    snes.solve(None, X)
    prob.init_mode = False
    snes.destroy()
    return X


def load():
    with open("/proc/loadavg") as f:
        return " ".join(f.read().split()[:3])


def run_level(prob, A, dts, probes, max_steps):
    """One step sequence through TS BDF2 from t = 0."""
    X = initial(prob, A)
    ts = PETSc.TS().create(comm=COMM)
    ts.setType(PETSc.TS.Type.BDF)
    ts.setProblemType(PETSc.TS.ProblemType.NONLINEAR)
    F = X.duplicate()
    ts.setIFunction(prob.ifunction, F)
    ts.setIJacobian(prob.ijacobian, A)
    ts.setTime(0.0)
    ts.setTimeStep(dts[0])
    ts.setMaxSteps(len(dts))
    ts.setMaxTime(1e300)
    ts.setExactFinalTime(PETSc.TS.ExactFinalTime.MATCHSTEP)
    snes = ts.getSNES()
    snes.setType("newtonls")
    snes.setTolerances(rtol=1e-12, atol=1e-10, max_it=50)
    ksp = snes.getKSP()
    ksp.setType("preonly")
    ksp.getPC().setType("lu")
    ksp.getPC().setFactorSolverType("mumps")
    for key, val in (("ts_bdf_order", 2), ("ts_adapt_type", "none"), ("snes_linesearch_type", "bt")):
        if not PETSc.Options().hasName(key):
            PETSc.Options().setValue(key, val)
    ts.setFromOptions()
    nsteps = len(dts) if max_steps is None else min(max_steps, len(dts))
    ts.setMaxSteps(nsteps)
    t, qs, vs = [], [], []

    def prestep(ts):
        # The exported step sequence, one step at a time (BDF2 is variable-step).
        ts.setTimeStep(dts[ts.getStepNumber()])

    def monitor(ts, step, time_, X):
        if prob.nu:
            cmax = X.getArray(readonly=True)[0::2].max(initial=0.0)
            if MCOMM.allreduce(cmax, op=MPI.MAX) * prob.nu >= 1.0:
                raise RuntimeError(f"step {step}: nu*c >= 1 (outside the steric lattice)")
        t.append(time_)
        qs.append(prob.charge(X))
        vs.append(prob.volts(time_))

    ts.setPreStep(prestep)
    if prob.nu:
        # With a steric limit Newton starts from the last state, not from BDF's
        # extrapolated history (which can leave the lattice, νc ≥ 1).
        def guess(snes, x):
            ts.getSolution().copy(x)

        snes.setInitialGuess(guess)
        # Newton with the bounds 0 ≤ c ≤ (1 − 1e-15)/ν (reduced-space VI Newton):
        # inactive at every solution, they keep the iterates inside the lattice.
        lo, hi = X.duplicate(), X.duplicate()
        la, ha = prob.da.getVecArray(lo), prob.da.getVecArray(hi)
        la[:, :, :, 0], la[:, :, :, 1] = 0.0, PETSc.NINFINITY
        ha[:, :, :, 0], ha[:, :, :, 1] = (1.0 - 1e-15) / prob.nu, PETSc.INFINITY
        snes.setType("vinewtonrsls")
        snes.setVariableBounds(lo, hi)
    ts.setMonitor(monitor)
    COMM.barrier()
    t0 = time.perf_counter()
    load_start = load()
    ts.solve(X)
    if ts.getConvergedReason() < 0 or ts.getStepNumber() != nsteps:
        raise RuntimeError(f"TS stopped at step {ts.getStepNumber()}: reason {ts.getConvergedReason()}")
    newton = ts.getSNESIterations()
    linear = ts.getKSPIterations()
    COMM.barrier()
    wall = time.perf_counter() - t0
    mom, cmin, pr = prob.outputs(X, probes)
    rss = MCOMM.allreduce(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024.0)
    ts.destroy()
    return {
        "steps": nsteps, "dt_s": dts[0], "t_s": t, "voltage_v": vs, "q_upper_c": qs,
        "moment_per_alpha0_c": mom, "c_min": cmin, "probes": pr, "wall_s": wall,
        "load": f"start {load_start} / end {load()}", "newton_iterations": newton,
        "krylov_iterations": linear, "peak_rss_bytes_sum": rss,
    }


def run_level_bdf2(prob, A, dts, probes, max_steps):
    """One step sequence through variable-step BDF2 written here (for the y unknown).

    TS BDF differentiates its state; with the unknown y = −ln(1 − νc)/ν that
    would be ∂c/∂t ≈ c′(y)·BDF(y), which does not conserve the cation total,
    and the steady state depends on that total. Here BDF2 is applied to c
    itself, as TS BDF applies it to the unknown c (conservative: the fluxes
    telescope): ∂c/∂t at t_{n+1} is the derivative of the quadratic through
    (t_{n−1}, c_{n−1}), (t_n, c_n), (t_{n+1}, c(y_{n+1})), with h = t_{n+1} −
    t_n, h₁ = t_n − t_{n−1}:

        ċ = (1/h + 1/(h + h₁)) c_{n+1} − (h + h₁)/(h h₁) c_n + h/(h₁(h + h₁)) c_{n−1},

    and backward Euler on the first step (TS BDF's start). Every step is one
    SNES solve from the last state: newtonls with full steps (`basic`),
    atol 1e-13, MUMPS LU; command-line SNES options apply as in the TS runs.
    """
    X = initial(prob, A)
    F = X.duplicate()
    o = prob.own
    nsteps = len(dts) if max_steps is None else min(max_steps, len(dts))
    owned_c = lambda X: prob.conc(prob.local(X)[0])[0][o].copy()  # noqa: E731
    hist = [owned_c(X)]  # c_n, c_{n−1}
    step = {"t": 0.0, "a": (0.0, 0.0, 0.0)}

    def fn(snes, X, F):
        a0, a1, a2 = step["a"]
        cdot = np.zeros(prob.gshape)
        cdot[o] = a0 * prob.conc(prob.local(X)[0])[0][o] + a1 * hist[0]
        if len(hist) > 1:
            cdot[o] += a2 * hist[1]
        prob.residual(step["t"], X, cdot, F)

    def jac(snes, X, J, P):
        prob.ijacobian(None, step["t"], X, None, step["a"][0], J, P)

    snes = PETSc.SNES().create(comm=COMM)
    snes.setFunction(fn, F)
    snes.setJacobian(jac, A)
    snes.setType("newtonls")
    # atol 1e-13, not the TS runs' 1e-10: once dt ≫ the charging time the
    # mass term no longer weights the c-rows, and a state still drifting
    # toward the steady one by ~1e-9 relative already has rows below 1e-10
    # (measured on steady_3v_layer: q moved by 7.7e-10 from atol 1e-10 to
    # 1e-13, the late steps taking 0 Newton iterations).
    snes.setTolerances(rtol=1e-12, atol=1e-13, max_it=50)
    ksp = snes.getKSP()
    ksp.setType("preonly")
    ksp.getPC().setType("lu")
    ksp.getPC().setFactorSolverType("mumps")
    # Full Newton steps: with the y unknown every iterate is a state inside
    # the lattice, and bt's merit function ‖F‖ (rows of very different
    # scales) rejects the full step near saturation (λ = 0.1 for tens of
    # iterations, then DIVERGED_LINE_SEARCH at step 26 of steady_3v_layer).
    if not PETSc.Options().hasName("snes_linesearch_type"):
        PETSc.Options().setValue("snes_linesearch_type", "basic")
    snes.setFromOptions()
    t, qs, vs = [0.0], [prob.charge(X)], [prob.volts(0.0)]
    newton = linear = 0
    h1 = None
    COMM.barrier()
    t0 = time.perf_counter()
    load_start = load()
    for n in range(nsteps):
        h = dts[n]
        if h1 is None:
            step["a"] = (1.0 / h, -1.0 / h, 0.0)
        else:
            step["a"] = (1.0 / h + 1.0 / (h + h1), -(h + h1) / (h * h1), h / (h1 * (h + h1)))
        step["t"] = t[-1] + h
        snes.solve(None, X)
        reason = snes.getConvergedReason()
        if reason <= 0:
            raise RuntimeError(f"step {n + 1} (t = {step['t']:.4e} s): SNES reason {reason}")
        newton += snes.getIterationNumber()
        linear += snes.getLinearSolveIterations()
        hist = [owned_c(X), hist[0]]
        h1 = h
        t.append(step["t"])
        qs.append(prob.charge(X))
        vs.append(prob.volts(step["t"]))
    COMM.barrier()
    wall = time.perf_counter() - t0
    mom, cmin, pr = prob.outputs(X, probes)
    rss = MCOMM.allreduce(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024.0)
    snes.destroy()
    return {
        "steps": nsteps, "dt_s": dts[0], "t_s": t, "voltage_v": vs, "q_upper_c": qs,
        "moment_per_alpha0_c": mom, "c_min": cmin, "probes": pr, "wall_s": wall,
        "load": f"start {load_start} / end {load()}", "newton_iterations": newton,
        "krylov_iterations": linear, "peak_rss_bytes_sum": rss,
    }


def main():
    case = json.load(open(OPTS.case))
    prob = Problem(case)
    unknown = OPTS.unknown or ("y" if prob.nu else "c")
    stepper = OPTS.stepper or ("bdf2" if unknown == "y" else "ts")
    if unknown == "y" and stepper == "ts":
        raise SystemExit("--unknown y needs --stepper bdf2 (TS BDF would not conserve the cation total)")
    prob.freelog = unknown == "y"
    A = prob.matrix()
    levels = case["levels"]
    pick = range(len(levels)) if OPTS.levels is None else [int(x) for x in OPTS.levels.split(",")]
    out = []
    for lv in pick:
        run = run_level_bdf2 if stepper == "bdf2" else run_level
        r = run(prob, A, levels[lv]["dts_s"], [tuple(p) for p in case["probes"]], OPTS.max_steps)
        r["level"] = lv
        log(f"{case['case']} level {lv}: {r['steps']} steps, {r['wall_s']:.2f} s, "
            f"q {r['q_upper_c'][-1]:.6e}, newton {r['newton_iterations']}, np {COMM.size}")
        out.append(r)
    nx, ny, nz = prob.shape
    doc = {
        "solver": "PETSc " + ".".join(map(str, PETSc.Sys.getVersion()))
        + (" TS BDF2" if stepper == "ts" else " variable-step BDF2 on c (this script), unknowns "
           + ("y = -ln(1 - nu c)/nu" if unknown == "y" else "c") + " and phi,")
        + f" SNES newtonls + {PETSc.Options().getString('snes_linesearch_type', 'bt')} line search,"
        + " analytic Jacobian, KSP preonly + LU (MUMPS)",
        "unknown": unknown, "stepper": stepper,
        "np": COMM.size, "shape": [nx, ny, nz], "unknowns": 2 * nx * ny * nz, "levels": out,
    }
    if COMM.rank == 0:
        with open(OPTS.json, "w") as f:
            json.dump(doc, f, indent=1)


# -- report ------------------------------------------------------------------

def _load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except FileNotFoundError:
        return None


def _trajectory_study(rust, pets):
    """dt study of the charge trajectory q₊(t) on both sides.

    Level l has 8·2^l steps; every measure is taken at the coarsest level's
    times, relative to max|q|. Per side: e_l = max|q_{l+1} − q_l| (the
    observed order log2(e_l/e_{l+1})), the finest level's error estimate
    e_L/(2^p − 1) with p = 2 (Richardson), and the Richardson limit
    Q = q_L + (q_L − q_{L−1})/3. Across: the difference of the two at each
    level and of the two limits.
    """
    def coarse(levels):
        n0 = levels[0]["steps"]
        return [np.asarray(lv["q_upper_c"])[:: lv["steps"] // n0] for lv in levels]

    qr, qp = coarse(rust["levels"]), coarse(pets["levels"])
    scale = max(np.max(np.abs(q)) for q in qr)
    out = {}
    for name, q in (("ipmc3d", qr), ("petsc", qp)):
        e = [float(np.max(np.abs(q[i + 1] - q[i])) / scale) for i in range(len(q) - 1)]
        orders = [float(np.log2(e[i] / e[i + 1])) for i in range(len(e) - 1)]
        lim = q[-1] + (q[-1] - q[-2]) / 3.0
        out[name] = {"successive_diff_rel": e, "observed_orders": orders,
                     "finest_error_estimate_rel": e[-1] / 3.0, "limit": lim}
    diff = [float(np.max(np.abs(a - b)) / scale) for a, b in zip(qr, qp)]
    lim_diff = float(np.max(np.abs(out["ipmc3d"]["limit"] - out["petsc"]["limit"])) / scale)
    for v in out.values():
        v.pop("limit")
    return out, diff, lim_diff


def _moment_study(rust, pets):
    """The same dt study for the final-time moment (scalar)."""
    res = {}
    vals = {}
    for name, d in (("ipmc3d", rust), ("petsc", pets)):
        m = np.array([lv["moment_per_alpha0_c"] for lv in d["levels"]])
        e = np.abs(np.diff(m)) / abs(m[-1])
        vals[name] = m
        res[name] = {"values_c": m.tolist(), "successive_diff_rel": e.tolist(),
                     "observed_orders": np.log2(e[:-1] / e[1:]).tolist(),
                     "finest_error_estimate_rel": float(e[-1] / 3.0),
                     "limit_c": float(m[-1] + (m[-1] - m[-2]) / 3.0)}
    d = np.abs(vals["ipmc3d"] - vals["petsc"]) / abs(vals["ipmc3d"][-1])
    lim = abs(res["ipmc3d"]["limit_c"] - res["petsc"]["limit_c"]) / abs(res["ipmc3d"]["limit_c"])
    return res, d.tolist(), float(lim)


def _probe_diff(a, b):
    """Max relative difference of c and of ϕ over the probe nodes (final time)."""
    pa, pb = a["probes"], b["probes"]
    dc = max(abs(x["c"] - y["c"]) / max(abs(y["c"]), 1e-300) for x, y in zip(pa, pb))
    sp = max(abs(y["phi"]) for y in pb)
    dp = max(abs(x["phi"] - y["phi"]) for x, y in zip(pa, pb)) / sp
    return dc, dp


# Peak RSS of /usr/bin/python3 after importing numpy, petsc4py (initialised)
# and mpi4py, measured on this machine: the per-rank floor of every run.
BASELINE_MIB = 71.3


def _load_range(*runs):
    """'lo–hi' of the 1-minute load averages at the start and end of the runs."""
    v = []
    for r in runs:
        for lv in r["levels"]:
            for part in lv["load"].split("/"):
                v.append(float(part.split()[1]))  # "start L1 L5 L15" / "end L1 L5 L15"
    return f"{min(v):.1f}-{max(v):.1f} (1-min load average, 2 cores)"


def _fit(n, y):
    """Least-squares power law y = C·n^α (log-log)."""
    a, b = np.polyfit(np.log(n), np.log(y), 1)
    return float(np.exp(b)), float(a)


TRAJECTORY_CASES = {
    "gap_sine": "128x4x16 tanh (2 nm first cell), 2.3 V 0.16 Hz sine, linear A(z), t in [0, 0.78125 s] "
                "(V(t_end) = 1.63 V); ipmc3d TR-BDF2 vs PETSc BDF2, steps 8·2^l",
    "gap_sine_layer": "gap_sine with Stern delta = 1 and Bikerman nu = 0.25; ipmc3d TR-BDF2 vs the "
                      "script's BDF2 on c with the unknown y = -ln(1 - nu c)/nu, steps 8·2^l",
}
PETSC_DESC = ("PETSc 3.18 (Debian), analytic Jacobian, LU (MUMPS); dilute and Stern: TS BDF2, SNES newtonls + bt, "
              "unknowns (c, phi); steric: the script's variable-step BDF2 on c, SNES newtonls with full steps, "
              "unknowns (y = -ln(1 - nu c)/nu, phi)")
STEADY_CASES = ("steady_3v", "steady_3v_stern", "steady_3v_steric", "steady_3v_layer")


def _trajectory_case(d, name):
    """Rows and detail of one sine case (dt study against each other), or None."""
    import os
    gs = _load(os.path.join(d, name, "case.json"))
    rust = _load(os.path.join(d, name, "ipmc3d.json"))
    p1 = _load(os.path.join(d, name, "petsc_np1.json"))
    p2 = _load(os.path.join(d, name, "petsc_np2.json"))
    if not (gs and rust and p1):
        return None
    tot = lambda r: float(sum(lv["wall_s"] for lv in r["levels"]))  # noqa: E731
    # A further dt level run separately into d/l3 (run.sh): appended to both sides.
    er = _load(os.path.join(d, "l3", name, "ipmc3d.json"))
    ep = _load(os.path.join(d, "l3", name, "petsc_np1.json"))
    if er and ep:
        rust["levels"] += er["levels"]
        p1["levels"] += ep["levels"]
    n = min(len(rust["levels"]), len(p1["levels"]))
    rust["levels"], p1["levels"] = rust["levels"][:n], p1["levels"][:n]
    load = _load_range(rust, p1)
    traj, diff, lim = _trajectory_study(rust, p1)
    mom, mdiff, mlim = _moment_study(rust, p1)
    within = diff[-1] <= traj["ipmc3d"]["finest_error_estimate_rel"] + traj["petsc"]["finest_error_estimate_rel"]
    mwithin = mdiff[-1] <= mom["ipmc3d"]["finest_error_estimate_rel"] + mom["petsc"]["finest_error_estimate_rel"]
    dc, dp = _probe_diff(p1["levels"][-1], rust["levels"][-1])
    detail = {
        "what": TRAJECTORY_CASES[name],
        "steps": [lv["steps"] for lv in rust["levels"]],
        "charge": {"sides": traj, "diff_rel_per_level": diff, "limit_diff_rel": lim,
                   "within_time_error": bool(within)},
        "moment": {"sides": mom, "diff_rel_per_level": mdiff, "limit_diff_rel": mlim,
                   "within_time_error": bool(mwithin)},
        "probes_finest": {"c_max_rel": dc, "phi_max_rel": dp},
        "ipmc3d_wall_s": [lv["wall_s"] for lv in rust["levels"]],
        "petsc_np1_wall_s": [lv["wall_s"] for lv in p1["levels"]],
        "load": {"ipmc3d": [lv["load"] for lv in rust["levels"]],
                 "petsc": [lv["load"] for lv in p1["levels"]]},
        "newton": {"ipmc3d": [lv["newton_iterations"] for lv in rust["levels"]],
                   "petsc": [lv["newton_iterations"] for lv in p1["levels"]]},
    }
    row = lambda what, v: {"case": f"{name} {what}", "agrees_to": v, "ipmc3d_s": tot(rust),  # noqa: E731
                           "petsc_s": tot(p1), "np": 1, "load": load}
    cases = [row("charge trajectory, finest dt (max rel over t)", diff[-1]),
             row("charge trajectory, Richardson limits (p = 2)", lim),
             row("moment M/alpha0 at t_end, finest dt", mdiff[-1]),
             row("moment M/alpha0 at t_end, Richardson limits", mlim)]
    if p2:
        n = len(p2["levels"])
        d12 = max(float(np.max(np.abs(np.asarray(a["q_upper_c"]) - np.asarray(b["q_upper_c"])))
                        / np.max(np.abs(b["q_upper_c"])))
                  for a, b in zip(p2["levels"], p1["levels"][:n]))
        t1 = sum(lv["wall_s"] for lv in p1["levels"][:n])
        t2 = sum(lv["wall_s"] for lv in p2["levels"])
        detail["np2_vs_np1"] = {"levels": n, "charge_max_rel": d12,
                                "wall_np1_s": t1, "wall_np2_s": t2,
                                "parallel_efficiency": t1 / (2 * t2),
                                "load_np2": [lv["load"] for lv in p2["levels"]]}
        cases.append({"case": f"{name} charge trajectory, PETSc np 2 vs np 1",
                      "agrees_to": d12, "ipmc3d_s": None, "petsc_s": t2, "np": 2,
                      "load": _load_range(p2)})
    return cases, detail


def _steady_case(d, name):
    """Rows and detail of one steady 3 V case (final state, both vs the 1D equilibrium), or None."""
    import os
    c = _load(os.path.join(d, name, "case.json"))
    r = _load(os.path.join(d, name, "ipmc3d.json"))
    pp = _load(os.path.join(d, name, "petsc_np1.json"))
    p2 = _load(os.path.join(d, name, "petsc_np2.json"))
    if not (c and r):
        return None
    load = _load_range(*(x for x in (r, pp) if x))
    cases = []
    area = c["scales"]["w_m"] * c["scales"]["l_m"]
    ref = c["reference"]["q_per_area_c_m2"]
    qr = r["levels"][0]["q_upper_c"][-1] / area
    ent = {"reference_q_per_area": ref, "ipmc3d_q_per_area": qr,
           "ipmc3d_vs_equilibrium_rel": abs(qr / ref - 1),
           "ipmc3d_last_step_change_rel": abs(r["levels"][0]["q_upper_c"][-1]
                                              / r["levels"][0]["q_upper_c"][-2] - 1),
           "ipmc3d_wall_s": r["levels"][0]["wall_s"], "load_ipmc3d": r["levels"][0]["load"]}
    if pp:
        lv = pp["levels"][0]
        qp = lv["q_upper_c"][-1] / area
        dc, dphi = _probe_diff(lv, r["levels"][0])
        ent.update({"petsc_solver": pp["solver"], "petsc_q_per_area": qp,
                    "petsc_vs_equilibrium_rel": abs(qp / ref - 1),
                    "petsc_vs_ipmc3d_rel": abs(qp / qr - 1),
                    "petsc_last_step_change_rel": abs(lv["q_upper_c"][-1] / lv["q_upper_c"][-2] - 1),
                    "moment_rel": abs(lv["moment_per_alpha0_c"]
                                      / r["levels"][0]["moment_per_alpha0_c"] - 1),
                    "probes_c_max_rel": dc, "probes_phi_max_rel": dphi,
                    "petsc_newton_iterations": lv["newton_iterations"],
                    "petsc_wall_s": lv["wall_s"], "load_petsc": lv["load"]})
        cases.append({"case": f"{name}: steady q, PETSc vs ipmc3d", "agrees_to": ent["petsc_vs_ipmc3d_rel"],
                      "ipmc3d_s": ent["ipmc3d_wall_s"], "petsc_s": ent["petsc_wall_s"], "np": 1, "load": load})
        cases.append({"case": f"{name}: steady q, PETSc vs the 1D equilibrium (the 128-cell grid's error)",
                      "agrees_to": ent["petsc_vs_equilibrium_rel"], "ipmc3d_s": None,
                      "petsc_s": ent["petsc_wall_s"], "np": 1, "load": load})
        bd = _load(os.path.join(d, name, "petsc_bdf2_np1.json"))
        if bd:
            # The same case through run_level_bdf2 (unknown c): the script's
            # BDF2 against TS BDF2, the scheme it replaces for the y unknown.
            a, b = np.asarray(bd["levels"][0]["q_upper_c"]), np.asarray(lv["q_upper_c"])
            d_bt = float(np.max(np.abs(a - b)) / np.max(np.abs(b)))
            ent["bdf2_stepper_vs_ts"] = {"charge_max_rel": d_bt, "final_rel": abs(a[-1] / b[-1] - 1),
                                         "solver": bd["solver"], "wall_s": bd["levels"][0]["wall_s"]}
            cases.append({"case": f"{name}: charge trajectory, PETSc script BDF2 vs TS BDF2", "agrees_to": d_bt,
                          "ipmc3d_s": None, "petsc_s": bd["levels"][0]["wall_s"], "np": 1,
                          "load": _load_range(bd)})
        if p2:
            a, b = np.asarray(p2["levels"][0]["q_upper_c"]), np.asarray(lv["q_upper_c"])
            d12 = float(np.max(np.abs(a - b)) / np.max(np.abs(b)))
            ent["np2_vs_np1"] = {"charge_max_rel": d12, "wall_np2_s": p2["levels"][0]["wall_s"],
                                 "load_np2": p2["levels"][0]["load"]}
            cases.append({"case": f"{name}: charge trajectory, PETSc np 2 vs np 1", "agrees_to": d12,
                          "ipmc3d_s": None, "petsc_s": p2["levels"][0]["wall_s"], "np": 2,
                          "load": _load_range(p2)})
    else:
        ent["petsc"] = "no PETSc result (pnp3d_petsc.py did not finish: see run.sh's log)"
        cases.append({"case": f"{name}: steady q, PETSc vs ipmc3d", "agrees_to": None,
                      "ipmc3d_s": ent["ipmc3d_wall_s"], "petsc_s": None, "np": 1,
                      "note": ent["petsc"], "load": load})
    cases.append({"case": f"{name}: steady q, ipmc3d vs the 1D equilibrium",
                  "agrees_to": ent["ipmc3d_vs_equilibrium_rel"], "ipmc3d_s": ent["ipmc3d_wall_s"],
                  "petsc_s": None, "np": 1, "load": load})
    return cases, ent


def report_update(d, results, names):
    """Replaces only the named cases' rows and detail in the `pnp3d` key of RESULTS.json.

    For a case re-run on its own (its files under d) when the other cases'
    files are not at hand; every other row, the detail of other cases and
    the scale model stay as they are. Rows are kept in the order of `report`.
    """
    out = _load(results) or {}
    p3 = out.setdefault("pnp3d", {"cases": [], "detail": {}})
    order = list(TRAJECTORY_CASES) + list(STEADY_CASES)
    for name in names:
        if name not in order:
            raise SystemExit(f"report-update: case {name}: allowed {', '.join(order)}")
        got = (_trajectory_case if name in TRAJECTORY_CASES else _steady_case)(d, name)
        if got is None:
            raise SystemExit(f"report-update: {d}/{name} lacks case.json, ipmc3d.json or petsc_np1.json")
        rows, det = got
        first = lambda c: c["case"].split()[0].rstrip(":")  # noqa: E731
        p3["cases"] = [c for c in p3["cases"] if first(c) != name]
        rank = {n: i for i, n in enumerate(order)}
        at = next((i for i, c in enumerate(p3["cases"]) if rank.get(first(c), len(order)) > rank[name]),
                  len(p3["cases"]))
        p3["cases"][at:at] = rows
        p3["detail"][name] = det
    p3["petsc"] = PETSC_DESC
    with open(results, "w") as f:
        json.dump(out, f, indent=1)
    print(json.dumps([c for c in p3["cases"] if c["case"].split()[0].rstrip(":") in names], indent=1))


def report(d, results):
    """The `pnp3d` key of results.json from the runs under `d`."""
    import os
    cases = []
    detail = {}
    for name in list(TRAJECTORY_CASES) + list(STEADY_CASES):
        got = (_trajectory_case if name in TRAJECTORY_CASES else _steady_case)(d, name)
        if got:
            cases += got[0]
            detail[name] = got[1]
    # Scale runs: wall per Newton iteration and peak memory against unknowns.
    runs = []
    for sub in sorted(os.listdir(d)):
        if sub.startswith("scale_") or sub == "gap_sine":
            for npr in (1, 2):
                r = _load(os.path.join(d, sub, f"petsc_np{npr}.json"))
                if r:
                    lv = r["levels"][0]
                    runs.append({"run": sub, "np": npr, "unknowns": r["unknowns"], "steps": lv["steps"],
                                 "newton": lv["newton_iterations"], "wall_s": lv["wall_s"],
                                 "s_per_newton": lv["wall_s"] / lv["newton_iterations"],
                                 "peak_rss_gib": lv["peak_rss_bytes_sum"] / 2 ** 30, "load": lv["load"]})
    model = {"runs": runs}
    one = [r for r in runs if r["np"] == 1]
    if len(one) >= 2:
        n = np.array([r["unknowns"] for r in one], float)
        ct, at = _fit(n, [r["s_per_newton"] for r in one])
        base = BASELINE_MIB / 1024.0
        cm, am = _fit(n, [r["peak_rss_gib"] - base for r in one])
        full = 2 * 257 * 65 * 181
        big = 2 * 513 * 129 * 361
        last = max(one, key=lambda r: r["unknowns"])
        models = {
            # The least-squares power laws of the runs.
            "fit": (lambda N: base + cm * N ** am, lambda N: ct * N ** at),
            # Nested-dissection LU of a 3D grid (fill ∝ N^(4/3), flops ∝ N²),
            # calibrated on the largest run.
            "nested_dissection": (
                lambda N: base + (last["peak_rss_gib"] - base) * (N / last["unknowns"]) ** (4 / 3),
                lambda N: last["s_per_newton"] * (N / last["unknowns"]) ** 2),
        }
        model["fit"] = {"s_per_newton": [ct, at], "peak_rss_gib_above_baseline": [cm, am],
                        "baseline_mib_per_rank": BASELINE_MIB,
                        "form": "y = C * unknowns^alpha (least squares in log-log over the np 1 runs)",
                        "nested_dissection_calibrated_on": last["run"]}
        for key, n_ in (("full_256x64x180", full), ("doubled_512x128x360", big)):
            model[key] = {"unknowns": n_}
            for name, (mem, tn) in models.items():
                m = mem(n_)
                model[key][name] = {
                    "mem_gib": m, "s_per_newton_np1": tn(n_),
                    # Memory only: the factor is split over the ranks (MUMPS),
                    # the per-rank floor is paid by every rank.
                    "ranks_at_4gib": int(np.ceil((m - base) / (4.0 - base))),
                    "machines_24gib": int(np.ceil(m / (0.75 * 24.0))),
                }
    eff = [r for r in runs if r["np"] == 2]
    for r2 in eff:
        r1 = next((r for r in runs if r["run"] == r2["run"] and r["np"] == 1), None)
        if r1:
            r2["parallel_efficiency"] = r1["s_per_newton"] / (2 * r2["s_per_newton"])
    out = _load(results) or {}
    out["pnp3d"] = {
        "grid": "128x4x16 tanh toward both electrodes, 2 nm first cell (the gap-decomposition grid); "
                "steady cases 128x3x3",
        "petsc": PETSC_DESC,
        "ipmc3d": "Pnp3d TR-BDF2, Newton-Krylov, Newton tol 1e-4",
        "cases": cases, "detail": detail, "scale_model": model,
    }
    with open(results, "w") as f:
        json.dump(out, f, indent=1)  # the layout report.py writes: other keys unchanged
    print(json.dumps({"cases": cases, "scale_model": model}, indent=1))


if __name__ == "__main__":
    if REPORT and sys.argv[1] == "report-update":
        report_update(sys.argv[2], sys.argv[3], sys.argv[4:])
    elif REPORT:
        report(sys.argv[2], sys.argv[3])
    else:
        main()
