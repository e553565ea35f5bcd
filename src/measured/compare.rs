//! The model compared with measured data: each row's point along its
//! curve ([`super::curves`]) and the agreement per quantity (RMSD, R²,
//! mean relative error).

use std::borrow::Borrow;

use super::{Measurements, curves};
use crate::machine::{self, Machine, Step};
use crate::params::Params;
use crate::solution::OperatingPoint;

/// The agreement of the model with one measured quantity.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Agreement {
    /// Entries compared (measured, and the model converged there).
    pub n: usize,
    /// Root-mean-square deviation, in the quantity's unit.
    pub rmsd: f64,
    /// Coefficient of determination 1 − SS_res/SS_tot; `None` with fewer
    /// than two entries or no spread in the measurements.
    pub r2: Option<f64>,
    /// Mean of |model − measured| / |measured| over entries with a
    /// non-zero measurement; `None` if there are none.
    pub mean_relative_error: Option<f64>,
}

/// The model at every measured row, and the agreement per quantity.
#[derive(Debug, Clone)]
pub struct Comparison {
    /// The model's point at each row (`None`: no converged point there).
    pub points: Vec<Option<OperatingPoint>>,
    /// Per quantity of [`Measurements::quantities`], in its order.
    pub agreement: Vec<Agreement>,
    /// Rows where the model found no point (their lines).
    pub failed_lines: Vec<usize>,
}

/// Agreement of model values with measured ones (pairs in output units).
pub fn agreement(pairs: &[(f64, f64)]) -> Agreement {
    let n = pairs.len();
    let nf = n as f64;
    let ss_res: f64 = pairs.iter().map(|(m, y)| (m - y).powi(2)).sum();
    let mean = pairs.iter().map(|(_, y)| y).sum::<f64>() / nf;
    let ss_tot: f64 = pairs.iter().map(|(_, y)| (y - mean).powi(2)).sum();
    let rel: Vec<f64> = pairs
        .iter()
        .filter(|(_, y)| *y != 0.0)
        .map(|(m, y)| ((m - y) / y).abs())
        .collect();
    Agreement {
        n,
        rmsd: if n == 0 {
            f64::NAN
        } else {
            (ss_res / nf).sqrt()
        },
        r2: (n >= 2 && ss_tot > 0.0).then(|| 1.0 - ss_res / ss_tot),
        mean_relative_error: (!rel.is_empty()).then(|| rel.iter().sum::<f64>() / rel.len() as f64),
    }
}

/// Solve the model at every row, along the curves of the rows
/// ([`curves`]: rows of one steering ratio and traction angle, sorted by
/// the given value, traced by the sweep's machine), and compare it with
/// the measurements: a [`Comparing`] run to its end.
pub fn compare(params: &Params, data: &Measurements) -> Comparison {
    machine::run_to_end(&mut Comparing::new(params.clone(), data), |_| {})
}

/// [`compare`] one solver run a step (the app spreads it over frames): the
/// same solves in the same order, so the same numbers. Each curve of rows
/// is traced as `trackturn sweep` traces one K at the rows' values
/// ([`curves::Tracing`]), so the rows' order in the file does not matter
/// and a row gets the point a sweep gives at its value. `D` holds the
/// measurements: a reference, or the app's `Arc`.
pub struct Comparing<D: Borrow<Measurements>> {
    pub params: Params,
    data: D,
    tracing: curves::Tracing,
}

impl<D: Borrow<Measurements>> Comparing<D> {
    pub fn new(params: Params, data: D) -> Comparing<D> {
        let tracing = curves::Tracing::new(&params, data.borrow());
        Comparing {
            params,
            data,
            tracing,
        }
    }

    /// Rows whose curve is traced (for a progress display).
    pub fn rows_done(&self) -> usize {
        self.tracing.rows_done()
    }
}

impl<D: Borrow<Measurements>> Machine for Comparing<D> {
    type Item = std::convert::Infallible;
    type Output = Comparison;

    fn step(&mut self) -> Step<std::convert::Infallible, Comparison> {
        match self.tracing.step() {
            Step::Done(points) => Step::Done(finish(points, self.data.borrow())),
            _ => Step::Pending,
        }
    }

    fn runs(&self) -> u64 {
        self.tracing.runs()
    }
}

/// The comparison of every row's `points` (the model's, `None` where it
/// failed) with the measurements.
fn finish(points: Vec<Option<OperatingPoint>>, data: &Measurements) -> Comparison {
    let agreement = data
        .quantities
        .iter()
        .enumerate()
        .map(|(q, out)| {
            let pairs: Vec<(f64, f64)> = data
                .rows
                .iter()
                .zip(&points)
                .filter_map(|(row, pt)| Some((out.value(pt.as_ref()?), row.values[q]?.value)))
                .collect();
            agreement(&pairs)
        })
        .collect();
    let failed_lines = data
        .rows
        .iter()
        .zip(&points)
        .filter(|(_, p)| p.is_none())
        .map(|(r, _)| r.line)
        .collect();
    Comparison {
        points,
        agreement,
        failed_lines,
    }
}
