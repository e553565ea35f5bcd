//! One protocol for resumable work: a computation that advances in bounded
//! steps and ends with an outcome (a curve's tracer, a cold solve, the
//! operating point's rescue, the model's agreement with measured rows).
//!
//! As in argmin, the algorithm is apart from the loop that drives it: a
//! [`Machine`] knows how to take one step; an executor decides how many
//! steps to take and when. The executors here are the core's (no clock, no
//! thread): [`run_to_end`] (the CLI, tests, library calls) and
//! [`run_within`] (a frame budget: the caller's clock says when to stop).
//! The native app's worker threads (`app::worker::Worker`) are the third,
//! generic over any `Machine + Send`.
//!
//! A step makes at most one solver run (a Newton run or a corrector run;
//! a nested cold solve or a homotopy stage is stepped one run at a time).
//! That is counted, not assumed: every run goes through a
//! [`crate::model::Workspace`], which counts it (`solves`), helper
//! workspaces charge their runs to the machine's, and [`step`] checks the
//! count in debug builds.

/// What one [`Machine::step`] gave (after `std::task::Poll`, with a value
/// along the way, as a generator yields).
#[derive(Debug, Clone, PartialEq)]
pub enum Step<Y, O> {
    /// Work was done; nothing is ready yet.
    Pending,
    /// A result along the way (a curve's next point).
    Yield(Y),
    /// The computation ended with this outcome. The machine is spent: an
    /// executor never steps it again (what a spent machine does is its
    /// own affair, as for a `Future` polled after `Ready`).
    Done(O),
}

/// A computation that advances in bounded steps (see the module docs).
pub trait Machine {
    /// What it yields along the way (`std::convert::Infallible` if nothing).
    type Item;
    /// Its outcome.
    type Output;

    /// One bounded step: at most one solver run. Prefer the checked
    /// [`step`] (or an executor) to calling this directly.
    fn step(&mut self) -> Step<Self::Item, Self::Output>;

    /// Solver runs made so far, as counted by the machine's workspace
    /// (its own and its helpers' runs).
    fn runs(&self) -> u64;
}

/// Most solver runs one [`Machine::step`] may make.
pub const RUNS_PER_STEP: u64 = 1;

/// One step of `m`, checked in debug builds to make at most
/// [`RUNS_PER_STEP`] solver runs.
pub fn step<M: Machine + ?Sized>(m: &mut M) -> Step<M::Item, M::Output> {
    let before = m.runs();
    let s = m.step();
    let made = m.runs().saturating_sub(before);
    debug_assert!(
        made <= RUNS_PER_STEP,
        "one step made {made} solver runs (at most {RUNS_PER_STEP})"
    );
    s
}

/// Run `m` to its end, handing each item to `item`.
pub fn run_to_end<M: Machine + ?Sized>(m: &mut M, mut item: impl FnMut(M::Item)) -> M::Output {
    loop {
        match step(m) {
            Step::Pending => {}
            Step::Yield(y) => item(y),
            Step::Done(o) => return o,
        }
    }
}

/// Step `m` until `out_of_time()` (asked after each step, so at least one
/// step is taken) or its end, handing each item to `item`; `Some` with the
/// outcome if it ended. The caller's clock makes the budget (the core has
/// none).
pub fn run_within<M: Machine + ?Sized>(
    m: &mut M,
    mut item: impl FnMut(M::Item),
    out_of_time: &mut dyn FnMut() -> bool,
) -> Option<M::Output> {
    loop {
        match step(m) {
            Step::Pending => {}
            Step::Yield(y) => item(y),
            Step::Done(o) => return Some(o),
        }
        if out_of_time() {
            return None;
        }
    }
}

/// A machine's items, collected, and its outcome: [`run_to_end`] for a
/// caller that wants them all.
pub fn collect<M: Machine + ?Sized>(m: &mut M) -> (Vec<M::Item>, M::Output) {
    let mut items = vec![];
    let out = run_to_end(m, |y| items.push(y));
    (items, out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Counts to `n`, yielding every even number, one "run" a step (or
    /// `per_step` runs, to break the contract).
    struct Count {
        i: u64,
        n: u64,
        runs: u64,
        per_step: u64,
    }

    impl Machine for Count {
        type Item = u64;
        type Output = &'static str;
        fn step(&mut self) -> Step<u64, &'static str> {
            if self.i >= self.n {
                return Step::Done("done");
            }
            self.i += 1;
            self.runs += self.per_step;
            if self.i.is_multiple_of(2) {
                Step::Yield(self.i)
            } else {
                Step::Pending
            }
        }
        fn runs(&self) -> u64 {
            self.runs
        }
    }

    fn count(n: u64, per_step: u64) -> Count {
        Count {
            i: 0,
            n,
            runs: 0,
            per_step,
        }
    }

    #[test]
    fn run_to_end_hands_over_every_item_and_the_outcome() {
        let (items, out) = collect(&mut count(7, 1));
        assert_eq!(items, vec![2, 4, 6]);
        assert_eq!(out, "done");
    }

    #[test]
    fn run_within_takes_one_step_at_least_and_resumes_where_it_stopped() {
        let mut m = count(7, 1);
        let mut items = vec![];
        let first = run_within(&mut m, |y| items.push(y), &mut || true);
        assert_eq!((first, m.i), (None, 1));
        let mut steps = 0;
        let mut clock = || {
            steps += 1;
            steps >= 3
        };
        assert_eq!(run_within(&mut m, |y| items.push(y), &mut clock), None);
        assert_eq!(m.i, 4);
        let last = run_within(&mut m, |y| items.push(y), &mut || false);
        assert_eq!((last, items), (Some("done"), vec![2, 4, 6]));
    }

    #[test]
    #[cfg(debug_assertions)]
    #[should_panic(expected = "solver runs")]
    fn a_step_of_two_runs_fails_the_check() {
        let _ = step(&mut count(3, 2));
    }
}
