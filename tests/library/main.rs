//! The library's integration tests: one test binary (convergence, cross-engine
//! and exactness checks of the numerics in `src/`).

mod architecture;
mod beam_closed_form;
mod beam_integrator;
mod beam_moment;
mod beam_reference;
mod beam_z_form;
mod corrected;
mod coupling;
mod fd_axes;
mod fd_charging;
mod fd_diagnostics;
mod fd_mms;
mod fd_model;
mod fd_options;
mod fd_physical;
mod fd_solvers;
mod fd_stiffness;
mod fd_time;
mod fd_traces;
mod identify;
mod identify_fd;
mod krylov;
mod line_solver;
mod pnp3d;
mod pnp3d_face;
mod pnp3d_mms;
mod pnp3d_steric;
mod pnp_double_layer;
mod pnp_small_signal;
mod series_common;
mod series_derivatives;
mod series_identities;
mod series_integrals;
mod series_projection;
