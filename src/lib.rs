//! # trackturn
//!
//! Steady turning of a rigid-suspension tracked vehicle on soft soil, after
//! Thai & Muro (J. Terramechanics 36(4), 1999), as specified in `MODEL.md`.
//!
//! The crate's core (this library with `--no-default-features`) is pure: no
//! GUI, clock, thread or file I/O. Layers, from the bottom:
//!
//! - [`params`]: validated parameters (units in names);
//! - [`preset`]: raw RON presets → validated [`params::Params`], built-in presets;
//! - [`dual`]: forward-mode dual numbers for the exact Jacobian;
//! - [`model`]: kinematics, sinkage geometry, pressure march, stresses,
//!   resultants and the equilibrium residuals (MODEL.md §3–§9);
//! - [`solver`]: damped Newton with a report ([`solution`]) (§10);
//! - [`sweep`]: pseudo-arclength continuation over outer slip or drawbar pull;
//! - [`output`]: JSON / CSV rows of solutions with units in the names.

pub mod dual;
pub mod model;
pub mod output;
pub mod params;
pub mod preset;
pub mod solution;
pub mod solver;
pub mod sweep;

pub use params::{Closure, Mode, Operation, Params, Soil, Vehicle};
pub use solution::{OperatingPoint, Solution, SolveReport, Termination, TrackResult};
pub use solver::{SolveOptions, solve, solve_warm, solve_with};
pub use sweep::{SweepCurve, SweepPoint, SweepSpec, SweepVariable, sweep};
