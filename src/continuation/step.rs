//! One continuation step, as pure pieces the [`super::Tracer`] drives: the
//! curve's [`Frame`] (scaled coordinates, grid, the region where a curve is
//! followed), the unit tangent, the [`Plan`] of a step from a frontier
//! point (a natural step to the next grid value, then pseudo-arclength step
//! sizes), and the arclength [`corrector`]. Nothing here holds the state
//! of a curve between steps.

use crate::model::{Given, LAMBDA, Model, N_UNKNOWNS, Workspace};
use crate::solver::{self, Linearised, NewtonOutcome, SolveOptions, Vector};
use nalgebra::{SMatrix, SVector};

/// A point of (u, λ) in scaled coordinates.
pub type Vec7 = SVector<f64, 7>;
type Mat7 = SMatrix<f64, 7, 7>;

/// A point on the curve with its linearisation.
#[derive(Debug, Clone)]
pub struct OnCurve {
    pub u: Vector,
    pub lambda: f64,
    pub lin: Linearised,
}

impl OnCurve {
    /// The point of a converged Newton run at `lambda`.
    pub fn of(out: &NewtonOutcome, lambda: f64) -> Option<OnCurve> {
        if out.converged() {
            Some(OnCurve {
                u: out.u,
                lambda,
                lin: out.last.clone()?,
            })
        } else {
            None
        }
    }
}

/// A frontier: a point on the curve and the unit tangent to go on along.
pub type Frontier = (OnCurve, Vec7);

/// The fixed geometry of one curve: the scales of (u, λ) for the arclength
/// norm, the sorted grid of λ, and the bounds of the followed region.
#[derive(Debug, Clone)]
pub struct Frame {
    pub scale: Vec7,
    pub grid: Vec<f64>,
    length_cm: f64,
    gauge_cm: f64,
    given: Given,
}

impl Frame {
    /// The frame of `model`'s curve over `grid` (sorted, deduplicated).
    pub fn new(model: &Model, grid: Vec<f64>) -> Frame {
        let d = model.params.vehicle.contact_length_cm;
        let span = match (grid.first(), grid.last()) {
            (Some(a), Some(b)) if b > a => b - a,
            _ => 1.0,
        };
        Frame {
            scale: Vec7::from_column_slice(&[
                d / 20.0,
                d / 20.0,
                0.01,
                0.1,
                0.1,
                d / 20.0,
                span / 10.0,
            ]),
            grid,
            length_cm: d,
            gauge_cm: model.params.vehicle.track_gauge_cm,
            given: model.given,
        }
    }

    pub fn unscale(&self, y: &Vec7) -> (Vector, f64) {
        let u = Vector::from_fn(|k, _| y[k] * self.scale[k]);
        (u, y[LAMBDA] * self.scale[LAMBDA])
    }

    pub fn scaled(&self, u: &Vector, lambda: f64) -> Vec7 {
        let mut y = Vec7::zeros();
        for k in 0..N_UNKNOWNS {
            y[k] = u[k] / self.scale[k];
        }
        y[LAMBDA] = lambda / self.scale[LAMBDA];
        y
    }

    /// Unit tangent of the curve at `pt` (scaled space), oriented along
    /// `prev` (or toward increasing λ).
    pub fn tangent(&self, pt: &OnCurve, prev: Option<&Vec7>) -> Option<Vec7> {
        let mut a = Mat7::zeros();
        for r in 0..N_UNKNOWNS {
            for c in 0..N_UNKNOWNS {
                a[(r, c)] = pt.lin.jac[(r, c)] * self.scale[c];
            }
            a[(r, LAMBDA)] = pt.lin.dlambda[r] * self.scale[LAMBDA];
        }
        let last_row = match prev {
            Some(t) => *t,
            None => {
                let mut e = Vec7::zeros();
                e[LAMBDA] = 1.0;
                e
            }
        };
        for c in 0..7 {
            a[(6, c)] = last_row[c];
        }
        let mut rhs = Vec7::zeros();
        rhs[6] = 1.0;
        let t = a.lu().solve(&rhs)?;
        let n = t.norm();
        if !n.is_finite() || n == 0.0 {
            return None;
        }
        Some(t / n)
    }

    /// Whether unknowns are within the region where a curve is followed:
    /// |x_p| ≤ 2D, sinkages within [−D/2, D], |roll| ≤ 0.5 rad, |T4| ≤ 10 W
    /// (or |w_o| ≤ 1.2), |w_i| ≤ 1.2.
    pub fn in_bounds(&self, u: &Vector) -> bool {
        let d = self.length_cm;
        let so = u[2].sin() * self.gauge_cm;
        let sink_ok = [u[0], u[1], u[0] + so, u[1] + so]
            .iter()
            .all(|s| *s >= -0.5 * d && *s <= d);
        let q_lim = match self.given {
            Given::OuterSlip => 10.0,
            Given::DrawbarPull => 1.2,
        };
        sink_ok
            && u[5].abs() <= 2.0 * d
            && u[2].abs() <= 0.5
            && u[3].abs() <= q_lim
            && u[4].abs() <= 1.2
    }

    /// The next grid value strictly beyond `lambda` in the direction of `dir`.
    pub fn next_grid(&self, lambda: f64, dir: f64) -> Option<f64> {
        let eps = 1e-12 * (1.0 + lambda.abs());
        if dir > 0.0 {
            self.grid.iter().copied().find(|&g| g > lambda + eps)
        } else {
            self.grid.iter().rev().copied().find(|&g| g < lambda - eps)
        }
    }

    /// Whether a point at λ = `at` is next to grid value `g`: no grid value
    /// lies strictly between them.
    pub fn adjacent(&self, g: f64, at: f64) -> bool {
        let eps = 1e-12 * (1.0 + g.abs());
        let (lo, hi) = if at > g { (g, at) } else { (at, g) };
        !self.grid.iter().any(|&v| v > lo + eps && v < hi - eps)
    }

    /// The grid values a step from λ = `a` to λ = `b` crosses (beyond `a`,
    /// up to and including `b`), in the order of travel.
    pub fn crossed(&self, a: f64, b: f64) -> Vec<f64> {
        let eps = 1e-12 * (1.0 + a.abs());
        if b > a {
            self.grid
                .iter()
                .copied()
                .filter(|&g| g > a + eps && g <= b + eps)
                .collect()
        } else {
            self.grid
                .iter()
                .rev()
                .copied()
                .filter(|&g| g < a - eps && g >= b - eps)
                .collect()
        }
    }

    /// Whether `g` is the first or the last grid value.
    pub fn is_end(&self, g: f64) -> bool {
        self.grid.first() == Some(&g) || self.grid.last() == Some(&g)
    }

    /// The grid values strictly above (`dir > 0`) or below `lambda`.
    pub fn beyond(&self, lambda: f64, dir: f64) -> Vec<f64> {
        let eps = 1e-12 * (1.0 + lambda.abs());
        self.grid
            .iter()
            .copied()
            .filter(|&g| {
                if dir > 0.0 {
                    g > lambda + eps
                } else {
                    g < lambda - eps
                }
            })
            .collect()
    }
}

/// How a step from a frontier can go.
#[derive(Debug, Clone)]
pub enum Plan {
    /// Try, in order: a natural step (Newton at the grid value `target`
    /// from the tangent predictor `guess`), if given, then pseudo-arclength
    /// steps of these sizes (scaled units).
    Steps {
        natural: Option<(f64, Vector)>,
        sizes: Vec<f64>,
    },
    /// No grid value lies ahead: the curve leaves the grid range.
    Exit,
    /// The frontier is out of bounds with grid values still ahead.
    Lost,
}

/// Plan a step from `pt` along `t`, with `h` the current arclength step.
///
/// A natural step is planned while the curve advances in λ (|t_λ| ≥ 0.2)
/// and the next grid value is within reach; the arclength sizes are the
/// step toward the next grid value, shorter ones, and longer ones too,
/// since the residual is only piecewise smooth (lift-off, unloading, capped
/// span deflections; MODEL.md §10) and a step that fails just before a kink
/// may succeed when it lands beyond it.
pub fn plan(frame: &Frame, pt: &OnCurve, t: &Vec7, h: f64) -> Plan {
    if !frame.in_bounds(&pt.u) {
        // The curve runs off to where the model means nothing (e.g. the
        // pole or the pull growing without bound at a fixed λ): give it up.
        return match frame.next_grid(pt.lambda, t[LAMBDA]) {
            Some(_) => Plan::Lost,
            None => Plan::Exit,
        };
    }
    let dir = t[LAMBDA].signum();
    let Some(target) = frame.next_grid(pt.lambda, dir) else {
        return Plan::Exit;
    };
    let y = frame.scaled(&pt.u, pt.lambda);
    let dl_scaled = (target - pt.lambda) / frame.scale[LAMBDA];
    let natural = (t[LAMBDA].abs() >= 0.2
        && dl_scaled.abs() / t[LAMBDA].abs() <= 2.0 * h.max(0.25))
    .then(|| {
        let guess = frame.unscale(&(y + t * (dl_scaled / t[LAMBDA]))).0;
        (target, guess)
    });
    let h0 = h.min((dl_scaled.abs() / t[LAMBDA].abs().max(1e-3)).max(0.02));
    let mut sizes = vec![
        h0,
        0.5 * h0,
        (2.0 * h0).min(2.0),
        0.25 * h0,
        (4.0 * h0).min(2.0),
    ];
    let mut small = 0.125 * h0;
    while small >= 1e-3 {
        sizes.push(small);
        small *= 0.5;
    }
    Plan::Steps { natural, sizes }
}

/// Whether a natural step's point continues the branch: its tangent,
/// oriented along `t`, agrees with `t` (cosine > 0.5).
pub fn continues_natural(frame: &Frame, next: &OnCurve, t: &Vec7) -> Option<Vec7> {
    frame.tangent(next, Some(t)).filter(|tn| tn.dot(t) > 0.5)
}

/// Whether an arclength step's point continues the branch (cosine > 0.3).
pub fn continues_arclength(frame: &Frame, next: &OnCurve, t: &Vec7) -> Option<Vec7> {
    frame.tangent(next, Some(t)).filter(|tn| tn.dot(t) > 0.3)
}

/// Newton on the augmented system `F(u, λ) = 0`, `t·(y − y_pred) = 0`
/// from the predictor `y_pred` (one solver run, counted in
/// [`Workspace::solves`]): the point on the curve, or `None` if the
/// corrector does not converge in 12 iterations, takes a step longer than
/// `2·max(h, 0.05)` (`h` the curve's current arclength step), or the work
/// budget is spent.
pub fn corrector(
    model: &Model,
    ws: &mut Workspace,
    opts: &SolveOptions,
    frame: &Frame,
    y_pred: Vec7,
    t: &Vec7,
    h: f64,
) -> Option<OnCurve> {
    ws.solves += 1;
    ws.warm_spans = opts.warm_spans;
    let out = corrector_run(model, ws, opts, frame, y_pred, t, h);
    ws.warm_spans = false;
    out
}

/// [`corrector`]'s iterations; a converged point stands on an evaluation
/// with the bracketed span roots ([`solver::confirm`]).
fn corrector_run(
    model: &Model,
    ws: &mut Workspace,
    opts: &SolveOptions,
    frame: &Frame,
    y_pred: Vec7,
    t: &Vec7,
    h: f64,
) -> Option<OnCurve> {
    let mut y = y_pred;
    // The last evaluation's scaled residual: from below
    // `solver::CONFIRM_AHEAD` the next one is made on bracketed roots.
    let mut last_norm = f64::INFINITY;
    for _ in 0..12 {
        if ws.exhausted() {
            return None;
        }
        let (u, lambda) = frame.unscale(&y);
        let lin = solver::linearise_next(model, &u, lambda, ws, last_norm).ok()?;
        last_norm = lin.f.amax();
        let g = t.dot(&(y - y_pred));
        let done = |l: &solver::Linearised| l.f.amax() <= opts.tolerance && g.abs() <= 1e-10;
        let lin = solver::confirm(model, &u, lambda, ws, lin, done).ok()?;
        if done(&lin) {
            return Some(OnCurve { u, lambda, lin });
        }
        let mut a = Mat7::zeros();
        let mut rhs = Vec7::zeros();
        for r in 0..N_UNKNOWNS {
            for c in 0..N_UNKNOWNS {
                a[(r, c)] = lin.jac[(r, c)] * frame.scale[c];
            }
            a[(r, LAMBDA)] = lin.dlambda[r] * frame.scale[LAMBDA];
            rhs[r] = -lin.f[r];
        }
        for c in 0..7 {
            a[(6, c)] = t[c];
        }
        rhs[6] = -g;
        let dy = a.lu().solve(&rhs)?;
        if !dy.iter().all(|v| v.is_finite()) || dy.norm() > 2.0 * h.max(0.05) {
            return None;
        }
        y += dy;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::Frame;
    use crate::model::Model;

    #[test]
    fn adjacent_means_no_grid_value_between() {
        let p = crate::preset::load_builtin("model_bulldozer")
            .unwrap()
            .params;
        let frame = Frame::new(&Model::new(&p), vec![0.1, 0.2, 0.3, 0.4]);
        assert!(frame.adjacent(0.2, 0.3));
        assert!(frame.adjacent(0.3, 0.2));
        assert!(frame.adjacent(0.2, 0.25));
        assert!(frame.adjacent(0.2, 0.2));
        assert!(!frame.adjacent(0.1, 0.3));
        assert!(!frame.adjacent(0.4, 0.15));
    }
}
