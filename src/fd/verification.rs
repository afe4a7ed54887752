//! Verification boundary family: φ and ψ on all six faces and at t = 0 from
//! a [`Field`]; forcing s from the field. Every axis is Dirichlet for both.
//!
//! ```text
//! stage:    (1 + θK) ψ − θ d L ψ = r + θ s(t)          ψ|∂Ω = field.psi(t)
//! Poisson:  L φ = ψ                                   φ|∂Ω = field.phi(t)
//! ```
//! Boundary values enter through the lifting: with g the boundary data (zero
//! inside), the interior system gets θ d (L g) on its right-hand side.

use std::collections::HashMap;

use ndarray::{Array3, Zip};
use rayon::prelude::*;

use super::laplacian;
use super::options::SolverChoice;
use super::stepper::{tally, Problem, State};
use crate::error::Result;
use crate::field::{Field, Point};
use crate::linalg::{
    prolong_into, restrict, AxisBc, Line, LineParams, LinearSolver, Pcg, Separable, SolverDecision,
};
use crate::mesh::Grid;

const BC: [AxisBc; 3] = [AxisBc::Dirichlet; 3];

/// φ/ψ/s of `f` sampled on every node at time t.
pub(crate) fn sample(
    grid: &Grid,
    t: f64,
    f: &(dyn Fn(Point) -> Result<f64> + Sync),
) -> Result<Array3<f64>> {
    let (nx, ny, nz) = grid.shape();
    let (xs, ys, zs) = (grid.x.nodes(), grid.y.nodes(), grid.z.nodes());
    let mut a = Array3::zeros((nx, ny, nz));
    a.outer_iter_mut()
        .into_par_iter()
        .enumerate()
        .try_for_each(|(i, mut pl)| -> Result<()> {
            for j in 0..ny {
                for k in 0..nz {
                    pl[[j, k]] = f(Point::new(xs[i], ys[j], zs[k], t))?;
                }
            }
            Ok(())
        })?;
    Ok(a)
}

/// Zero inside, `f` on the six faces.
fn boundary(grid: &Grid, t: f64, f: &(dyn Fn(Point) -> Result<f64> + Sync)) -> Result<Array3<f64>> {
    let (nx, ny, nz) = grid.shape();
    let (xs, ys, zs) = (grid.x.nodes(), grid.y.nodes(), grid.z.nodes());
    let mut a = Array3::zeros((nx, ny, nz));
    for i in 0..nx {
        for j in 0..ny {
            for k in 0..nz {
                if i == 0 || j == 0 || k == 0 || i == nx - 1 || j == ny - 1 || k == nz - 1 {
                    a[[i, j, k]] = f(Point::new(xs[i], ys[j], zs[k], t))?;
                }
            }
        }
    }
    Ok(a)
}

pub(crate) fn make_solver(
    grid: &Grid,
    bc: [AxisBc; 3],
    alpha: f64,
    beta: f64,
    choice: SolverChoice,
) -> Result<Box<dyn LinearSolver>> {
    Ok(match choice {
        SolverChoice::Separable => Box::new(Separable::new(grid, bc, alpha, beta)?),
        SolverChoice::Pcg(params) => Box::new(Pcg::new(grid, bc, alpha, beta, params)?),
        SolverChoice::Line(params) => Box::new(Line::new(grid, bc, alpha, beta, params)?),
        SolverChoice::Auto => match SolverDecision::decide(grid, bc, alpha, beta)?.solver {
            "line" => Box::new(Line::new(grid, bc, alpha, beta, LineParams::default())?),
            _ => Box::new(Separable::new(grid, bc, alpha, beta)?),
        },
    })
}

pub(crate) struct Verification<'a> {
    grid: &'a Grid,
    field: &'a dyn Field,
    d: f64,
    k: f64,
    choice: SolverChoice,
    stages: HashMap<u64, Box<dyn LinearSolver>>,
    poisson: Option<Box<dyn LinearSolver>>,
    stats: (usize, usize),
}

impl<'a> Verification<'a> {
    pub fn new(grid: &'a Grid, field: &'a dyn Field, d: f64, k: f64, choice: SolverChoice) -> Self {
        Verification {
            grid,
            field,
            d,
            k,
            choice,
            stages: HashMap::new(),
            poisson: None,
            stats: (0, 0),
        }
    }
}

impl Problem for Verification<'_> {
    fn rhs(&mut self, t: f64, u: &State) -> Result<Array3<f64>> {
        let mut lu = Array3::zeros(u.psi.dim());
        laplacian::apply(self.grid, &u.psi, &mut lu);
        let s = sample(self.grid, t, &|p| self.field.forcing(p))?;
        let (d, k) = (self.d, self.k);
        Zip::from(&mut lu)
            .and(&u.psi)
            .and(&s)
            .par_for_each(|l, &ps, &s| *l = d * *l - k * ps + s);
        Ok(lu)
    }

    fn solve(&mut self, t: f64, theta: f64, r: &Array3<f64>) -> Result<State> {
        let g = boundary(self.grid, t, &|p| self.field.psi(p))?;
        let mut lg = Array3::zeros(g.dim());
        laplacian::apply(self.grid, &g, &mut lg);
        let s = sample(self.grid, t, &|p| self.field.forcing(p))?;
        let td = theta * self.d;
        Zip::from(&mut lg)
            .and(r)
            .and(&s)
            .par_for_each(|l, &r, &s| *l = r + theta * s + td * *l);
        let key = theta.to_bits();
        if !self.stages.contains_key(&key) {
            let sol = make_solver(self.grid, BC, 1.0 + theta * self.k, td, self.choice)?;
            self.stages.insert(key, sol);
        }
        let (u, info) = self.stages[&key].solve(&restrict(&lg, BC))?;
        tally(&mut self.stats, info);
        let mut psi = g;
        prolong_into(&u, &mut psi, BC);
        Ok(State { psi, phi: None })
    }

    fn phi(&mut self, t: f64, u: &State) -> Result<Array3<f64>> {
        let g = boundary(self.grid, t, &|p| self.field.phi(p))?;
        let mut lg = Array3::zeros(g.dim());
        laplacian::apply(self.grid, &g, &mut lg);
        Zip::from(&mut lg)
            .and(&u.psi)
            .par_for_each(|l, &ps| *l -= ps);
        let solver = match self.poisson.take() {
            Some(s) => s,
            None => make_solver(self.grid, BC, 0.0, 1.0, self.choice)?,
        };
        let res = solver.solve(&restrict(&lg, BC));
        self.poisson = Some(solver);
        let (v, info) = res?;
        tally(&mut self.stats, info);
        let mut phi = g;
        prolong_into(&v, &mut phi, BC);
        Ok(phi)
    }

    fn initial(&mut self) -> Result<State> {
        Ok(State {
            psi: sample(self.grid, 0.0, &|p| self.field.psi(p))?,
            phi: None,
        })
    }

    fn solver_stats(&self) -> (usize, usize) {
        self.stats
    }

    fn solver_name(&self) -> &'static str {
        match self.choice {
            SolverChoice::Separable => "separable",
            SolverChoice::Pcg { .. } => "pcg",
            SolverChoice::Line(_) => "line",
            SolverChoice::Auto => "auto",
        }
    }
}
