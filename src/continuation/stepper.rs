//! The step control: one continuation step from a frontier, one solver
//! run per step of the tracer — the natural step (a predictor to the next
//! grid value, Newton as corrector), else the pseudo-arclength predictor
//! at decreasing step sizes with its corrector ([`step::corrector`]) —
//! and then the grid values the accepted step crossed, each solved from
//! the chord and, where that fails, mended from its converged neighbours.

use super::ledger::mark_not_reached;
use super::mend::{Anchor, Slot};
use super::step::{self, Frontier, OnCurve, Plan};
use super::{SweepPoint, Tracer};
use crate::solver::Vector;
use std::collections::VecDeque;

/// Accepted arclength steps in a row that cross no grid value, after which
/// the branch is given up ([`StepPoll::Lost`]).
const MAX_IDLE_STEPS: usize = 40;

/// The arclength step of a curve and the counters that give a branch up.
pub(super) struct StepControl {
    /// Arclength step (scaled units).
    pub(super) h: f64,
    /// Consecutive arclength steps shorter than 0.02 (scaled).
    pub(super) tiny_steps: usize,
    /// Consecutive accepted arclength steps that crossed no grid value.
    pub(super) idle_steps: usize,
    /// Continuation steps begun.
    pub(super) steps: usize,
}

impl StepControl {
    /// The control of a curve not traced yet.
    pub(super) fn new() -> StepControl {
        StepControl {
            h: 0.5,
            tiny_steps: 0,
            idle_steps: 0,
            steps: 0,
        }
    }
}

/// One continuation step from a frontier, in progress: the natural step
/// (if planned), then the arclength step sizes, then the grid values the
/// accepted arclength step crossed.
pub(super) struct Stepper {
    pub(super) from: Frontier,
    pub(super) natural: Option<(f64, Vector)>,
    pub(super) sizes: Vec<f64>,
    pub(super) next_size: usize,
    pub(super) crossing: Option<Crossing>,
}

/// The grid values an accepted arclength step crossed, solved one per poll.
pub(super) struct Crossing {
    pub(super) next: Frontier,
    /// In the order of travel (popped from the front).
    pub(super) values: VecDeque<f64>,
    pub(super) points: Vec<SweepPoint>,
    /// The last value failed from the chord: the converged neighbours'
    /// unknowns still to try it from, one per poll.
    pub(super) retry: Vec<Vector>,
    /// Runs made at the last value (the chord's and the retries).
    pub(super) runs: u32,
}

/// What one run of a step gave.
pub(super) enum StepPoll {
    Pending(Box<Stepper>),
    Moved(Vec<SweepPoint>, Box<Frontier>),
    /// The curve leaves the grid range.
    Exit,
    /// The step could not reach the next value.
    Lost,
}

impl Tracer {
    /// Plan a step from `from` ([`step::plan`]) and make its first run.
    pub(super) fn begin_step(&mut self, from: Frontier) -> StepPoll {
        match step::plan(&self.cx.frame, &from.0, &from.1, self.cx.control.h) {
            Plan::Exit => StepPoll::Exit,
            Plan::Lost => StepPoll::Lost,
            Plan::Steps { natural, sizes } => self.step_run(Stepper {
                from,
                natural,
                sizes,
                next_size: 0,
                crossing: None,
            }),
        }
    }

    /// One run of a step: a crossed value, the natural step, or the next
    /// arclength step size.
    pub(super) fn step_run(&mut self, mut s: Stepper) -> StepPoll {
        if let Some(c) = s.crossing.take() {
            return self.crossing_run(s, c);
        }
        let (pt, t) = (&s.from.0, s.from.1);
        if let Some((target, guess)) = s.natural.take() {
            let out = self.cx.natural(guess, target);
            let next = OnCurve::of(&out, target)
                .and_then(|n| step::continues_natural(&self.cx.frame, &n, &t).map(|tn| (n, tn)));
            if let Some(next) = next {
                let point = self.solution_at(target, out);
                self.cx.control.h = (self.cx.control.h * 1.3).min(2.0);
                self.cx.control.idle_steps = 0;
                return StepPoll::Moved(vec![point], Box::new(next));
            }
            return StepPoll::Pending(Box::new(s));
        }
        let Some(&h) = s.sizes.get(s.next_size) else {
            return StepPoll::Lost;
        };
        s.next_size += 1;
        let y = self.cx.frame.scaled(&pt.u, pt.lambda);
        let next = step::corrector(
            &self.cx.model,
            &mut self.cx.ws,
            &self.cx.opts,
            &self.cx.frame,
            y + t * h,
            &t,
            self.cx.control.h,
        )
        .and_then(|n| step::continues_arclength(&self.cx.frame, &n, &t).map(|tn| (n, tn)));
        let Some(next) = next else {
            return if s.next_size < s.sizes.len() {
                StepPoll::Pending(Box::new(s))
            } else {
                StepPoll::Lost
            };
        };
        self.cx.control.h = (h * 1.5).min(2.0);
        // A curve that only creeps on (many tiny steps in a row, at a kink
        // it cannot pass) is given up rather than crawled.
        self.cx.control.tiny_steps = if h < 0.02 {
            self.cx.control.tiny_steps + 1
        } else {
            0
        };
        if self.cx.control.tiny_steps > 6 {
            self.cx.control.tiny_steps = 0;
            return StepPoll::Lost;
        }
        let values: VecDeque<f64> = self.cx.frame.crossed(pt.lambda, next.0.lambda).into();
        if values.is_empty() {
            // A curve that goes on and on without reaching the next value
            // (it circles, or creeps along in the unknowns at nearly fixed
            // λ) is given up too: the M113 at K = 3.2 after k1 +1 % took
            // 1,666 steps without crossing one and spent the curve's work.
            self.cx.control.idle_steps += 1;
            if self.cx.control.idle_steps > MAX_IDLE_STEPS {
                self.cx.control.idle_steps = 0;
                return StepPoll::Lost;
            }
            return StepPoll::Moved(vec![], Box::new(next));
        }
        self.cx.control.idle_steps = 0;
        s.crossing = Some(Crossing {
            next,
            values,
            points: vec![],
            retry: vec![],
            runs: 0,
        });
        StepPoll::Pending(Box::new(s))
    }

    /// Solve one grid value crossed by an accepted arclength step, from the
    /// chord between the step's ends.
    pub(super) fn crossing_run(&mut self, s: Stepper, mut c: Crossing) -> StepPoll {
        if let Some(guess) = c.retry.pop() {
            c.runs += 1;
            self.retry_crossed(&mut c, guess);
            if c.retry.is_empty()
                && let Some(last) = c.points.last_mut()
                && !last.solution.converged()
            {
                mark_not_reached(last, c.runs);
            }
            return self.crossing_next(s, c);
        }
        let Some(g) = c.values.pop_front() else {
            return StepPoll::Moved(c.points, Box::new(c.next));
        };
        let (a, b) = (&s.from.0, &c.next.0);
        let frac = (g - a.lambda) / (b.lambda - a.lambda);
        let guess = a.u + (b.u - a.u) * frac;
        let out = self.cx.natural(guess, g);
        let point = self.solution_at(g, out);
        if !point.solution.converged() {
            // Issue 8: try it again from its converged neighbours (the
            // value crossed before it, the step's ends where they sit on
            // the grid next to it), nearest in travel first.
            let (before, after) = (
                self.cx.frame.next_grid(g, -(b.lambda - a.lambda).signum()),
                self.cx.frame.next_grid(g, (b.lambda - a.lambda).signum()),
            );
            let mut tries = vec![];
            if after == Some(b.lambda) {
                tries.push(b.u);
            }
            if before == Some(a.lambda) {
                tries.push(a.u);
            }
            if let Some(u) = self.cx.sane_at(&c.points, before) {
                tries.push(u);
            }
            c.retry = tries;
        }
        c.runs = 1;
        let mut point = point;
        if c.retry.is_empty() {
            mark_not_reached(&mut point, 1);
        }
        c.points.push(point);
        self.crossing_next(s, c)
    }

    /// After a crossed value: the step moves once every value is settled.
    pub(super) fn crossing_next(&mut self, mut s: Stepper, c: Crossing) -> StepPoll {
        if c.values.is_empty() && c.retry.is_empty() {
            return StepPoll::Moved(c.points, Box::new(c.next));
        }
        s.crossing = Some(c);
        StepPoll::Pending(Box::new(s))
    }

    /// One run: the failed last crossed value from a neighbour's unknowns;
    /// a sane point found replaces it (and ends the retries).
    pub(super) fn retry_crossed(&mut self, c: &mut Crossing, guess: Vector) {
        if let Some(last) = c.points.last_mut()
            && self
                .mend(Slot::Failed(last), &Anchor::flat(guess))
                .is_some()
        {
            c.retry.clear();
        }
    }
}
