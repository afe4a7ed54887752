use super::*;
use crate::fd::Grid;
use crate::params::Params;

fn table1(cells: usize, first_cell: f64) -> (Params, Pnp1d) {
    let p = Params::default();
    let g = Grid::electrode_graded(&p, [cells, 3, 3], first_cell).unwrap();
    let s = Pnp1d::new(&p, &g.x).unwrap();
    (p, s)
}

#[test]
fn explore_steady() {
    let (_p, s) = table1(2000, 0.05e-9);
    for v in [0.01, 0.1, 2.3] {
        let t = std::time::Instant::now();
        let (f, st) = s.run_to_steady(v, 1e-6, &StepOptions::default()).unwrap();
        let smp = s.sample(&f);
        println!("V={v} t={:e} {:?} {:?} {:?}", f.t, smp, st, t.elapsed());
    }
}

#[test]
fn operator_jacobian_matches_finite_differences() {
    use super::operator::Stage;
    let mesh = mesh::Mesh::from_nodes(
        (0..=8)
            .map(|i| -2.0 + 4.0 * (i as f64 / 8.0).powf(1.3))
            .collect(),
    );
    let n = mesh.len();
    let c: Vec<f64> = (0..n).map(|i| 1.0 + 0.3 * (i as f64).sin()).collect();
    let phi: Vec<f64> = (0..n).map(|i| 0.7 * (i as f64 * 0.9).cos()).collect();
    let rhs = vec![1.0; n];
    let st = Stage {
        mesh: &mesh,
        mass: 1.0,
        theta_k: 0.8,
        rhs: &rhs,
        v: 1.3,
        source: None,
    };
    let (mut a, mut b, mut cc) = (vec![], vec![], vec![]);
    st.jacobian(&c, &phi, &mut a, &mut b, &mut cc);
    let mut r0 = vec![];
    st.residual(&c, &phi, &mut r0);
    let e = 1e-7;
    for j in 0..n {
        for var in 0..2 {
            let (mut c2, mut p2) = (c.clone(), phi.clone());
            if var == 0 {
                c2[j] += e
            } else {
                p2[j] += e
            }
            let mut r1 = vec![];
            st.residual(&c2, &p2, &mut r1);
            for i in 0..n {
                for row in 0..2 {
                    let fd = (r1[i][row] - r0[i][row]) / e;
                    let an = if i == j {
                        b[i][2 * row + var]
                    } else if i + 1 == j {
                        cc[i][2 * row + var]
                    } else if j + 1 == i {
                        a[i][2 * row + var]
                    } else {
                        0.0
                    };
                    assert!(
                        (fd - an).abs() < 1e-5 * (1.0 + an.abs()),
                        "d R{row}[{i}] / d u{var}[{j}]: fd {fd} vs {an}"
                    );
                }
            }
        }
    }
}
