//! Sweeps over outer slip or drawbar pull for several steering ratios, by
//! pseudo-arclength continuation (MODEL.md §10).

use crate::params::Params;
use crate::solution::Solution;

/// The swept (given) quantity.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SweepVariable {
    /// Sweep `i_o`; `T4` is solved at each point.
    OuterSlip,
    /// Sweep `T4` (N); `i_o` is solved at each point.
    DrawbarPull,
}

/// What to sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    pub variable: SweepVariable,
    /// Grid of the swept quantity, ascending.
    pub values: Vec<f64>,
    /// One curve per steering ratio.
    pub steering_ratios: Vec<f64>,
}

/// One point of a curve, in the order the continuation traced it.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPoint {
    /// The value of the swept quantity at this point.
    pub given: f64,
    pub solution: Solution,
}

/// One curve (one steering ratio).
#[derive(Debug, Clone, PartialEq)]
pub struct SweepCurve {
    pub steering_ratio: f64,
    pub points: Vec<SweepPoint>,
}

/// Run a whole sweep (all steering ratios).
pub fn sweep(base: &Params, spec: &SweepSpec) -> Vec<SweepCurve> {
    let _ = (base, spec);
    todo!("continuation")
}
