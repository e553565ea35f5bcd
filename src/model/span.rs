//! The pressure march of one track span by span (MODEL.md G4, P1–P4): each
//! span's deflection `δ_j` as a root of its own mean pressure, the marches
//! of its nodes that root needs, and the elimination of `δ_j` from the
//! derivatives by the implicit function theorem.

use super::geometry::Span;
use super::node::{March, NodeGuess, node};
use super::soil::LoadHistory;
use super::track::TrackContext;
use crate::dual::{Dual, Scalar};

/// A value with its derivative along the span deflection δ alone.
type D1 = Dual<1>;

/// Derivatives kept per span deflection: along the six unknowns and λ.
pub const SLOPES: usize = super::N_UNKNOWNS + 1;

/// How an evaluation finds the span deflections of one track (MODEL.md G4).
pub struct SpanRoots<'a> {
    /// `None`: each root bracketed from the span's state alone (the
    /// residual is a function of the unknowns). `Some(δ)`: each root by
    /// Newton from the predicted deflection `δ[j]` ([`warm_root`]), the
    /// bracketed search where that fails.
    pub warm: Option<&'a [f64]>,
    /// Receives each span's `dδ_j/d(u, λ)` (zeros where capped and in a
    /// real evaluation).
    pub slopes: &'a mut [[f64; SLOPES]],
}

/// First guesses of each node's static sinkage for the span marches, kept
/// between evaluations: one set per scan point of the span root (δmax/2 and
/// δmax, MODEL.md G4) and one for the root itself. Node roots are unique
/// (P3), so a guess changes only the work done, never the result.
#[derive(Debug, Clone)]
pub struct SinkageGuesses {
    half: Vec<NodeGuess>,
    full: Vec<NodeGuess>,
    root: Vec<NodeGuess>,
}

impl SinkageGuesses {
    /// The number of nodes it has guesses for.
    pub fn nodes(&self) -> usize {
        self.root.len()
    }

    /// No guess yet at any of `nodes` nodes.
    pub fn new(nodes: usize) -> Self {
        SinkageGuesses {
            half: vec![NodeGuess::NONE; nodes],
            full: vec![NodeGuess::NONE; nodes],
            root: vec![NodeGuess::NONE; nodes],
        }
    }

    /// The set of guesses for a march with deflection `delta`.
    fn for_delta(&mut self, delta: f64, dmax: f64) -> &mut [NodeGuess] {
        if dmax > 0.0 && delta == dmax {
            &mut self.full
        } else if dmax > 0.0 && delta == 0.5 * dmax {
            &mut self.half
        } else {
            &mut self.root
        }
    }
}

/// Per node of one track, what every span march reads: the track line
/// `S_line` (G3) and the slip-path increments `dL`, `dT` (J2, P2).
pub(super) struct Paths<T> {
    pub(super) s_line: Vec<T>,
    pub(super) dl: Vec<T>,
    pub(super) dt: Vec<T>,
}

/// Per node of one track, what the march writes: the pressure `p`, the
/// track sinkage `S` (G4) and the slip sinkage `S_sl` (P2, P3).
pub(super) struct Nodes<T> {
    pub(super) p: Vec<T>,
    pub(super) s: Vec<T>,
    pub(super) ssl: Vec<T>,
}

/// The pressure march of one track (MODEL.md G4, P1–P4): its paths and
/// nodes in `T`, their real parts carrying `∂/∂δ` for the span roots, and
/// the soil state at the end of the spans marched so far.
pub(super) struct TrackMarch<'a, T> {
    ctx: &'a TrackContext,
    paths: Paths<T>,
    /// The real parts of `paths`, constants in `D1`.
    paths_d: Paths<D1>,
    /// The nodes in `T`: the march's result.
    pub(super) nodes: Nodes<T>,
    /// What the span roots' marches in `D1` write.
    scratch: Nodes<D1>,
    st: March<T>,
    guesses: &'a mut SinkageGuesses,
    /// Node solves of every span march (the work a solve's budget bounds).
    work_nodes: &'a mut u64,
}

/// One span's deflection root (MODEL.md G4) in progress: the span, its
/// `c = B·l_j/(8·H0)` (so `h(δ) = δ − c·∫p(δ) dx`), the march's state
/// before it, and the last marches `h` made.
struct SpanRoot<'s, T> {
    span: &'s Span,
    c: f64,
    dmax: f64,
    st_re: March<f64>,
    /// The last real march (in `D1`): its δ and end state.
    last: Option<(f64, March<f64>)>,
    /// A march in `T` at the root itself, made when the root iteration
    /// expects it to be the last (see [`deflection_root`]): its δ, end
    /// state and `∫p dx`.
    in_t: Option<(f64, March<T>, T)>,
}

impl<'a, T: Scalar> TrackMarch<'a, T> {
    /// MODEL.md P4: node 0 at the front idler sinkage `S_f`, with
    /// `S_sl,0 = 0` and `p_0 = k1·S_f^n1`.
    pub(super) fn new(
        ctx: &'a TrackContext,
        paths: Paths<T>,
        front_cm: T,
        guesses: &'a mut SinkageGuesses,
        work_nodes: &'a mut u64,
    ) -> Self {
        let n = ctx.grid.len();
        let zero = T::cst(0.0);
        let mut p = vec![zero; n];
        let mut s = vec![zero; n];
        let ssl = vec![zero; n];
        let sf = front_cm;
        let history = LoadHistory::loaded_to(&ctx.soil, sf);
        p[0] = history.p_max_n_per_cm2;
        s[0] = sf;
        let st = March {
            history,
            p_prev: p[0],
            ssl_prev: zero,
            last_increment: 0.0,
        };
        // The span roots march with one derivative, ∂/∂δ (for Newton on h).
        let as_d1 = |v: &[T]| -> Vec<D1> { v.iter().map(|x| D1::cst(x.re())).collect() };
        let paths_d = Paths {
            s_line: as_d1(&paths.s_line),
            dl: as_d1(&paths.dl),
            dt: as_d1(&paths.dt),
        };
        let zero_d = D1::cst(0.0);
        let scratch = Nodes {
            p: vec![zero_d; n],
            s: vec![zero_d; n],
            ssl: vec![zero_d; n],
        };
        TrackMarch {
            ctx,
            paths,
            paths_d,
            nodes: Nodes { p, s, ssl },
            scratch,
            st,
            guesses,
            work_nodes,
        }
    }

    /// MODEL.md G4 for span `j`: its deflection `δ_j` (returned), found
    /// from `warm[j]` where given ([`SpanRoots`]), its nodes marched in `T`
    /// at `δ_j`, and `dδ_j/d(u, λ)` into `slopes` with `δ_j` eliminated
    /// from the nodes' derivatives where it is free.
    pub(super) fn span(
        &mut self,
        j: usize,
        span: &Span,
        warm: Option<&[f64]>,
        slopes: &mut [f64; SLOPES],
    ) -> f64 {
        let dmax = self.ctx.max_deflection_cm;
        let mut root = SpanRoot {
            span,
            c: span.compliance_cm_per_n_per_cm2 / span.length_cm,
            dmax,
            st_re: self.st.re(),
            last: None,
            in_t: None,
        };
        let (delta_val, free) = if dmax <= 0.0 {
            (0.0, false)
        } else {
            let mut h_of =
                |delta: f64, last_expected: bool| self.h(&mut root, delta, last_expected);
            warm.and_then(|pred| warm_root(&mut h_of, dmax, pred[j]))
                .unwrap_or_else(|| deflection_root(&mut h_of, dmax))
        };
        *slopes = [0.0; SLOPES];
        if T::REAL
            && let Some((_, st1)) = root.last.filter(|(d, _)| *d == delta_val)
        {
            self.adopt_real_march(span, &st1);
            return delta_val;
        }
        let (int, delta_free) = self.march_at_root(&root, delta_val, free);
        if delta_free {
            self.eliminate_deflection(span, int * root.c, slopes);
        }
        delta_val
    }

    /// MODEL.md G4: `(h, h′)` of the span root at `δ`, with
    /// `h(δ) = δ − c·∫p(δ) dx`, by a march with `∂/∂δ` from the span's
    /// start; in `T` with δ in the auxiliary direction where the root
    /// iteration expects this to be its last march (`last_expected`).
    #[inline]
    fn h(&mut self, root: &mut SpanRoot<'_, T>, delta: f64, last_expected: bool) -> (f64, f64) {
        let span = root.span;
        let c = root.c;
        *self.work_nodes += (span.last - span.first) as u64;
        if last_expected && !T::REAL {
            let mut st_t = self.st;
            let int = march_span(
                self.ctx,
                span,
                &self.paths,
                T::aux_var(delta),
                &mut st_t,
                &mut self.nodes,
                self.guesses.for_delta(delta, root.dmax),
            );
            root.in_t = Some((delta, st_t, int));
            return (delta - c * int.re(), 1.0 - c * int.aux());
        }
        let mut st1 = March::<D1>::from_re(&root.st_re);
        let zg = self.guesses.for_delta(delta, root.dmax);
        let int = march_span(
            self.ctx,
            span,
            &self.paths_d,
            D1::var(delta, 0),
            &mut st1,
            &mut self.scratch,
            zg,
        );
        root.last = Some((delta, st1.re()));
        (delta - c * int.re, 1.0 - c * int.eps[0])
    }

    /// Plain reals: the span root's last real march, at the root, is the
    /// answer (MODEL.md G4, P3).
    fn adopt_real_march(&mut self, span: &Span, st1: &March<f64>) {
        for m in span.first + 1..=span.last {
            self.nodes.p[m] = T::cst(self.scratch.p[m].re);
            self.nodes.s[m] = T::cst(self.scratch.s[m].re);
            self.nodes.ssl[m] = T::cst(self.scratch.ssl[m].re);
        }
        self.st = March::from_re(st1);
    }

    /// The span's march in `T` at its deflection `delta_val` (MODEL.md G4,
    /// P1–P3), unless the root iteration's last march already was it:
    /// `∫p dx` over the span, and whether δ was in the auxiliary direction
    /// (`free`, not capped).
    fn march_at_root(&mut self, root: &SpanRoot<'_, T>, delta_val: f64, free: bool) -> (T, bool) {
        let dmax = root.dmax;
        match root.in_t.filter(|(d, _, _)| free && *d == delta_val) {
            // The root iteration's last march was already in `T`.
            Some((_, st_t, int)) => {
                self.st = st_t;
                (int, true)
            }
            None => {
                let delta = if free {
                    T::aux_var(delta_val)
                } else {
                    T::cst(delta_val)
                };
                *self.work_nodes += (root.span.last - root.span.first) as u64;
                let int = march_span(
                    self.ctx,
                    root.span,
                    &self.paths,
                    delta,
                    &mut self.st,
                    &mut self.nodes,
                    self.guesses.for_delta(delta_val, dmax),
                );
                (int, free)
            }
        }
    }

    /// MODEL.md G4 by the implicit function theorem: from `g = c·∫p(δ) dx`
    /// in `T` with δ in the auxiliary direction, `dδ` (its slopes into
    /// `slopes`), eliminated from the span's nodes and the march's state.
    fn eliminate_deflection(&mut self, span: &Span, g: T, slopes: &mut [f64; SLOPES]) {
        let dd = T::implicit_aux(g);
        dd.write_derivs(slopes);
        let nodes = &mut self.nodes;
        for m in span.first + 1..=span.last {
            nodes.p[m] = nodes.p[m].eliminate_aux(dd);
            nodes.s[m] = nodes.s[m].eliminate_aux(dd);
            nodes.ssl[m] = nodes.ssl[m].eliminate_aux(dd);
        }
        self.st.eliminate_aux(dd);
    }
}

/// March span `j` with deflection `δ` (MODEL.md G4, P1–P3), writing node
/// pressures, sinkages and slip sinkages; returns `∫p dx` over the span.
fn march_span<T: Scalar>(
    ctx: &TrackContext,
    span: &Span,
    paths: &Paths<T>,
    delta: T,
    st: &mut March<T>,
    nodes: &mut Nodes<T>,
    z_guess: &mut [NodeGuess],
) -> T {
    let g = &ctx.grid;
    let (s_line, dl, dt) = (&paths.s_line[..], &paths.dl[..], &paths.dt[..]);
    let (p, s, ssl) = (&mut nodes.p[..], &mut nodes.s[..], &mut nodes.ssl[..]);
    let mut integral = T::cst(0.0);
    for m in span.first + 1..=span.last {
        let sm = s_line[m] - delta * g.bow[m];
        let p_before = st.p_prev;
        let (pm, sslm, z) = node(&ctx.soil, sm, dl[m], dt[m], st, z_guess[m]);
        z_guess[m] = z;
        integral += (pm + p_before) * (0.5 * (g.x_cm[m - 1] - g.x_cm[m]));
        p[m] = pm;
        s[m] = sm;
        ssl[m] = sslm;
    }
    integral
}

/// MODEL.md G4: the span deflection `δ = min(δmax, c·∫p(δ))`, as a root of
/// `h(δ) = δ − c·∫p(δ)` on `[0, δmax]`, or `δmax` when `h ≤ 0` up to it
/// (capped). `h(δ, last_expected)` returns `(h, h')`; `last_expected` says
/// that the iteration expects this to be its last evaluation (the Newton
/// step to δ was below [`LAST_STEP`], so by quadratic convergence the next
/// one falls below the tolerance), so that the caller can make that march
/// in the type it needs at the root and not march twice. Returns
/// `(δ, free)`, `free` when not capped.
///
/// `h` is not monotone in general: where a node reaches lift-off, pressure
/// and slip sinkage have infinite slopes, and a span can have two roots a
/// few µm apart. So the root is bracketed from the span's state alone, as
/// MODEL.md says: `h(0) = −c·∫p(0) ≤ 0`; `h(δmax/2)` decides the half
/// (`(0, δmax/2]` if positive, else `(δmax/2, δmax]` if `h(δmax) > 0`, else
/// capped); then Newton from the bracket end already evaluated, a
/// bisection wherever a step leaves the bracket. The result depends only
/// on the state of the span, never on an earlier evaluation, so the
/// residual is a function of the unknowns alone (a warm start here made
/// it history-dependent). It stops where the next Newton step would be
/// below 1e-14 (relative to `1 + δmax`).
fn deflection_root(h: &mut impl FnMut(f64, bool) -> (f64, f64), dmax: f64) -> (f64, bool) {
    let half = 0.5 * dmax;
    let (f_half, d_half) = h(half, false);
    let (mut a, mut b, mut x, mut fx, mut dx) = if f_half > 0.0 {
        (0.0, half, half, f_half, d_half)
    } else {
        let (f_full, d_full) = h(dmax, false);
        if f_full <= 0.0 {
            return (dmax, false);
        }
        if f_full < -f_half {
            (half, dmax, dmax, f_full, d_full)
        } else {
            (half, dmax, half, f_half, d_half)
        }
    };
    let scale = 1.0 + dmax;
    let tol = 1e-14 * scale;
    for _ in 0..100 {
        let newton = x - fx / dx;
        let by_newton = dx > 0.0 && newton >= a && newton <= b && newton.is_finite();
        let next = if by_newton { newton } else { 0.5 * (a + b) };
        let last_expected = by_newton && (next - x).abs() <= LAST_STEP * scale;
        x = next;
        (fx, dx) = h(x, last_expected);
        if fx > 0.0 {
            b = x;
        } else {
            a = x;
        }
        // Done when the next Newton step would be below the tolerance.
        if fx.abs() <= 0.1 * tol || b - a <= tol || (dx > 0.0 && fx.abs() <= tol * dx) {
            return (x, true);
        }
    }
    (x, true)
}

/// MODEL.md G4 by Newton from a predicted deflection `start` (the root of
/// the evaluation before moved to first order): the same
/// convergence test as [`deflection_root`], `None` where a step leaves
/// `(0, δmax)` without the cap applying, `h′ ≤ 0`, or 6 steps do not
/// converge. Where the span has one root (the normal case, `p̄` falling as
/// δ grows) this is the root [`deflection_root`] finds, in fewer marches;
/// where it has several it may be another, so a point found with it is
/// confirmed on the bracketed roots (`solver::newton`).
fn warm_root(
    h: &mut impl FnMut(f64, bool) -> (f64, f64),
    dmax: f64,
    start: f64,
) -> Option<(f64, bool)> {
    if start.is_nan() || start <= 0.0 {
        return None;
    }
    let scale = 1.0 + dmax;
    let tol = 1e-14 * scale;
    let mut x = start.min(dmax);
    let (mut fx, mut dx) = h(x, false);
    for _ in 0..6 {
        if dx.is_nan() || dx <= 0.0 {
            return None;
        }
        let next = x - fx / dx;
        if !next.is_finite() || next <= 0.0 {
            return None;
        }
        if next >= dmax {
            if x == dmax {
                return (fx <= 0.0).then_some((dmax, false));
            }
            let (f_full, d_full) = h(dmax, false);
            if f_full <= 0.0 {
                return Some((dmax, false));
            }
            (x, fx, dx) = (dmax, f_full, d_full);
            continue;
        }
        let last_expected = (next - x).abs() <= LAST_STEP * scale;
        x = next;
        (fx, dx) = h(x, last_expected);
        if fx.abs() <= 0.1 * tol || (dx > 0.0 && fx.abs() <= tol * dx) {
            return Some((x, true));
        }
    }
    None
}

/// A Newton step of the span root below this (relative to `1 + δmax`) is
/// expected to be the last but one: with quadratic convergence the step
/// after it is of order its square, below the root's 1e-14 tolerance.
const LAST_STEP: f64 = 1e-6;
