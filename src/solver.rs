//! Newton–Raphson with backtracking line search (MODEL.md §10).

use crate::params::Params;
use crate::solution::Solution;

/// Options of one solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolveOptions {
    /// Fill the per-node profiles of each track.
    pub profiles: bool,
}

impl Default for SolveOptions {
    fn default() -> Self {
        SolveOptions { profiles: false }
    }
}

/// Solve the operating point of `params` from a cold start.
pub fn solve(params: &Params) -> Solution {
    solve_with(params, &SolveOptions::default())
}

/// Solve with options.
pub fn solve_with(params: &Params, opts: &SolveOptions) -> Solution {
    let _ = (params, opts);
    todo!("solver")
}
