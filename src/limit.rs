//! The limit speed of a turn (MODEL.md §8a): the largest outer track speed
//! `V_to` at which a physically sane steady turn exists at the case's
//! steering ratio and given outer slip (or drawbar pull): where the turn's
//! curve in `V_to` ends or leaves the physical branch.
//!
//! [`LimitSearch`] is a [`Machine`] of one solver run a step: a solve of
//! the case (at its own speed, else at rest) for a sane start, then
//! natural continuation in `V_to` on the model with λ the speed
//! ([`Model::over_speed`]; secant predictor, steps doubling from
//! [`FIRST_STEP_CM_S`] up to [`MAX_STEP_CM_S`]), then bisection between the
//! last sane speed and the first that is not, until they are
//! [`TOLERANCE_CM_S`] apart. The first speed that is not sane either has
//! a converged point that fails the sanity check (the reason is its first
//! finding, [`solver::Unphysical`]) or no point reached from the sane one
//! next to it (a fold: the curve turns back in `V_to`). A failure reached
//! from farther than a few tolerances is tried again from the last sane
//! point before it is believed.

use crate::continuation::is_sane;
use crate::driver::Solve;
use crate::machine::{self, Machine, Step};
use crate::model::{Model, Workspace};
use crate::params::Params;
use crate::solution::Solution;
use crate::solver::{self, SolveOptions, Unphysical, Vector};
use crate::units::KM_H_PER_CM_S;

/// How closely the limit is located, cm/s: the last sane speed and the
/// first one beyond it end at most this far apart.
pub const TOLERANCE_CM_S: f64 = 0.1;

/// The first step of the continuation in speed, cm/s.
pub const FIRST_STEP_CM_S: f64 = 20.0;

/// The largest step of the continuation in speed, cm/s (the step doubles
/// after each sane point up to it).
pub const MAX_STEP_CM_S: f64 = 160.0;

/// Most steps of a search (one solver run each) before it gives up
/// ([`LimitReason::Unresolved`]).
pub const MAX_STEPS: usize = 400;

/// The top of the speeds searched, cm/s: the input range's top
/// (3000 cm/s, 108 km/h).
pub fn top_speed_cm_s() -> f64 {
    crate::limits::of_path("operation.outer_track_speed_cm_s").map_or(3000.0, |l| l.hi)
}

/// Why the physical branch of the turn ends at the limit speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LimitReason {
    /// The turning pole reaches the front of the track contact: the
    /// vehicle skids sideways (Wong's high-speed turning).
    Skid { half_length_cm: f64 },
    /// The turning pole leaves the contact at its rear.
    PoleBehind { half_length_cm: f64 },
    /// The curve in speed turns back (a fold): no steady turn faster.
    Fold,
    /// The vehicle rolls past the sane limit ([`solver::ROLL_LIMIT_DEG`]).
    RollOver { roll_deg: f64 },
    /// The vehicle pitches past the sane limit ([`solver::PITCH_LIMIT_DEG`]).
    PitchOver { pitch_deg: f64 },
    /// One end of a track lifts off the soil.
    TrackOffSoil { inner: bool },
    /// A track carries no load.
    TrackUnloaded { inner: bool },
    /// No sane steady turn even at rest: there is no limit to find.
    NoSaneAtRest,
    /// Still sane at the top of the range searched ([`top_speed_cm_s`]).
    SaneAtTop { top_cm_s: f64 },
    /// The search used its [`MAX_STEPS`] before locating the end.
    Unresolved,
}

impl LimitReason {
    /// The reason of a finding of the sanity check at the first speed
    /// beyond the limit.
    pub fn from_finding(f: Unphysical) -> LimitReason {
        match f {
            Unphysical::PoleOutside {
                pole_x_cm,
                half_length_cm,
            } if pole_x_cm > 0.0 => LimitReason::Skid { half_length_cm },
            Unphysical::PoleOutside { half_length_cm, .. } => {
                LimitReason::PoleBehind { half_length_cm }
            }
            Unphysical::AboveSoil { inner, .. } => LimitReason::TrackOffSoil { inner },
            Unphysical::NoLoad { inner } => LimitReason::TrackUnloaded { inner },
            Unphysical::Rolled { roll_deg } => LimitReason::RollOver { roll_deg },
            Unphysical::Pitched { pitch_deg } => LimitReason::PitchOver { pitch_deg },
        }
    }

    /// A short code for scripts (`skid`, `fold`, …).
    pub fn code(&self) -> &'static str {
        match self {
            LimitReason::Skid { .. } => "skid",
            LimitReason::PoleBehind { .. } => "pole_behind",
            LimitReason::Fold => "fold",
            LimitReason::RollOver { .. } => "roll_over",
            LimitReason::PitchOver { .. } => "pitch_over",
            LimitReason::TrackOffSoil { .. } => "track_off_soil",
            LimitReason::TrackUnloaded { .. } => "track_unloaded",
            LimitReason::NoSaneAtRest => "no_sane_point_at_rest",
            LimitReason::SaneAtTop { .. } => "sane_at_top",
            LimitReason::Unresolved => "unresolved",
        }
    }

    /// Whether the search located the end of the physical branch (a limit
    /// speed below the top of the range).
    pub fn located(&self) -> bool {
        !matches!(
            self,
            LimitReason::NoSaneAtRest | LimitReason::SaneAtTop { .. } | LimitReason::Unresolved
        )
    }

    /// What ends the turn in a few words, for a legend or a label.
    pub fn short(&self) -> &'static str {
        match self {
            LimitReason::Skid { .. } => "faster, the vehicle skids sideways",
            LimitReason::PoleBehind { .. } => {
                "faster, the turning centre leaves the track at its rear"
            }
            LimitReason::Fold => "no steady turn faster",
            LimitReason::RollOver { .. } => "faster, it rolls over",
            LimitReason::PitchOver { .. } => "faster, it pitches over",
            LimitReason::TrackOffSoil { .. } => "faster, a track lifts off the soil",
            LimitReason::TrackUnloaded { .. } => "faster, a track carries no load",
            LimitReason::NoSaneAtRest => "no steady turn even at rest",
            LimitReason::SaneAtTop { .. } => "a steady turn up to the top speed searched",
            LimitReason::Unresolved => "not located",
        }
    }

    /// What ends the turn, in a student's words (without the speed).
    pub fn words(&self) -> String {
        let side = |inner: bool| if inner { "inner" } else { "outer" };
        match *self {
            LimitReason::Skid { half_length_cm } => format!(
                "the turning centre reaches the front end of the track contact ({half_length_cm:.1} cm ahead of its middle): the soil can no longer hold the centrifugal force sideways and the vehicle skids outward"
            ),
            LimitReason::PoleBehind { half_length_cm } => format!(
                "the turning centre leaves the track contact at its rear end ({half_length_cm:.1} cm behind its middle)"
            ),
            LimitReason::Fold => {
                "no steady turn exists any faster: the turn's curve against speed turns back there".into()
            }
            LimitReason::RollOver { roll_deg } => format!(
                "the vehicle rolls {roll_deg:.1}°, more than a steady turn allows (±{}°): it leans over toward the outside of the turn",
                solver::ROLL_LIMIT_DEG
            ),
            LimitReason::PitchOver { pitch_deg } => format!(
                "the vehicle pitches {pitch_deg:.1}°, more than a steady turn allows (±{}°)",
                solver::PITCH_LIMIT_DEG
            ),
            LimitReason::TrackOffSoil { inner } => format!(
                "one end of the {} track lifts off the soil",
                side(inner)
            ),
            LimitReason::TrackUnloaded { inner } => format!(
                "the {} track carries no load: the vehicle is about to tip over",
                side(inner)
            ),
            LimitReason::NoSaneAtRest => {
                "there is no physically sane steady turn at this steering ratio and slip even at rest".into()
            }
            LimitReason::SaneAtTop { top_cm_s } => format!(
                "the turn is still physically sane at {top_cm_s:.0} cm/s ({:.1} km/h), the top of the speeds searched: the limit is higher",
                top_cm_s * KM_H_PER_CM_S
            ),
            LimitReason::Unresolved => {
                "the search stopped before it located the end of the turn".into()
            }
        }
    }
}

/// The outcome of a [`LimitSearch`].
#[derive(Debug, Clone, PartialEq)]
pub struct LimitSpeed {
    /// The largest speed with a sane steady turn found, cm/s; `None` where
    /// there is none even at rest.
    pub limit_speed_cm_s: Option<f64>,
    /// Why the physical branch ends there.
    pub reason: LimitReason,
    /// The first speed beyond the limit that was tried and found not sane
    /// (at most [`TOLERANCE_CM_S`] above the limit where it was located).
    pub beyond_cm_s: Option<f64>,
    /// The operating point at the limit (the last sane point).
    pub point: Option<Solution>,
}

impl LimitSpeed {
    /// The limit in plain words, with its numbers and units.
    pub fn message(&self) -> String {
        match (self.limit_speed_cm_s, self.reason) {
            (None, r) | (Some(_), r @ LimitReason::SaneAtTop { .. }) => capitalised(&r.words()),
            (Some(v), LimitReason::Unresolved) => format!(
                "The search stopped before it located the end of the turn: the fastest sane steady turn found is at {v:.1} cm/s ({:.1} km/h).",
                v * KM_H_PER_CM_S
            ),
            (Some(v), r) => format!(
                "The fastest steady turn is at {v:.1} cm/s ({:.1} km/h). Faster, {}.",
                v * KM_H_PER_CM_S,
                r.words()
            ),
        }
    }
}

fn capitalised(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => format!("{}{}.", f.to_uppercase(), c.as_str()),
        None => String::new(),
    }
}

/// The limit speed of the case `params` (its K and given quantity), a
/// [`LimitSearch`] run to its end.
pub fn limit_speed(params: &Params) -> LimitSpeed {
    machine::run_to_end(&mut LimitSearch::new(params), |_| {})
}

/// The last sane point of the search.
struct Sane {
    speed_cm_s: f64,
    u: Vector,
    solution: Solution,
}

/// The first speed found not sane.
#[derive(Clone, Copy)]
struct Beyond {
    speed_cm_s: f64,
    /// The sane speed it was tried from.
    from_cm_s: f64,
    /// The sanity check's first finding of its converged point; `None`
    /// where Newton reached no point.
    finding: Option<Unphysical>,
}

/// The continuation in speed and the bisection.
struct Bracket {
    lo: Sane,
    prev: Option<(f64, Vector)>,
    hi: Option<Beyond>,
    step_cm_s: f64,
    /// The speed whose fold a whole solve has confirmed (not tried again).
    confirmed_cm_s: Option<f64>,
}

enum Stage {
    /// The case solved at this speed (its own, then at rest).
    Start {
        solve: Box<Solve>,
        speed_cm_s: f64,
    },
    Search(Box<Bracket>),
    /// Before a fold is believed: the whole solve at the first speed past
    /// the last sane one (warm from it, then its fall-backs).
    Confirm {
        solve: Box<Solve>,
        bracket: Box<Bracket>,
    },
    Spent,
}

/// The search for the limit speed of one case, one solver run a step (see
/// the module docs).
pub struct LimitSearch {
    case: Params,
    model: Model,
    ws: Workspace,
    opts: SolveOptions,
    stage: Stage,
    /// Runs of the start solves that have ended.
    start_runs: u64,
    steps: usize,
    top_cm_s: f64,
}

impl LimitSearch {
    /// The search for `params`' K and given quantity, starting at its
    /// speed.
    pub fn new(params: &Params) -> LimitSearch {
        let model = Model::over_speed(params);
        let ws = model.workspace();
        let speed = params.operation.outer_track_speed_cm_s;
        LimitSearch {
            stage: Stage::Start {
                solve: Box::new(Solve::new(params, &SolveOptions::default())),
                speed_cm_s: speed,
            },
            case: params.clone(),
            model,
            ws,
            opts: SolveOptions {
                max_iterations: 25,
                continuation: false,
                ..SolveOptions::default()
            },
            start_runs: 0,
            steps: 0,
            top_cm_s: top_speed_cm_s(),
        }
    }

    /// The last sane speed of the search so far (cm/s), once the start
    /// gave a sane point (for a progress display; changes nothing).
    pub fn last_sane_cm_s(&self) -> Option<f64> {
        match &self.stage {
            Stage::Search(b) | Stage::Confirm { bracket: b, .. } => Some(b.lo.speed_cm_s),
            Stage::Start { .. } | Stage::Spent => None,
        }
    }

    /// One step of the start solve; the search once it gave a sane point.
    fn start_step(
        &mut self,
        mut solve: Box<Solve>,
        speed_cm_s: f64,
    ) -> Step<std::convert::Infallible, LimitSpeed> {
        let sol = match machine::step(solve.as_mut()) {
            Step::Done(sol) => sol,
            _ => {
                self.stage = Stage::Start { solve, speed_cm_s };
                return Step::Pending;
            }
        };
        self.start_runs += solve.runs();
        match sol.converged_point().filter(|_| is_sane(&sol)) {
            Some(pt) => {
                let u = solver::unknowns_from(&self.model, pt);
                self.stage = Stage::Search(Box::new(Bracket {
                    lo: Sane {
                        speed_cm_s,
                        u,
                        solution: sol,
                    },
                    prev: None,
                    hi: None,
                    step_cm_s: FIRST_STEP_CM_S,
                    confirmed_cm_s: None,
                }));
                Step::Pending
            }
            None if speed_cm_s != 0.0 => {
                let mut rest = self.case.clone();
                rest.operation.outer_track_speed_cm_s = 0.0;
                self.stage = Stage::Start {
                    solve: Box::new(Solve::new(&rest, &SolveOptions::default())),
                    speed_cm_s: 0.0,
                };
                Step::Pending
            }
            None => Step::Done(LimitSpeed {
                limit_speed_cm_s: None,
                reason: LimitReason::NoSaneAtRest,
                beyond_cm_s: None,
                point: None,
            }),
        }
    }

    /// The next speed to try, or the reason the search has ended.
    fn next_speed(&self, b: &Bracket) -> Result<f64, LimitReason> {
        let lo = b.lo.speed_cm_s;
        match b.hi {
            None if lo >= self.top_cm_s => Err(LimitReason::SaneAtTop {
                top_cm_s: self.top_cm_s,
            }),
            None if self.steps >= MAX_STEPS => Err(LimitReason::Unresolved),
            None => Ok((lo + b.step_cm_s).min(self.top_cm_s)),
            Some(h) if h.speed_cm_s - lo <= TOLERANCE_CM_S => {
                if h.speed_cm_s - h.from_cm_s > 4.0 * TOLERANCE_CM_S && self.steps < MAX_STEPS {
                    // Reached from far: tried again from the sane point next to it.
                    Ok(h.speed_cm_s)
                } else {
                    Err(h
                        .finding
                        .map_or(LimitReason::Fold, LimitReason::from_finding))
                }
            }
            Some(_) if self.steps >= MAX_STEPS => Err(LimitReason::Unresolved),
            Some(h) => Ok(0.5 * (lo + h.speed_cm_s)),
        }
    }

    /// One Newton run at the next speed from the last sane point (secant
    /// predictor), and the bracket updated with its result.
    fn search_step(&mut self, mut b: Box<Bracket>) -> Step<std::convert::Infallible, LimitSpeed> {
        let v = match self.next_speed(&b) {
            Ok(v) => v,
            Err(LimitReason::Fold)
                if b.hi.is_some_and(|h| b.confirmed_cm_s != Some(h.speed_cm_s)) =>
            {
                return self.confirm_fold(b);
            }
            Err(reason) => return Step::Done(outcome(&b, reason)),
        };
        self.steps += 1;
        let lo = b.lo.speed_cm_s;
        let guess = match b.prev {
            Some((vp, up)) if lo > vp => b.lo.u + (b.lo.u - up) * ((v - lo) / (lo - vp)),
            _ => b.lo.u,
        };
        let out = solver::newton(&self.model, guess, v, &mut self.ws, &self.opts);
        let u = out.u;
        let sol = solver::finish(&self.model, v, out, &mut self.ws, &self.opts);
        if is_sane(&sol) {
            let old = std::mem::replace(
                &mut b.lo,
                Sane {
                    speed_cm_s: v,
                    u,
                    solution: sol,
                },
            );
            b.prev = Some((old.speed_cm_s, old.u));
            match b.hi {
                None => b.step_cm_s = (2.0 * b.step_cm_s).min(MAX_STEP_CM_S),
                // A failure reached from far, passed from near: march on.
                Some(h) if v >= h.speed_cm_s => {
                    b.hi = None;
                    b.step_cm_s = 1.0;
                }
                Some(_) => {}
            }
        } else {
            let d = self.case.vehicle.contact_length_cm;
            b.hi = Some(Beyond {
                speed_cm_s: v,
                from_cm_s: lo,
                finding: sol
                    .converged_point()
                    .and_then(|pt| solver::unphysical(d, pt).first().copied()),
            });
        }
        self.stage = Stage::Search(b);
        Step::Pending
    }
}

impl LimitSearch {
    /// A fold found by Newton from the last sane point may be a stretch
    /// too steep for it (the M113 at K 1.8, i_o 0.2 from rest: Newton
    /// stops at 459.9 cm/s where the curve goes on, sane, to 492 cm/s):
    /// the whole solve of the speed past it decides.
    fn confirm_fold(&mut self, b: Box<Bracket>) -> Step<std::convert::Infallible, LimitSpeed> {
        let (Some(h), Some(pt)) = (b.hi, b.lo.solution.converged_point()) else {
            return Step::Done(outcome(&b, LimitReason::Fold));
        };
        let mut p = self.case.clone();
        p.operation.outer_track_speed_cm_s = h.speed_cm_s;
        self.stage = Stage::Confirm {
            solve: Box::new(Solve::warm(&p, pt, &SolveOptions::default())),
            bracket: b,
        };
        Step::Pending
    }

    /// One step of the confirming solve; then the search goes on from its
    /// sane point, or ends at the fold or at what is wrong with its point.
    fn confirm_step(
        &mut self,
        mut solve: Box<Solve>,
        mut b: Box<Bracket>,
    ) -> Step<std::convert::Infallible, LimitSpeed> {
        let sol = match machine::step(solve.as_mut()) {
            Step::Done(sol) => sol,
            _ => {
                self.stage = Stage::Confirm { solve, bracket: b };
                return Step::Pending;
            }
        };
        self.start_runs += solve.runs();
        let Some(mut h) = b.hi else {
            return Step::Done(outcome(&b, LimitReason::Fold));
        };
        b.confirmed_cm_s = Some(h.speed_cm_s);
        match sol.converged_point() {
            Some(pt) if is_sane(&sol) => {
                let u = solver::unknowns_from(&self.model, pt);
                let old = std::mem::replace(
                    &mut b.lo,
                    Sane {
                        speed_cm_s: h.speed_cm_s,
                        u,
                        solution: sol,
                    },
                );
                b.prev = Some((old.speed_cm_s, old.u));
                b.hi = None;
                b.step_cm_s = 1.0;
            }
            Some(pt) => {
                let d = self.case.vehicle.contact_length_cm;
                h.finding = solver::unphysical(d, pt).first().copied();
                b.hi = Some(h);
            }
            None => {}
        }
        self.stage = Stage::Search(b);
        Step::Pending
    }
}

/// The search's outcome from its bracket.
fn outcome(b: &Bracket, reason: LimitReason) -> LimitSpeed {
    LimitSpeed {
        limit_speed_cm_s: Some(b.lo.speed_cm_s),
        reason,
        beyond_cm_s: b.hi.map(|h| h.speed_cm_s),
        point: Some(b.lo.solution.clone()),
    }
}

impl Machine for LimitSearch {
    type Item = std::convert::Infallible;
    type Output = LimitSpeed;

    /// One step of the start solve, or one Newton run of the search.
    fn step(&mut self) -> Step<std::convert::Infallible, LimitSpeed> {
        match std::mem::replace(&mut self.stage, Stage::Spent) {
            Stage::Start { solve, speed_cm_s } => self.start_step(solve, speed_cm_s),
            Stage::Search(b) => self.search_step(b),
            Stage::Confirm { solve, bracket } => self.confirm_step(solve, bracket),
            Stage::Spent => Step::Done(LimitSpeed {
                limit_speed_cm_s: None,
                reason: LimitReason::Unresolved,
                beyond_cm_s: None,
                point: None,
            }),
        }
    }

    fn runs(&self) -> u64 {
        let running = match &self.stage {
            Stage::Start { solve, .. } | Stage::Confirm { solve, .. } => solve.runs(),
            _ => 0,
        };
        self.start_runs + running + self.ws.solves
    }
}
