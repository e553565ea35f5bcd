//! One track: slip paths (MODEL.md §5), the pressure march with
//! unloading–reloading, slip sinkage and span deflection (§4 G4, §6; its
//! spans in `model::span`, its nodes in `model::node`), and stresses and
//! resultants (§7).

use super::geometry::{Grid, line_sinkage};
use super::soil::{mobilisation, shear_strength};
use super::span::{Nodes, Paths, TrackMarch};
use crate::dual::Scalar;
use crate::params::{Soil, Vehicle};
use crate::solution::Profile;

pub use super::node::NodeGuess;
pub use super::span::{SLOPES, SinkageGuesses, SpanRoots};

/// What the march of one track needs that does not change between
/// residual evaluations.
#[derive(Debug, Clone)]
pub struct TrackContext {
    pub soil: Soil,
    pub width_cm: f64,
    pub length_cm: f64,
    pub max_deflection_cm: f64,
    pub grid: Grid,
    /// `(x_f − x_m)^c2L`, so that `J_L^c2L = |i|^c2L·(x_f − x_m)^c2L` (J2).
    pub travel_pow_c2l: Vec<f64>,
    /// Bulldozing coefficients `(½γN_φ, 2c√N_φ)` (T2).
    pub bulldozing: (f64, f64),
}

impl TrackContext {
    pub fn new(vehicle: &Vehicle, soil: &Soil, sections: usize) -> Self {
        let grid = Grid::new(vehicle, sections);
        let travel_pow_c2l = grid
            .travel_cm
            .iter()
            .map(|t| t.powf(soil.slip_sinkage_long.c2))
            .collect();
        TrackContext {
            soil: *soil,
            width_cm: vehicle.track_width_cm,
            length_cm: vehicle.contact_length_cm,
            max_deflection_cm: vehicle.max_track_deflection_cm,
            bulldozing: super::soil::bulldozing_coefficients(soil),
            grid,
            travel_pow_c2l,
        }
    }
}

/// The state of one track that the equilibrium unknowns fix.
#[derive(Debug, Clone, Copy)]
pub struct TrackState<T> {
    /// `S_f`, sinkage at the front idler, cm.
    pub front_cm: T,
    /// `S_r`, sinkage at the rear sprocket, cm.
    pub rear_cm: T,
    /// `i_k`.
    pub slip: T,
    /// `|i_k|^c2L` (passed in so the solver can use it as its unknown).
    pub slip_pow_c2l: T,
    /// `Ω_k = ω/V_tk`, 1/cm (K5).
    pub omega_per_cm: T,
    /// `x_p`, cm.
    pub pole_x_cm: T,
}

/// Resultants of one track (MODEL.md R1–R4).
#[derive(Debug, Clone, Copy, Default)]
pub struct TrackForces<T> {
    /// `P = B∫p dx`, N.
    pub normal_n: T,
    /// `T3 = B∫τ_x dx`, N.
    pub thrust_n: T,
    /// `F = B∫τ_y dx + ∫q_b,y dx`, N.
    pub lateral_n: T,
    /// This track's part of `M` (R2), N·cm.
    pub moment_ncm: T,
    /// `B∫p·x dx`, N·cm (so `e = −first_moment/(D·P)`, R3).
    pub first_moment_ncm: T,
    /// `T2`, N (R4).
    pub compaction_n: T,
}

/// `g(u) = u·|u|/2` of MODEL.md J2.
#[inline]
fn half_signed_square<T: Scalar>(u: T) -> T {
    u * u.abs() * 0.5
}

/// The rotation terms of MODEL.md J1: `(sin φ/φ, 1 − sin φ/φ, 1 − cos φ,
/// (1 − cos φ)/φ)`, accurate for small φ.
#[inline]
fn rotation_terms<T: Scalar>(phi: T) -> (T, T, T, T) {
    if phi.re().abs() < 1e-2 {
        let p2 = phi * phi;
        // Taylor series; truncation below 1e-20 for |φ| < 0.01.
        let omsinc = p2 * (-(p2 * (-(p2 / 5040.0) + 1.0 / 120.0)) + 1.0 / 6.0);
        let vers = p2 * (-(p2 * (-(p2 / 720.0) + 1.0 / 24.0)) + 0.5);
        let vers_over = phi * (-(p2 * (-(p2 / 720.0) + 1.0 / 24.0)) + 0.5);
        (-omsinc + 1.0, omsinc, vers, vers_over)
    } else {
        let sinc = phi.sin() / phi;
        let half = (phi * 0.5).sin();
        let vers = half * half * 2.0;
        (sinc, -sinc + 1.0, vers, vers / phi)
    }
}

/// Evaluate one track (MODEL.md §5–§7): slip paths, the pressure march with
/// span deflections, stresses and resultants.
///
/// `deflections` receives the span deflections `δ_j` (G4); `guesses` holds
/// first guesses of the node solves, read and updated; `work_nodes` counts
/// the node solves of every span march (the work a solve's budget bounds). `profile`, if given,
/// is filled with the per-node values (real parts).
#[allow(clippy::too_many_arguments)]
pub fn evaluate_track<T: Scalar>(
    ctx: &TrackContext,
    state: &TrackState<T>,
    deflections: &mut [f64],
    spans: SpanRoots<'_>,
    guesses: &mut SinkageGuesses,
    work_nodes: &mut u64,
    profile: Option<&mut Profile>,
) -> TrackForces<T> {
    let SpanRoots { warm, slopes } = spans;
    let paths = slip_paths(ctx, state);
    // Node 0 (P4), then span by span (G4, P1–P3).
    let mut march = TrackMarch::new(ctx, paths, state.front_cm, guesses, work_nodes);
    for (j, span) in ctx.grid.spans.iter().enumerate() {
        deflections[j] = march.span(j, span, warm, &mut slopes[j]);
    }
    resultants(ctx, state, &march.nodes, profile)
}

/// MODEL.md G3, J2, P2: per node, the track line `S_line(x_m)` through the
/// idler and sprocket bottoms and the slip-path increments
/// `dL = c0L·Δ(J_L^c2L)`, `dT = c0T·Δ(J_T^c2T)` from the node before.
fn slip_paths<T: Scalar>(ctx: &TrackContext, state: &TrackState<T>) -> Paths<T> {
    let g = &ctx.grid;
    let soil = &ctx.soil;
    let n = g.len();
    let d = ctx.length_cm;
    let xf = 0.5 * d;
    let zero = T::cst(0.0);
    let mut s_line = Vec::with_capacity(n);
    let mut dl = Vec::with_capacity(n);
    let mut dt = Vec::with_capacity(n);
    let g_front = half_signed_square(-state.pole_x_cm + xf);
    let (c0l, c0t, c2t) = (
        soil.slip_sinkage_long.c0,
        soil.slip_sinkage_lat.c0,
        soil.slip_sinkage_lat.c2,
    );
    let (mut jl_prev, mut jt_prev) = (zero, zero);
    for m in 0..n {
        s_line.push(line_sinkage(
            state.front_cm,
            state.rear_cm,
            g.travel_cm[m],
            d,
        ));
        let jl = state.slip_pow_c2l * ctx.travel_pow_c2l[m];
        let jt_path =
            state.omega_per_cm * (g_front - half_signed_square(-state.pole_x_cm + g.x_cm[m]));
        let jt = jt_path.powf(c2t);
        dl.push((jl - jl_prev) * c0l);
        dt.push((jt - jt_prev) * c0t);
        jl_prev = jl;
        jt_prev = jt;
    }
    Paths { s_line, dl, dt }
}

/// MODEL.md J1: the shear displacement `|j|` of the element at travel
/// `x_f − x` (`u = x_f − x_p`), rewritten with `ρ_k·φ = (1 − i_k)(x_f − x)`
/// so it stays exact as Ω → 0.
#[inline]
fn shear_displacement<T: Scalar>(state: &TrackState<T>, u: T, one_minus_i: T, travel: f64) -> T {
    let phi = state.omega_per_cm * travel;
    let (sinc, omsinc, vers, vers_over) = rotation_terms(phi);
    let jx = -((state.slip * sinc + omsinc) * travel) + u * vers;
    let jy = -(one_minus_i * vers_over * travel) + u * (sinc * phi);
    let j2 = jx * jx + jy * jy;
    if j2.re() > 0.0 {
        j2.sqrt()
    } else {
        T::cst(0.0)
    }
}

/// MODEL.md T1, T2 at one node: the shear stresses `(τ_x, τ_y)` and the
/// bulldozing `q_b,y`, for pressure `pm`, sinkage `sm`, shear displacement
/// `j` and sliding velocity `(vx, vy)` (K6); all zero where it does not
/// slide.
#[inline]
fn stresses<T: Scalar>(ctx: &TrackContext, pm: T, sm: T, j: T, vx: T, vy: T) -> (T, T, T) {
    let soil = &ctx.soil;
    let (a2, a1) = ctx.bulldozing;
    let zero = T::cst(0.0);
    let v2 = vx * vx + vy * vy;
    if v2.re() > 0.0 {
        let v = v2.sqrt();
        let (cx, sy) = (vx / v, vy / v);
        // One lateral mobilisation for the shear and the bulldozing.
        let mob_lat = mobilisation(&soil.shear_lat, j);
        let (tx, ty) = if pm.re() > 0.0 {
            // Choice (departs from T1 as written): no shear where the track
            // has lifted off (p = 0), even with cohesion mc > 0: there is no
            // contact to carry it. For mc > 0 this makes the residual jump
            // by ~mc·B·(section length) when a node lifts off or lands.
            let mob_long = mobilisation(&soil.shear_long, j);
            (
                -(shear_strength(&soil.shear_long, pm, mob_long) * cx),
                -(shear_strength(&soil.shear_lat, pm, mob_lat) * sy),
            )
        } else {
            (zero, zero)
        };
        let qb = if sm.re() > 0.0 && (a1 > 0.0 || a2 > 0.0) {
            -((sm * a2 + a1) * sm * mob_lat * sy)
        } else {
            zero
        };
        (tx, ty, qb)
    } else {
        (zero, zero, zero)
    }
}

/// MODEL.md R1–R4: the resultants of one track from its marched nodes,
/// with the stresses at each node (J1, K6, T1, T2); `profile`, if given,
/// receives the per-node values (real parts).
fn resultants<T: Scalar>(
    ctx: &TrackContext,
    state: &TrackState<T>,
    nodes: &Nodes<T>,
    profile: Option<&mut Profile>,
) -> TrackForces<T> {
    let g = &ctx.grid;
    let soil = &ctx.soil;
    let (p, s, ssl) = (&nodes.p[..], &nodes.s[..], &nodes.ssl[..]);
    let n = g.len();
    let xf = 0.5 * ctx.length_cm;
    let zero = T::cst(0.0);
    let b = ctx.width_cm;
    let xp = state.pole_x_cm;
    let u = -xp + xf;
    let one_minus_i = -state.slip + 1.0;
    let mut out = TrackForces {
        normal_n: zero,
        thrust_n: zero,
        lateral_n: zero,
        moment_ncm: zero,
        first_moment_ncm: zero,
        compaction_n: super::soil::compaction_resistance_n(soil, b, state.front_cm),
    };
    let mut prof = profile;
    if let Some(pr) = prof.as_deref_mut() {
        *pr = Profile::default();
    }
    for m in 0..n {
        let x = g.x_cm[m];
        let w = g.weight_cm[m];
        let pm = p[m];
        let j = shear_displacement(state, u, one_minus_i, g.travel_cm[m]);
        let (vx, vy) = super::kinematics::sliding_velocity(state.slip, state.omega_per_cm, x, xp);
        let (tx, ty, qb) = stresses(ctx, pm, s[m], j, vx, vy);
        let lat = ty * b + qb;
        out.normal_n += pm * (b * w);
        out.thrust_n += tx * (b * w);
        out.lateral_n += lat * w;
        out.moment_ncm -= lat * (-xp + x) * w;
        out.first_moment_ncm += pm * (b * w * x);
        if let Some(pr) = prof.as_deref_mut() {
            pr.x_cm.push(x);
            pr.sinkage_cm.push(s[m].re());
            pr.pressure_n_per_cm2.push(pm.re());
            pr.slip_sinkage_cm.push(ssl[m].re());
            pr.shear_displacement_cm.push(j.re());
            pr.shear_x_n_per_cm2.push(tx.re());
            pr.shear_y_n_per_cm2.push(ty.re());
        }
    }
    out
}
