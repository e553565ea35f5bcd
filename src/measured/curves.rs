//! The measured rows as curves: rows that share the steering ratio and
//! the traction angle lie on one solution curve of the given quantity
//! (the file gives one kind for all rows), and are solved along it, sorted
//! by the given value, by the sweep's machine ([`Tracer`]) rather than one
//! by one in file order ([`CurveRows`], [`Tracing`]).

use crate::continuation::{SweepPoint, SweepVariable, Tracer, is_sane};
use crate::driver::Solve;
use crate::machine::{Machine, Step};
use crate::params::Params;
use crate::solution::OperatingPoint;
use crate::solver::SolveOptions;

use super::{GivenKind, Measurements, Row};

/// The rows of one curve: one steering ratio and traction angle.
#[derive(Debug, Clone, PartialEq)]
pub struct CurveRows {
    pub steering_ratio: f64,
    /// The rows' traction angle, degrees (`None`: the case's).
    pub traction_angle_deg: Option<f64>,
    /// The distinct given values, ascending.
    pub values: Vec<f64>,
    /// The rows (indices into [`Measurements::rows`]) with the index of
    /// their value in `values`, in ascending order of the value (file
    /// order among equal values).
    pub rows: Vec<(usize, usize)>,
}

/// The curves of `data`, in the order of their first row in the file.
pub fn curves_of(data: &Measurements) -> Vec<CurveRows> {
    let mut curves: Vec<CurveRows> = Vec::new();
    let mut members: Vec<Vec<usize>> = Vec::new();
    for (i, row) in data.rows.iter().enumerate() {
        let same = |c: &CurveRows| {
            c.steering_ratio.to_bits() == row.steering_ratio.to_bits()
                && c.traction_angle_deg.map(f64::to_bits)
                    == row.traction_angle_deg.map(f64::to_bits)
        };
        match curves.iter().position(same) {
            Some(c) => members[c].push(i),
            None => {
                curves.push(CurveRows {
                    steering_ratio: row.steering_ratio,
                    traction_angle_deg: row.traction_angle_deg,
                    values: Vec::new(),
                    rows: Vec::new(),
                });
                members.push(vec![i]);
            }
        }
    }
    for (c, rows) in curves.iter_mut().zip(members) {
        let mut sorted = rows;
        sorted.sort_by(|&a, &b| data.rows[a].given.total_cmp(&data.rows[b].given));
        for r in sorted {
            let v = data.rows[r].given;
            if c.values.last() != Some(&v) {
                c.values.push(v);
            }
            c.rows.push((r, c.values.len() - 1));
        }
    }
    curves
}

impl CurveRows {
    /// The swept variable of a curve whose rows give `given`.
    pub fn variable(given: GivenKind) -> SweepVariable {
        match given {
            GivenKind::OuterSlip => SweepVariable::OuterSlip,
            GivenKind::DrawbarPull => SweepVariable::DrawbarPull,
        }
    }

    /// `params` at this curve's traction angle (the steering ratio and the
    /// given value are the tracer's).
    pub fn params(&self, params: &Params) -> Params {
        let mut p = params.clone();
        if let Some(a) = self.traction_angle_deg {
            p.operation.traction_angle_rad = a.to_radians();
        }
        p
    }

    /// A row of this curve (any: they share the conditions but the value).
    pub fn first_row<'d>(&self, data: &'d Measurements) -> Option<&'d Row> {
        self.rows.first().map(|&(r, _)| &data.rows[r])
    }
}

/// The point of each value of a curve among its traced points: the
/// sweep's own rule ([`crate::continuation::Fallback`]): a point matches a
/// value within 1e-12 relative; the first sane match, else the first
/// converged one.
pub fn points_at_values(values: &[f64], traced: &[SweepPoint]) -> Vec<Option<OperatingPoint>> {
    values
        .iter()
        .map(|&v| {
            let at = |p: &&SweepPoint| (p.given - v).abs() <= 1e-12 * v.abs().max(1e-300);
            let matches = || traced.iter().filter(at);
            matches()
                .find(|p| is_sane(&p.solution))
                .or_else(|| matches().find(|p| p.solution.converged_point().is_some()))
                .and_then(|p| p.solution.converged_point().cloned())
        })
        .collect()
}

/// The curves of a data set traced one after another, one solver run a
/// step: each a [`Tracer`] over its values, as `trackturn sweep` traces
/// one K (its values reached by the sweep's start search, trace and last
/// search for values without a sane point); then each value the curve has
/// no converged point at gets the single solve of `trackturn solve`
/// ([`Solve`]: its plausible point, where the sweep asks for a sane one),
/// warm from the nearest point of the curve, else cold, so a row is not
/// lost that the row-by-row comparison solved. Yields nothing; its output
/// is each row's point.
pub struct Tracing {
    params: Params,
    given: GivenKind,
    curves: Vec<CurveRows>,
    rows: usize,
    stage: Stage,
    next: usize,
    points: Vec<Option<OperatingPoint>>,
    runs_done: u64,
}

/// What a [`Tracing`] does with its current curve.
enum Stage {
    /// Between curves.
    Idle,
    /// Tracing curve `c`, its points so far.
    Trace(usize, Box<Tracer>, Vec<SweepPoint>),
    /// Solving the values of curve `c` the trace left without a point:
    /// the points at its values, and the solve of value `v`, once begun.
    Mend(
        usize,
        Vec<Option<OperatingPoint>>,
        usize,
        Option<Box<Solve>>,
    ),
}

impl Tracing {
    pub fn new(params: &Params, data: &Measurements) -> Tracing {
        Tracing {
            params: params.clone(),
            given: data.given,
            curves: curves_of(data),
            rows: data.rows.len(),
            stage: Stage::Idle,
            next: 0,
            points: vec![None; data.rows.len()],
            runs_done: 0,
        }
    }

    /// Rows whose curve is done.
    pub fn rows_done(&self) -> usize {
        let current = match self.stage {
            Stage::Idle => 0,
            Stage::Trace(..) | Stage::Mend(..) => 1,
        };
        self.curves[..self.next - current.min(self.next)]
            .iter()
            .map(|c| c.rows.len())
            .sum()
    }

    /// The tracer of curve `c`.
    fn tracer(&self, c: usize) -> Tracer {
        let curve = &self.curves[c];
        Tracer::new(
            &curve.params(&self.params),
            curve.steering_ratio,
            CurveRows::variable(self.given),
            &curve.values,
        )
    }

    /// The single solve of value `v` of curve `c`, warm from the nearest
    /// value's point in `at`, else cold.
    fn solve_of(&self, c: usize, at: &[Option<OperatingPoint>], v: usize) -> Solve {
        let curve = &self.curves[c];
        let mut p = curve.params(&self.params);
        p.operation.steering_ratio = curve.steering_ratio;
        p.operation.mode = self.given.mode(curve.values[v]);
        let nearest = (1..at.len())
            .flat_map(|d| [v.checked_sub(d), Some(v + d)])
            .flatten()
            .find_map(|i| at.get(i).and_then(Option::as_ref));
        let opts = SolveOptions::default();
        match nearest {
            Some(pt) => Solve::warm(&p, pt, &opts),
            None => Solve::new(&p, &opts),
        }
    }

    /// One step of the trace of curve `c`.
    fn trace_step(&mut self, c: usize, mut tracer: Box<Tracer>, mut traced: Vec<SweepPoint>) {
        self.stage = match tracer.step() {
            Step::Yield(p) => {
                traced.push(p);
                Stage::Trace(c, tracer, traced)
            }
            Step::Pending => Stage::Trace(c, tracer, traced),
            Step::Done(()) => {
                self.runs_done += tracer.runs();
                let at = points_at_values(&self.curves[c].values, &traced);
                Stage::Mend(c, at, 0, None)
            }
        };
    }

    /// One step of the mending of curve `c` from value `v` on.
    fn mend_step(
        &mut self,
        c: usize,
        mut at: Vec<Option<OperatingPoint>>,
        v: usize,
        solve: Option<Box<Solve>>,
    ) {
        let Some(v) = (v..at.len()).find(|&i| at[i].is_none()) else {
            for &(r, i) in &self.curves[c].rows {
                self.points[r] = at[i].clone();
            }
            self.stage = Stage::Idle;
            return;
        };
        let mut solve = solve.unwrap_or_else(|| Box::new(self.solve_of(c, &at, v)));
        match solve.step() {
            Step::Done(sol) => {
                self.runs_done += solve.runs();
                // A value no solve reaches stays without a point.
                at[v] = sol.converged_point().cloned();
                self.stage = Stage::Mend(c, at, v + 1, None);
            }
            _ => self.stage = Stage::Mend(c, at, v, Some(solve)),
        }
    }
}

impl Machine for Tracing {
    type Item = std::convert::Infallible;
    type Output = Vec<Option<OperatingPoint>>;

    fn step(&mut self) -> Step<Self::Item, Self::Output> {
        match std::mem::replace(&mut self.stage, Stage::Idle) {
            Stage::Idle if self.next < self.curves.len() => {
                self.next += 1;
                let tracer = Box::new(self.tracer(self.next - 1));
                self.trace_step(self.next - 1, tracer, Vec::new());
            }
            Stage::Idle => {
                return Step::Done(std::mem::replace(&mut self.points, vec![None; self.rows]));
            }
            Stage::Trace(c, tracer, traced) => self.trace_step(c, tracer, traced),
            Stage::Mend(c, at, v, solve) => self.mend_step(c, at, v, solve),
        }
        Step::Pending
    }

    fn runs(&self) -> u64 {
        self.runs_done
            + match &self.stage {
                Stage::Trace(_, t, _) => t.runs(),
                Stage::Mend(_, _, _, Some(s)) => s.runs(),
                _ => 0,
            }
    }
}
