//! The node solve of the pressure march (MODEL.md P1–P3): at each node the
//! pressure `p_m` that makes the static and slip sinkage meet the track,
//! and the soil state the march carries from node to node.

use super::soil::{LoadHistory, pressure_and_slope};
use crate::dual::Scalar;
use crate::params::Soil;

/// Soil state carried along the march (MODEL.md P1, P2).
#[derive(Debug, Clone, Copy)]
pub(super) struct March<T> {
    pub(super) history: LoadHistory<T>,
    pub(super) p_prev: T,
    pub(super) ssl_prev: T,
    /// Last slip-sinkage increment (real), for the next node's first guess.
    pub(super) last_increment: f64,
}

impl<T: Scalar> March<T> {
    /// The real parts.
    pub(super) fn re(&self) -> March<f64> {
        March {
            history: self.history.re(),
            p_prev: self.p_prev.re(),
            ssl_prev: self.ssl_prev.re(),
            last_increment: self.last_increment,
        }
    }

    /// Constants of `T` from real values.
    pub(super) fn from_re(m: &March<f64>) -> Self {
        March {
            history: LoadHistory {
                s_max_cm: T::cst(m.history.s_max_cm),
                p_max_n_per_cm2: T::cst(m.history.p_max_n_per_cm2),
                s_e_cm: T::cst(m.history.s_e_cm),
            },
            p_prev: T::cst(m.p_prev),
            ssl_prev: T::cst(m.ssl_prev),
            last_increment: m.last_increment,
        }
    }

    /// Eliminate the auxiliary direction (the span deflection δ, MODEL.md
    /// G4) with `d = dδ`.
    pub(super) fn eliminate_aux(&mut self, d: T) {
        self.history.s_max_cm = self.history.s_max_cm.eliminate_aux(d);
        self.history.p_max_n_per_cm2 = self.history.p_max_n_per_cm2.eliminate_aux(d);
        self.history.s_e_cm = self.history.s_e_cm.eliminate_aux(d);
        self.p_prev = self.p_prev.eliminate_aux(d);
        self.ssl_prev = self.ssl_prev.eliminate_aux(d);
    }
}

/// Slip-sinkage increment of one section (MODEL.md P2) for mean pressure
/// `p̄`: `dL·p̄^c1L + dT·p̄^c1T`, with `dL = c0L·Δ(J_L^c2L)`, `dT = c0T·Δ(J_T^c2T)`.
#[inline]
fn slip_increment<T: Scalar>(soil: &Soil, pbar: T, dl: T, dt: T) -> T {
    dl * pbar.powf(soil.slip_sinkage_long.c1) + dt * pbar.powf(soil.slip_sinkage_lat.c1)
}

/// What a node solve leaves for the next solve of the same node (MODEL.md
/// P3), for its first guess: the root `z` (NaN for none, or where the node
/// lifted off), the sinkage available there, `S − S_sl,m−1`, the slope
/// `f' = df/dz` at the root, and what the slip-sinkage increment depends
/// on. The next guess is `z − Δf/f'`, with `Δf` the change of `f` at `z`
/// to first order in what changed since (the track sinkage, the slip
/// sinkage and pressure before the node, the slip-path increments): on the
/// figure set 1.7 evaluations a node solve instead of 2.2.
#[derive(Debug, Clone, Copy)]
pub struct NodeGuess {
    z: f64,
    avail_cm: f64,
    slope: f64,
    /// `p_m−1`, the slip-path increments `ΔJ` (P2) and, at the root,
    /// `p̄^c1L`, `p̄^c1T` and `dΔS_sl/dp̄`: the increment's change to first order.
    p_prev: f64,
    dl: f64,
    dt: f64,
    a: f64,
    b: f64,
    dinc: f64,
}

impl NodeGuess {
    /// No guess: the node has not been solved, or it lifted off.
    pub(super) const NONE: NodeGuess = NodeGuess {
        z: f64::NAN,
        avail_cm: f64::NAN,
        slope: f64::NAN,
        p_prev: f64::NAN,
        dl: f64::NAN,
        dt: f64::NAN,
        a: f64::NAN,
        b: f64::NAN,
        dinc: f64::NAN,
    };
}

/// One evaluation of a node's equation (MODEL.md P3) at static sinkage
/// `z`: `f`, `f' = df/dz`, `p` and `dp/dz` (P1), the slip-sinkage increment
/// `ΔS_sl` and `dΔS_sl/dp̄` (P2), and the powers `a = p̄^c1L`, `b = p̄^c1T`.
#[derive(Debug, Clone, Copy)]
struct NodeEval {
    z: f64,
    f: f64,
    df: f64,
    p: f64,
    dp: f64,
    inc: f64,
    dinc: f64,
    a: f64,
    b: f64,
}

/// Where the bracketed Newton method of [`NodeEquation::root`] stopped:
/// the static sinkage `z`, the last evaluation, and `p` and `ΔS_sl` at `z`
/// (moved to first order past the last evaluation by the last step).
struct NodeRoot {
    z: f64,
    last: NodeEval,
    p: f64,
    inc: f64,
}

/// The real parts one node's equation (MODEL.md P3) is solved on:
/// `f(z) = z + S_sl,m−1 + ΔS_sl(p̄(z)) − S`, increasing in the static
/// sinkage `z`, bracketed by `[s_e, S − S_sl,m−1]`.
struct NodeEquation<'a> {
    soil: &'a Soil,
    /// The load history before the node (P1).
    h: LoadHistory<f64>,
    /// The track sinkage `S(x_m)` (G3, G4).
    s: f64,
    p_prev: f64,
    ssl_prev: f64,
    /// The slip-path increments `dL`, `dT` (P2).
    dl: f64,
    dt: f64,
    /// `c1L`, `c1T` (P2).
    c1l: f64,
    c1t: f64,
    /// The bracket's ends: `s_e` (where `p = 0`) and `S − S_sl,m−1`.
    lo0: f64,
    hi0: f64,
}

impl<'a> NodeEquation<'a> {
    /// The equation at one node from the march's state before it.
    #[inline]
    fn new<T: Scalar>(soil: &'a Soil, sinkage_cm: T, dl: T, dt: T, st: &March<T>) -> Self {
        let h = st.history.re();
        let (s, p_prev, ssl_prev, dl_r, dt_r) = (
            sinkage_cm.re(),
            st.p_prev.re(),
            st.ssl_prev.re(),
            dl.re(),
            dt.re(),
        );
        let (c1l, c1t) = (soil.slip_sinkage_long.c1, soil.slip_sinkage_lat.c1);
        NodeEquation {
            soil,
            h,
            s,
            p_prev,
            ssl_prev,
            dl: dl_r,
            dt: dt_r,
            c1l,
            c1t,
            lo0: h.s_e_cm,
            hi0: s - ssl_prev,
        }
    }

    /// `f(z)` and what it is made of (P1, P2, P3); powers as exp/ln so
    /// `p̄^c1L` and `p̄^c1T` share `ln p̄`.
    #[inline]
    fn eval(&self, z: f64) -> NodeEval {
        let (p, dp) = pressure_and_slope(self.soil, &self.h, z);
        let pbar = 0.5 * (p + self.p_prev);
        let (a, b) = if pbar > 0.0 {
            let l = pbar.ln();
            ((self.c1l * l).exp(), (self.c1t * l).exp())
        } else {
            (0.0, 0.0)
        };
        let (inc, dinc) = if pbar > 0.0 {
            (
                self.dl * a + self.dt * b,
                (self.dl * self.c1l * a + self.dt * self.c1t * b) / pbar,
            )
        } else {
            (0.0, 0.0)
        };
        NodeEval {
            z,
            f: z + self.ssl_prev + inc - self.s,
            df: 1.0 + 0.5 * dinc * dp,
            p,
            dp,
            inc,
            dinc,
            a,
            b,
        }
    }

    /// Which branch of P1 a static sinkage is on (virgin 2, unloading 1,
    /// lifted 0).
    #[inline]
    fn branch(&self, z: f64) -> u8 {
        if z >= self.h.s_max_cm {
            2
        } else if z > self.h.s_e_cm {
            1
        } else {
            0
        }
    }

    /// What this solve leaves for the node's next one, with root `z` and
    /// last evaluation `e`.
    #[inline]
    fn guess_after(&self, z: f64, e: &NodeEval) -> NodeGuess {
        NodeGuess {
            z,
            avail_cm: self.hi0,
            slope: e.df,
            p_prev: self.p_prev,
            dl: self.dl,
            dt: self.dt,
            a: e.a,
            b: e.b,
            dinc: e.dinc,
        }
    }

    /// First guess: from this node's root at the previous march of the span
    /// (the root is unique, so a guess only changes the work, never the
    /// answer), else the track sinkage less the previous increment.
    #[inline]
    fn first_guess(&self, hint: &NodeGuess, last_increment: f64) -> f64 {
        if hint.z.is_finite() {
            // f at the old root, to first order in what changed since.
            let df_moved = -(self.hi0 - hint.avail_cm)
                + (self.dl - hint.dl) * hint.a
                + (self.dt - hint.dt) * hint.b
                + 0.5 * hint.dinc * (self.p_prev - hint.p_prev);
            hint.z - df_moved / hint.slope
        } else {
            self.s - self.ssl_prev - last_increment
        }
    }

    /// The root of `f` by a bracketed Newton method from `z0`, `first` its
    /// evaluation there, to full precision on real parts (P3). Always
    /// inlined into the march: left to the compiler (it was not inlined),
    /// a curve took 5.5 % more instructions than with the node solve
    /// written inline (callgrind, 243 → 257 M; with this, 244 M).
    #[inline(always)]
    fn root(&self, z0: f64, first: NodeEval) -> NodeRoot {
        let h = &self.h;
        let s = self.s;
        let (mut lo, mut hi) = (self.lo0, self.hi0);
        let mut z = z0;
        // The last evaluation (the dual step starts from it), and the
        // values at z (moved to first order past it by the last step).
        let mut last = first;
        let (mut f, mut df, mut p_z, mut inc_z, mut dp_z, mut dinc_z) =
            (first.f, first.df, first.p, first.inc, first.dp, first.dinc);
        for _ in 0..100 {
            if f < 0.0 {
                lo = z;
            } else {
                hi = z;
            }
            if f.abs() <= 1e-15 * (1.0 + s.abs()) {
                break;
            }
            let dz = -f / df;
            let next = z + dz;
            if next > lo && next < hi && next.is_finite() && dz.abs() <= 1e-9 * (1.0 + z.abs()) {
                // Quadratic convergence: after this step the error is O(dz²), so
                // p and ΔS_sl are updated to first order on the same branch.
                // Only far from the singular points of the power laws (z = 0 on
                // virgin loading, z = s_e on unloading), relative to the step.
                let scale = if z >= h.s_max_cm {
                    z.abs()
                } else {
                    (z - h.s_e_cm).abs()
                };
                if self.branch(next) == self.branch(z) && dz.abs() <= 1e-7 * scale {
                    p_z += dp_z * dz;
                    inc_z += 0.5 * dinc_z * dp_z * dz;
                    z = next;
                    break;
                }
                // Near a singular point of the power laws Newton converges only
                // linearly, so an error of about this step's size would remain,
                // and it would depend on the first guess: stopping here made the
                // residual jump by ~1e-9 between points 1e-7 apart, and by 1.6e-6
                // at K = 3.2, i_o = 0.88 (test `residuals_are_smooth_next_to_a_
                // solution`). Iterate on to the tolerance instead.
            }
            let next = if next > lo && next < hi && next.is_finite() {
                next
            } else {
                0.5 * (lo + hi)
            };
            if hi - lo <= 1e-15 * (1.0 + z.abs()) {
                break;
            }
            z = next;
            last = self.eval(z);
            (f, df, p_z, inc_z, dp_z, dinc_z) =
                (last.f, last.df, last.p, last.inc, last.dp, last.dinc);
        }
        NodeRoot {
            z,
            last,
            p: p_z,
            inc: inc_z,
        }
    }
}

/// MODEL.md P3 at one node: solve `S(x_m) = s(p_m) + S_sl,m` for the static
/// sinkage `z` (equivalently `p_m`), with lift-off `p_m = 0` when even zero
/// pressure leaves the soil above the track. Iterates on real parts with a
/// bracketed Newton method, then takes one Newton step in `T` so that the
/// derivatives follow by the implicit function theorem.
///
/// `hint` is what the node's previous solve left for a first guess.
/// Returns `(p_m, S_sl,m)` and this solve's [`NodeGuess`], and advances the
/// march.
#[inline]
pub(super) fn node<T: Scalar>(
    soil: &Soil,
    sinkage_cm: T,
    dl: T,
    dt: T,
    st: &mut March<T>,
    hint: NodeGuess,
) -> (T, T, NodeGuess) {
    let eq = NodeEquation::new(soil, sinkage_cm, dl, dt, st);
    let guess = eq.first_guess(&hint, st.last_increment);
    let z0 = guess.clamp(eq.lo0, eq.hi0.max(eq.lo0));
    // Lift-off test (f at z = s_e, where p = 0) only when the first guess
    // does not already lie below the root.
    let first = eq.eval(z0);
    if first.f >= 0.0 && (z0 <= eq.lo0 || eq.eval(eq.lo0).f >= 0.0) {
        return lift_off(soil, dl, dt, st, eq.ssl_prev);
    }
    let root = eq.root(z0, first);
    if T::REAL {
        return real_node(&eq, &root, st);
    }
    dual_node(&eq, &root, sinkage_cm, dl, dt, st)
}

/// MODEL.md P3 where the track is above the (rebounded) soil: `p_m = 0`,
/// and the slip sinkage grows under the mean pressure `p_m−1/2` (P2).
#[inline]
fn lift_off<T: Scalar>(
    soil: &Soil,
    dl: T,
    dt: T,
    st: &mut March<T>,
    ssl_prev: f64,
) -> (T, T, NodeGuess) {
    let p = T::cst(0.0);
    let ssl = st.ssl_prev + slip_increment(soil, st.p_prev * 0.5, dl, dt);
    st.last_increment = ssl.re() - ssl_prev;
    st.p_prev = p;
    st.ssl_prev = ssl;
    (p, ssl, NodeGuess::NONE)
}

/// MODEL.md P3 in plain reals: the converged values are the answer, and
/// the load history follows virgin loading past its maximum (P1).
#[inline]
fn real_node<T: Scalar>(
    eq: &NodeEquation<'_>,
    root: &NodeRoot,
    st: &mut March<T>,
) -> (T, T, NodeGuess) {
    let z = root.z;
    let p = T::cst(root.p);
    let ssl = T::cst(eq.ssl_prev + root.inc);
    if z > eq.h.s_max_cm {
        // Virgin loading to z (P1), with the pressure already known.
        st.history = LoadHistory::loaded_with(eq.soil, T::cst(z), p);
    }
    st.last_increment = root.inc;
    st.p_prev = p;
    st.ssl_prev = ssl;
    (p, ssl, eq.guess_after(z, &root.last))
}

/// MODEL.md P3 in `T`: one Newton step from the last evaluation (implicit
/// derivatives), built from its real values and partial derivatives so
/// that no power is evaluated in `T`, nor any evaluated again: its real
/// part is the step the loop took last (or a zero step where it converged
/// there). The load history follows virgin loading past its maximum (P1).
#[inline]
fn dual_node<T: Scalar>(
    eq: &NodeEquation<'_>,
    root: &NodeRoot,
    sinkage_cm: T,
    dl: T,
    dt: T,
    st: &mut March<T>,
) -> (T, T, NodeGuess) {
    let h = &eq.h;
    let z = root.z;
    let NodeEval {
        z: z_e,
        df,
        p,
        dp,
        dinc: dinc_dpbar,
        a,
        b,
        ..
    } = root.last;
    let pbar = 0.5 * (p + eq.p_prev);
    let virgin = z_e >= h.s_max_cm;
    let p0 = pressure_at_fixed_sinkage(eq, virgin, z_e, p, st);
    let pbar0 = (p0 + st.p_prev) * 0.5;
    let inc0 = dl * a + dt * b + (pbar0 - pbar) * dinc_dpbar;
    let f_t = st.ssl_prev + inc0 - sinkage_cm + z_e;
    let dz = -(f_t / df);
    let p_t = p0 + dz * dp;
    let ssl = st.ssl_prev + inc0 + (p_t - p0) * (0.5 * dinc_dpbar);
    if virgin && z > h.s_max_cm {
        reload_history(eq.soil, z_e, p, dz, p_t, st);
    }
    st.last_increment = ssl.re() - eq.ssl_prev;
    st.p_prev = p_t;
    st.ssl_prev = ssl;
    (p_t, ssl, eq.guess_after(z, &root.last))
}

/// MODEL.md P1: the pressure `p` at the fixed static sinkage `z_e` as a
/// function of the load history before the node, to first order (only the
/// unloading branch depends on it).
#[inline]
fn pressure_at_fixed_sinkage<T: Scalar>(
    eq: &NodeEquation<'_>,
    virgin: bool,
    z_e: f64,
    p: f64,
    st: &March<T>,
) -> T {
    let h = &eq.h;
    if virgin || p == 0.0 {
        T::cst(p)
    } else {
        let span = h.s_max_cm - h.s_e_cm;
        let d_pmax = p / h.p_max_n_per_cm2;
        let d_se = eq.soil.n2 * p * (z_e - h.s_max_cm) / ((z_e - h.s_e_cm) * span);
        let d_smax = -eq.soil.n2 * p / span;
        T::cst(p)
            + (st.history.p_max_n_per_cm2 - h.p_max_n_per_cm2) * d_pmax
            + (st.history.s_e_cm - h.s_e_cm) * d_se
            + (st.history.s_max_cm - h.s_max_cm) * d_smax
    }
}

/// MODEL.md P1: reloaded past the previous maximum, the load history
/// follows virgin loading to `z_e + dz` with pressure `p_t`.
#[inline]
fn reload_history<T: Scalar>(soil: &Soil, z_e: f64, p: f64, dz: T, p_t: T, st: &mut March<T>) {
    let z_t = dz + z_e;
    let rebound = (p / soil.k2).powf(1.0 / soil.n2);
    let s_e = z_e - rebound;
    st.history = LoadHistory {
        s_max_cm: z_t,
        p_max_n_per_cm2: p_t,
        s_e_cm: if s_e > 0.0 {
            z_t - (T::cst(rebound) + (p_t - p) * (rebound / (soil.n2 * p)))
        } else {
            T::cst(0.0)
        },
    };
}
