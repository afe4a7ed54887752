//! `verify`: runs the ipmc3d verification scenes.
//!
//! Until the scene runner lands this runs a built-in smoke scene: the
//! derived scales of Table 1 (paper Eqs 11, 14, 18).

use std::process::ExitCode;

use ipmc3d::params::Params;

fn main() -> ExitCode {
    let p = Params::default();
    match p.derived() {
        Ok(d) => {
            println!("ipmc3d smoke scene: Table 1 derived scales");
            println!("  K  (Eq 14)        = {:.6e} 1/s", d.k);
            println!("  a  (Eq 18)        = {:.6e} 1/m", d.a);
            println!("  Debye length 1/a  = {:.6e} m", d.debye_length());
            println!("  h·a               = {:.6e}", p.h * d.a);
            println!("  h²/d              = {:.6e} s", p.h * p.h / p.d);
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
