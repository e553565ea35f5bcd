//! The steady-turning model of MODEL.md §3–§9: kinematics, sinkage geometry,
//! the pressure march, stresses, resultants and the six equilibrium
//! equations, as a residual function of the solver's unknowns.
//!
//! Everything here is generic over [`Scalar`], so the same code gives the
//! residuals (`f64`) and their exact Jacobian ([`Jet`]).

pub mod geometry;
pub mod kinematics;
mod node;
pub mod soil;
mod span;
mod speed;
pub mod track;

use crate::dual::{Dual, Scalar};
use crate::params::{Closure, Mode, Params};
use crate::solution::Profile;
use track::{TrackContext, TrackForces, TrackState, evaluate_track};

/// Number of unknowns of the equilibrium system (MODEL.md §8).
pub const N_UNKNOWNS: usize = 6;

/// Dual number with one direction per unknown, one for the sweep parameter
/// λ, and one auxiliary direction for the span deflection roots.
pub type Jet = Dual<8>;

/// Index of the sweep-parameter direction in a [`Jet`].
pub const LAMBDA: usize = 6;

/// Which quantity is given (the sweep parameter λ); the other is unknown 3.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Given {
    /// λ = `i_o`; unknown 3 is `T4/W`.
    OuterSlip,
    /// λ = `T4`, N; unknown 3 is `w_o = sgn(i_o)|i_o|^c2L`.
    DrawbarPull,
}

/// What the parameter λ of [`Model::residuals`] is: the given quantity
/// (the slip curves, every single solve) or the outer track's speed
/// `V_to`, cm/s, with the given quantity held at the parameters' value
/// (the curves against speed, MODEL.md §8a).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Swept {
    Given,
    Speed,
}

/// MODEL.md S1: the acceleration of gravity, cm/s².
pub const GRAVITY_CM_S2: f64 = 981.0;

impl Given {
    pub fn of(mode: Mode) -> (Given, f64) {
        match mode {
            Mode::OuterSlip(i) => (Given::OuterSlip, i),
            Mode::DrawbarPull(t) => (Given::DrawbarPull, t),
        }
    }
}

/// The solver's unknowns, decoded into physical quantities.
///
/// Unknown vector `u = (S_fi, S_ri, θlat, q, w_i, x_p)` (MODEL.md §8) with
/// two transformations (MODEL.md §10, numerics): slips enter as
/// `w = sgn(i)|i|^c2L`, and the drawbar pull as `T4/W`.
#[derive(Debug, Clone, Copy, Default)]
pub struct Decoded<T> {
    pub front_inner_cm: T,
    pub rear_inner_cm: T,
    pub roll_rad: T,
    pub drawbar_pull_n: T,
    pub outer_slip: T,
    pub inner_slip: T,
    pub outer_slip_pow: T,
    pub inner_slip_pow: T,
    pub pole_x_cm: T,
    /// `V_to`, cm/s: λ when the model sweeps speed ([`Swept::Speed`]),
    /// else the parameters' value.
    pub speed_cm_s: T,
}

/// MODEL.md §10 numerics: slip from the transformed unknown, `sgn(w)|w|^(1/c2L)`.
fn slip_from_w<T: Scalar>(w: T, c2l: f64) -> T {
    let m = w.abs().powf(1.0 / c2l);
    if w.re() < 0.0 { -m } else { m }
}

/// MODEL.md §10 numerics: the transformed unknown `w = sgn(i)|i|^c2L`.
pub fn w_from_slip(i: f64, c2l: f64) -> f64 {
    i.signum() * i.abs().powf(c2l)
}

/// Residuals and by-products of one evaluation.
#[derive(Debug, Clone)]
pub struct Evaluation<T> {
    /// Scaled residuals (eqs. 1–3 by W, 4–6b by W·D, 6a by D).
    pub residuals: [T; N_UNKNOWNS],
    /// Pitch-moment residual, eq. 6b, N·cm (unscaled).
    pub pitch_residual_ncm: T,
    /// The moment of turning resistance `M` (R2), N·cm: the one output
    /// that is not a closed function of the unknowns (`crate::sensitivity`
    /// takes its derivatives from here).
    pub turning_moment_ncm: T,
}

/// Everything a converged point reports beyond the residuals (filled by
/// [`Model::residuals`] from a `Detail::default()`).
#[derive(Debug, Clone, Default)]
pub struct Detail {
    /// Whether to fill the per-node profiles (set by the caller; kept).
    pub profiles_wanted: bool,
    pub decoded: Decoded<f64>,
    pub pitch_rad: f64,
    pub outer: TrackForces<f64>,
    pub inner: TrackForces<f64>,
    pub outer_front_cm: f64,
    pub outer_rear_cm: f64,
    pub turning_moment_ncm: f64,
    pub omega_outer_per_cm: f64,
    /// The centrifugal force `(F_cx, F_cy)`, N (MODEL.md S3; zero at rest
    /// and in straight running).
    pub centrifugal_n: [f64; 2],
    pub deflection_outer_cm: Vec<f64>,
    pub deflection_inner_cm: Vec<f64>,
    pub profile_outer: Profile,
    pub profile_inner: Profile,
}

/// Per-evaluation scratch: the span deflections of the last evaluation,
/// one per span per track (reported with the result; the span roots are
/// bracketed afresh at every evaluation, so results never depend on it).
#[derive(Debug, Clone)]
pub struct Workspace {
    pub deflection_outer_cm: Vec<f64>,
    pub deflection_inner_cm: Vec<f64>,
    /// First guesses of the node solves (they change the work, not the result).
    pub guesses_outer: track::SinkageGuesses,
    pub guesses_inner: track::SinkageGuesses,
    /// Residual evaluations made with this workspace (real or with the
    /// Jacobian), reported with a result.
    pub evaluations: u64,
    /// Solver runs made with this workspace: Newton runs
    /// (`solver::newton`) and arclength corrector runs
    /// (`continuation::step::corrector`), with those of the K homotopy's
    /// helper workspace (`solver::KHomotopy` charges each step); other
    /// helper workspaces' runs are not added (`solver::charge` adds their
    /// work only). The unit of a tracer's poll.
    pub solves: u64,
    /// Node solves of the pressure march (every span march of every
    /// evaluation), with those of helper workspaces charged to it
    /// (`solver::charge`): the measure the budget bounds.
    pub work_nodes: u64,
    /// Work allowed, in node solves, before the solver gives up
    /// ([`Workspace::exhausted`]); `u64::MAX` for no limit.
    pub budget: u64,
    /// Whether the next evaluations find each span root (MODEL.md G4) by
    /// Newton from the deflections of the last evaluation moved to first
    /// order ([`SpanState::predict`]), the bracketed search only where that
    /// fails (`track::SpanRoots`). Where a span has one root, the same root
    /// with fewer marches; where it has several, perhaps another: so the
    /// solver runs that set it (`solver::newton`, the arclength corrector)
    /// confirm a converged point by an evaluation with it unset.
    pub warm_spans: bool,
    /// The span deflections of the last evaluation, with their slopes.
    pub span_base: SpanState,
}

/// Span deflections at one point `(u, λ)` with their derivatives along the
/// unknowns and λ (zero after a real evaluation), both tracks (MODEL.md
/// G4): the base of the next evaluation's predicted deflections
/// ([`Workspace::warm_spans`]).
#[derive(Debug, Clone, Default)]
pub struct SpanState {
    pub valid: bool,
    pub at: [f64; track::SLOPES],
    pub delta_outer_cm: Vec<f64>,
    pub delta_inner_cm: Vec<f64>,
    pub slopes_outer: Vec<[f64; track::SLOPES]>,
    pub slopes_inner: Vec<[f64; track::SLOPES]>,
}

impl SpanState {
    fn new(spans: usize) -> SpanState {
        SpanState {
            valid: false,
            at: [0.0; track::SLOPES],
            delta_outer_cm: vec![0.0; spans],
            delta_inner_cm: vec![0.0; spans],
            slopes_outer: vec![[0.0; track::SLOPES]; spans],
            slopes_inner: vec![[0.0; track::SLOPES]; spans],
        }
    }

    /// The deflections predicted at `at` to first order, into `outer` and
    /// `inner`.
    fn predict(&self, at: &[f64; track::SLOPES], outer: &mut [f64], inner: &mut [f64]) {
        let lin = |d: f64, sl: &[f64; track::SLOPES]| {
            d + sl
                .iter()
                .zip(at.iter().zip(&self.at))
                .map(|(k, (a, b))| k * (a - b))
                .sum::<f64>()
        };
        for (j, o) in outer.iter_mut().enumerate() {
            *o = lin(self.delta_outer_cm[j], &self.slopes_outer[j]);
        }
        for (j, o) in inner.iter_mut().enumerate() {
            *o = lin(self.delta_inner_cm[j], &self.slopes_inner[j]);
        }
    }
}

/// Work allowed to one solve, in node solves of the pressure march (every
/// span march of every residual evaluation, so it follows both `n` and the
/// span-deflection iterations): 0.1 s to 0.6 s of release-build work on one
/// core of the 2-core reference machine (≈ 500–5,000 residual evaluations at
/// n = 100). Deterministic, unlike a clock.
pub const SOLVE_WORK_NODES: u64 = 1_000_000;

impl Workspace {
    /// Whether the work budget is spent.
    pub fn exhausted(&self) -> bool {
        self.work_nodes >= self.budget
    }
    /// Work still allowed, node solves.
    pub fn remaining(&self) -> u64 {
        self.budget.saturating_sub(self.work_nodes)
    }
}

/// The model for one parameter set: all that does not change between
/// residual evaluations.
#[derive(Debug, Clone)]
pub struct Model {
    pub params: Params,
    pub given: Given,
    /// What λ is ([`Swept`]).
    pub swept: Swept,
    pub track: TrackContext,
}

impl Model {
    pub fn new(params: &Params) -> Model {
        let (given, _) = Given::of(params.operation.mode);
        Model {
            params: params.clone(),
            given,
            swept: Swept::Given,
            track: TrackContext::new(&params.vehicle, &params.soil, params.operation.sections),
        }
    }

    pub fn workspace(&self) -> Workspace {
        let n = self.track.grid.spans.len();
        let d = self.params.vehicle.max_track_deflection_cm;
        let nodes = self.track.grid.len();
        Workspace {
            deflection_outer_cm: vec![d; n],
            deflection_inner_cm: vec![d; n],
            guesses_outer: track::SinkageGuesses::new(nodes),
            guesses_inner: track::SinkageGuesses::new(nodes),
            evaluations: 0,
            solves: 0,
            work_nodes: 0,
            budget: u64::MAX,
            warm_spans: false,
            span_base: SpanState::new(n),
        }
    }

    /// The work budget of one solve: [`SOLVE_WORK_NODES`] node solves up
    /// to n = 100 sections, and in proportion to n above (a finer grid is
    /// the user's choice of more work per evaluation; the budget keeps the
    /// same number of evaluations, so a solve reached at n = 100 is still
    /// reached at n = 400).
    pub fn solve_budget(&self) -> u64 {
        let n = self.params.operation.sections.max(100) as u64;
        SOLVE_WORK_NODES * n / 100
    }

    /// Straight running (MODEL.md §9, K7).
    pub fn straight(&self) -> bool {
        self.params.operation.steering_ratio == 1.0
    }

    /// Decode the unknowns of MODEL.md §8 (see [`Decoded`]).
    pub fn decode<T: Scalar>(&self, u: &[T; N_UNKNOWNS], lambda: T) -> Decoded<T> {
        let c2l = self.params.soil.slip_sinkage_long.c2;
        let w = self.params.vehicle.weight_n;
        let (given, speed) = match self.swept {
            Swept::Given => (lambda, T::cst(self.params.operation.outer_track_speed_cm_s)),
            Swept::Speed => (T::cst(Given::of(self.params.operation.mode).1), lambda),
        };
        let (t4, io, io_pow) = match self.given {
            Given::OuterSlip => (u[3] * w, given, given.abs().powf(c2l)),
            Given::DrawbarPull => (given, slip_from_w(u[3], c2l), u[3].abs()),
        };
        Decoded {
            front_inner_cm: u[0],
            rear_inner_cm: u[1],
            roll_rad: u[2],
            drawbar_pull_n: t4,
            outer_slip: io,
            inner_slip: slip_from_w(u[4], c2l),
            outer_slip_pow: io_pow,
            inner_slip_pow: u[4].abs(),
            pole_x_cm: u[5],
            speed_cm_s: speed,
        }
    }

    /// The six scaled residuals at `(u, λ)` (MODEL.md §8, §9).
    ///
    /// Returns `Err` with the violated condition when `(u, λ)` lies outside
    /// the kinematic domain (MODEL.md K3).
    pub fn residuals<T: Scalar>(
        &self,
        u: &[T; N_UNKNOWNS],
        lambda: T,
        ws: &mut Workspace,
        detail: Option<&mut Detail>,
    ) -> Result<Evaluation<T>, String> {
        ws.evaluations += 1;
        let pose = self.pose(u, lambda)?;
        let want_profiles = detail.as_ref().is_some_and(|d| d.profiles_wanted);
        let tracks = self.tracks(&pose, u, lambda, ws, want_profiles);
        let eq = self.equilibrium(&pose, &tracks);
        let residuals = self.scaled_residuals(u, lambda, &pose, &tracks, &eq);
        if let Some(det) = detail {
            fill_detail(det, &pose, tracks, &eq, ws);
        }
        Ok(Evaluation {
            residuals,
            pitch_residual_ncm: eq.pitch_ncm,
            turning_moment_ncm: eq.turning_moment_ncm,
        })
    }

    /// MODEL.md K3–K5, G1, G2: the unknowns decoded (rejected outside the
    /// kinematic domain, K3), the pitch and roll, the outer track's
    /// sinkages and both yaw rates.
    fn pose<T: Scalar>(&self, u: &[T; N_UNKNOWNS], lambda: T) -> Result<Pose<T>, String> {
        let v = &self.params.vehicle;
        let k = self.params.operation.steering_ratio;
        if !u.iter().all(|x| x.re().is_finite()) || !lambda.re().is_finite() {
            return Err("an unknown is not a finite number".to_string());
        }
        let dec = self.decode(u, lambda);
        kinematics::check_domain(k, dec.outer_slip.re(), dec.inner_slip.re())?;
        let (d, c) = (v.contact_length_cm, v.track_gauge_cm);
        let (s_t, c_t) = geometry::pitch_sin_cos(dec.front_inner_cm, dec.rear_inner_cm, d);
        let (s_l, c_l) = (dec.roll_rad.sin(), dec.roll_rad.cos());
        let front_o = geometry::outer_sinkage(dec.front_inner_cm, s_l, c);
        let rear_o = geometry::outer_sinkage(dec.rear_inner_cm, s_l, c);
        let (om_o, om_i) = kinematics::yaw_rates(k, c, dec.outer_slip, dec.inner_slip);
        Ok(Pose {
            dec,
            s_t,
            c_t,
            s_l,
            c_l,
            front_o,
            rear_o,
            om_o,
            om_i,
        })
    }

    /// MODEL.md §5–§7 for both tracks (`track::evaluate_track`), the span
    /// roots warm from `ws.span_base` where [`Workspace::warm_spans`] is
    /// set, and the span deflections kept in `ws` for the next evaluation.
    fn tracks<T: Scalar>(
        &self,
        pose: &Pose<T>,
        u: &[T; N_UNKNOWNS],
        lambda: T,
        ws: &mut Workspace,
        want_profiles: bool,
    ) -> Tracks<T> {
        let dec = &pose.dec;
        let xp = dec.pole_x_cm;
        let at: [f64; track::SLOPES] = std::array::from_fn(|k| {
            if k < N_UNKNOWNS {
                u[k].re()
            } else {
                lambda.re()
            }
        });
        let warm = ws.warm_spans && ws.span_base.valid;
        let spans = self.track.grid.spans.len();
        let (mut pred_o, mut pred_i) = (vec![0.0; spans], vec![0.0; spans]);
        if warm {
            ws.span_base.predict(&at, &mut pred_o, &mut pred_i);
        }
        let mut last = std::mem::take(&mut ws.span_base);
        let mut prof_o = Profile::default();
        let mut prof_i = Profile::default();
        let outer = evaluate_track(
            &self.track,
            &TrackState {
                front_cm: pose.front_o,
                rear_cm: pose.rear_o,
                slip: dec.outer_slip,
                slip_pow_c2l: dec.outer_slip_pow,
                omega_per_cm: pose.om_o,
                pole_x_cm: xp,
            },
            &mut ws.deflection_outer_cm,
            track::SpanRoots {
                warm: warm.then_some(&pred_o[..]),
                slopes: &mut last.slopes_outer,
            },
            &mut ws.guesses_outer,
            &mut ws.work_nodes,
            want_profiles.then_some(&mut prof_o),
        );
        let inner = evaluate_track(
            &self.track,
            &TrackState {
                front_cm: dec.front_inner_cm,
                rear_cm: dec.rear_inner_cm,
                slip: dec.inner_slip,
                slip_pow_c2l: dec.inner_slip_pow,
                omega_per_cm: pose.om_i,
                pole_x_cm: xp,
            },
            &mut ws.deflection_inner_cm,
            track::SpanRoots {
                warm: warm.then_some(&pred_i[..]),
                slopes: &mut last.slopes_inner,
            },
            &mut ws.guesses_inner,
            &mut ws.work_nodes,
            want_profiles.then_some(&mut prof_i),
        );

        last.valid = true;
        last.at = at;
        last.delta_outer_cm.copy_from_slice(&ws.deflection_outer_cm);
        last.delta_inner_cm.copy_from_slice(&ws.deflection_inner_cm);
        ws.span_base = last;
        Tracks {
            outer,
            inner,
            profile_outer: prof_o,
            profile_inner: prof_i,
        }
    }

    /// MODEL.md §8 eqs. 1–5 and 6b, unscaled, and the turning moment `M`
    /// (R2).
    fn equilibrium<T: Scalar>(&self, pose: &Pose<T>, tracks: &Tracks<T>) -> Equilibrium<T> {
        let v = &self.params.vehicle;
        let op = &self.params.operation;
        let (wt, d, c) = (v.weight_n, v.contact_length_cm, v.track_gauge_cm);
        let (sin_a, cos_a) = op.traction_angle_rad.sin_cos();
        let Pose {
            s_t, c_t, s_l, c_l, ..
        } = *pose;
        let (outer, inner) = (&tracks.outer, &tracks.inner);
        let xp = pose.dec.pole_x_cm;
        let t4 = pose.dec.drawbar_pull_n;
        let p_sum = outer.normal_n + inner.normal_n;
        let t3_sum = outer.thrust_n + inner.thrust_n;
        let t2_sum = outer.compaction_n + inner.compaction_n;
        let f_sum = outer.lateral_n + inner.lateral_n;
        let m = outer.moment_ncm + inner.moment_ncm;
        let half_c = 0.5 * c;
        let centrifugal = self.centrifugal(pose);

        // Eq. 1: longitudinal force.
        let e1 = t3_sum * c_t - t2_sum - p_sum * s_t - t4 * cos_a;
        // Eq. 2: vertical force.
        let e2 = -((p_sum * c_t + t3_sum * s_t) * c_l) - f_sum * s_l + wt;
        // Eq. 3: lateral force.
        let e3 = t4 * sin_a + f_sum * c_l - p_sum * c_t * s_l;
        // Eq. 4: roll moment.
        let e4 = ((outer.normal_n - inner.normal_n)
            + (outer.compaction_n - inner.compaction_n) * s_t)
            * half_c
            - s_l * c_t * (wt * v.cg_height_cm)
            + t4 * (v.hitch_height_cm * sin_a) * c_l;
        // Eq. 5: yaw moment about the pole. Σ(x_ck − x_p)·P_k = Σ(B∫p·x dx − x_p·P_k).
        let yaw_tilt = (outer.first_moment_ncm + inner.first_moment_ncm - xp * p_sum) * c_t * s_l;
        let e5 = m
            + (outer.compaction_n + outer.normal_n * s_t - outer.thrust_n * c_t) * half_c * c_l
            - (inner.compaction_n + inner.normal_n * s_t - inner.thrust_n * c_t) * half_c * c_l
            + t4 * sin_a * c_t * (xp + (v.hitch_distance_cm - v.cg_offset_cm))
            + t4 * cos_a * v.hitch_height_cm * s_l
            + yaw_tilt;
        // Eq. 6b: pitch moment about mid-contact; −D·e_k·P_k = B∫p·x dx.
        let e6b = -((c_t * v.cg_offset_cm - s_t * v.cg_height_cm) * wt)
            + t4 * cos_a
                * ((s_t * (v.cg_offset_cm - v.hitch_distance_cm)) + c_t * v.hitch_height_cm)
            + outer.compaction_n * ((s_t * d + pose.front_o) * 0.5)
            + inner.compaction_n * ((s_t * d + pose.dec.front_inner_cm) * 0.5)
            + outer.first_moment_ncm
            + inner.first_moment_ncm;
        let mut eq = Equilibrium {
            forces: [e1, e2, e3, e4, e5],
            pitch_ncm: e6b,
            turning_moment_ncm: m,
            centrifugal_n: [T::cst(0.0); 2],
        };
        if let Some(fc) = centrifugal {
            self.add_centrifugal(&mut eq, pose, &fc);
        }
        eq
    }

    /// The residuals scaled for the solver (MODEL.md §8: eqs. 1–3 by `W`,
    /// 4–6b by `W·D`, 6a by `D`): eqs. 1–5 and the closure, 6b (full) or
    /// 6a (paper); in straight running (§9, K7) eqs. 1, 2 and 6b with
    /// `θlat = 0`, `i_i = i_o` and the pole at mid-contact.
    fn scaled_residuals<T: Scalar>(
        &self,
        u: &[T; N_UNKNOWNS],
        lambda: T,
        pose: &Pose<T>,
        tracks: &Tracks<T>,
        eq: &Equilibrium<T>,
    ) -> [T; N_UNKNOWNS] {
        let v = &self.params.vehicle;
        let (wt, d) = (v.weight_n, v.contact_length_cm);
        let [e1, e2, e3, e4, e5] = eq.forces;
        let e6b = eq.pitch_ncm;
        let xp = pose.dec.pole_x_cm;
        let wd = wt * d;
        if self.straight() {
            // MODEL.md §9: θlat = 0, i_i = i_o, no lateral slide; eqs. 1, 2, 6b.
            let c2l = self.params.soil.slip_sinkage_long.c2;
            let w_o = match self.given {
                Given::OuterSlip => {
                    let io = lambda;
                    let m = io.abs().powf(c2l);
                    if io.re() < 0.0 { -m } else { m }
                }
                Given::DrawbarPull => u[3],
            };
            [e1 / wt, e2 / wt, pose.s_l, e6b / wd, u[4] - w_o, xp / d]
        } else {
            let e6 = match self.params.operation.closure {
                Closure::Full => e6b / wd,
                Closure::Paper => {
                    // 6a: x_p + D(e_o + e_i)/2 = 0, with e_k = −∫p·x/(D∫p).
                    let ecc = |f: &TrackForces<T>| {
                        if f.normal_n.re() > 0.0 {
                            -(f.first_moment_ncm / (f.normal_n * d))
                        } else {
                            T::cst(0.0)
                        }
                    };
                    (xp + (ecc(&tracks.outer) + ecc(&tracks.inner)) * (0.5 * d)) / d
                }
            };
            [e1 / wt, e2 / wt, e3 / wt, e4 / wd, e5 / wd, e6]
        }
    }
}

/// The pose and kinematics at one point (MODEL.md K3–K5, G1, G2): what
/// both tracks' marches and the equilibrium read.
#[derive(Debug, Clone, Copy)]
struct Pose<T> {
    dec: Decoded<T>,
    /// `sin θt`, `cos θt` (G1).
    s_t: T,
    c_t: T,
    /// `sin θlat`, `cos θlat`.
    s_l: T,
    c_l: T,
    /// `S_fo`, `S_ro` (G2).
    front_o: T,
    rear_o: T,
    /// `Ω_o`, `Ω_i` (K5).
    om_o: T,
    om_i: T,
}

/// Both tracks' resultants at one point (MODEL.md R1–R4), with their
/// per-node profiles where wanted (else empty).
struct Tracks<T> {
    outer: TrackForces<T>,
    inner: TrackForces<T>,
    profile_outer: Profile,
    profile_inner: Profile,
}

/// The equilibrium equations at one point, unscaled (MODEL.md §8).
struct Equilibrium<T> {
    /// Eqs. 1–3 (N) and 4–5 (N·cm).
    forces: [T; 5],
    /// Eq. 6b, the pitch moment, N·cm.
    pitch_ncm: T,
    /// `M` (R2), N·cm.
    turning_moment_ncm: T,
    /// `(F_cx, F_cy)` (S3), N; zero where [`Model::has_speed`] is not.
    centrifugal_n: [T; 2],
}

/// The real parts of one evaluation into `det` (its `profiles_wanted`
/// kept), with the profiles of `tracks` and the span deflections of `ws`.
fn fill_detail<T: Scalar>(
    det: &mut Detail,
    pose: &Pose<T>,
    tracks: Tracks<T>,
    eq: &Equilibrium<T>,
    ws: &Workspace,
) {
    let re = |x: T| x.re();
    let dec = &pose.dec;
    let tf = |f: &TrackForces<T>| TrackForces {
        normal_n: f.normal_n.re(),
        thrust_n: f.thrust_n.re(),
        lateral_n: f.lateral_n.re(),
        moment_ncm: f.moment_ncm.re(),
        first_moment_ncm: f.first_moment_ncm.re(),
        compaction_n: f.compaction_n.re(),
    };
    *det = Detail {
        profiles_wanted: det.profiles_wanted,
        decoded: Decoded {
            front_inner_cm: re(dec.front_inner_cm),
            rear_inner_cm: re(dec.rear_inner_cm),
            roll_rad: re(dec.roll_rad),
            drawbar_pull_n: re(dec.drawbar_pull_n),
            outer_slip: re(dec.outer_slip),
            inner_slip: re(dec.inner_slip),
            outer_slip_pow: re(dec.outer_slip_pow),
            inner_slip_pow: re(dec.inner_slip_pow),
            pole_x_cm: re(dec.pole_x_cm),
            speed_cm_s: re(dec.speed_cm_s),
        },
        pitch_rad: re(pose.s_t).atan2(re(pose.c_t)),
        outer: tf(&tracks.outer),
        inner: tf(&tracks.inner),
        outer_front_cm: re(pose.front_o),
        outer_rear_cm: re(pose.rear_o),
        turning_moment_ncm: re(eq.turning_moment_ncm),
        omega_outer_per_cm: re(pose.om_o),
        centrifugal_n: eq.centrifugal_n.map(re),
        deflection_outer_cm: ws.deflection_outer_cm.clone(),
        deflection_inner_cm: ws.deflection_inner_cm.clone(),
        profile_outer: tracks.profile_outer,
        profile_inner: tracks.profile_inner,
    };
}
