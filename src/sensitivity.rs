//! Sensitivities of a solved operating point to every numeric input of its
//! preset: `dy/dp` of the main outputs `y` (T4 — or `i_o` when the drawbar
//! pull is given —, `i_i`, R, M, `x_p`, pitch, roll and the four sinkages)
//! and the elasticities `(p/y)·dy/dp`.
//!
//! # Method
//!
//! At a solved point the unknowns `u` satisfy `F(u, p) = 0`, so by the
//! implicit function theorem `du/dp = −F_u⁻¹·F_p` and the outputs
//! `y = g(u, p)` move by `dy/dp = g_u·du/dp + g_p`.
//!
//! - `F_u` is exact: one dual-number evaluation of the model
//!   ([`crate::model::Jet`], as `solver::linearise` builds Newton's
//!   Jacobian), with the span-deflection roots (G4) and the node roots (P3)
//!   carried through by the implicit function theorem inside the model. The
//!   same evaluation gives `g_u` exactly ([`outputs`] is generic over the
//!   number type; M comes from [`crate::model::Evaluation::turning_moment_ncm`])
//!   and, for the given quantity λ (`operation.mode.OuterSlip` /
//!   `operation.mode.DrawbarPull`), `F_λ` and `g_λ` exactly.
//! - `F_p` and `g_p` of every other input are **central differences of the
//!   residual and output evaluation at fixed unknowns `u`** — not of
//!   re-solves: the input is set on the raw preset (file units, so degrees
//!   for angles), validated like a preset file ([`Preset::try_from`]), and
//!   the model evaluated at the same `u`. An evaluation at fixed `u` solves
//!   its inner roots afresh (each span root by Newton to 1e-14 from the
//!   base evaluation's bracketed root, so on the same branch; node roots
//!   to full precision), so the differences include how they move with
//!   `p`. Starting the span roots from the base root rather than
//!   bracketing them halves an evaluation's cost (8.6 → 4.3 ms for the
//!   model bulldozer's 38 inputs).
//!
//! Why differences and not dual numbers in the parameters: the parameters
//! are plain `f64` in [`crate::params`] and in the model's precomputed
//! context (grid, bulldozing coefficients, `(x_f − x)^c2L`); making them
//! generic would touch every module of the model for accuracy nobody can
//! use. A central difference of an evaluation at fixed `u` costs two real
//! evaluations (≈ 70 µs each natively), has truncation error `O(h²)` and
//! rounding error `O(ε/h)` relative to the scale of the residuals; with
//! the step rule below both are ≈ 1e-10 relative, six orders of magnitude
//! below the 1e-4 the tests ask for and far below the model's own
//! discretisation error (≈ 1 % between n = 100 and 400, MODEL.md §10).
//!
//! **Step rule** ([`step`]): `h = ε^(1/3)·max(|p|, 0.1)` in file units. `ε^(1/3)`
//! balances the two errors of a central difference (truncation `h²·f'''/6`,
//! rounding `ε·|f|/h`) for a function whose scale of variation is `|p|`;
//! the floor 0.1 (file units) is for inputs that are zero in a preset
//! (cohesions in N/cm², `x_g` in cm, `α` in degrees), each of which
//! varies on a scale well above 0.1 of its unit. Where `p − h` (or `p + h`)
//! is not a valid input (a parameter at the end of its range: a cohesion
//! of 0, `δmax = 0`) the one-sided second-order difference
//! `(−3f(p) + 4f(p ± h) − f(p ± 2h))/(±2h)` is used instead (also two
//! evaluations).
//!
//! Inputs that only draw the vehicle (idler, sprocket and road-roller
//! radii) are listed with derivative 0, not evaluated ([`DRAWING_ONLY`]).
//! Straight running (K = 1) has no derivative in K (the model switches
//! equations there): those are NaN (JSON `null`), as is every derivative of
//! the infinite turning radius.
//!
//! Non-smooth points: lift-off (`p = 0`) and the switch between the
//! loading and unloading branches make the residual piecewise smooth; where
//! a node switches within `±h` the central difference gives the mean of the
//! two one-sided slopes, which is what a curve's slope through the point
//! shows too. The point itself must have converged (a point that did not
//! has no numbers and so no sensitivities).

use nalgebra::SVector;

use crate::dual::{Dual, Scalar};
use crate::inputs;
use crate::model::{Given, Jet, LAMBDA, Model, N_UNKNOWNS, Workspace, geometry};
use crate::output::{self, Output, Side};
use crate::preset::{Preset, RawPreset};
use crate::solution::OperatingPoint;
use crate::solver::{self, Vector};

/// Number of main outputs ([`main_outputs`]).
pub const N_OUTPUTS: usize = 11;

/// The relative step `ε^(1/3)` of the central differences (see the module
/// docs).
pub const REL_STEP: f64 = 6.055_454_452_393_343e-6;

/// Floor of the step's scale, in file units (see the module docs).
pub const STEP_FLOOR: f64 = 0.1;

/// Inputs that only draw the vehicle: derivative 0, not evaluated.
pub const DRAWING_ONLY: &[&str] = &[
    "vehicle.idler_radius_cm",
    "vehicle.sprocket_radius_cm",
    "vehicle.road_roller_radius_cm",
];

/// The difference step of an input of value `p` (file units).
pub fn step(p: f64) -> f64 {
    REL_STEP * p.abs().max(STEP_FLOOR)
}

/// One numeric input of a preset.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// The dotted path of the preset file, as the validation errors name
    /// it: `soil.k1`, `vehicle.road_roller_x_cm[1]`, `operation.mode.OuterSlip`.
    pub name: String,
    /// Its value in file units (degrees for angles).
    pub value: f64,
    /// Its unit in file units ("" dimensionless).
    pub unit: &'static str,
}

impl Parameter {
    /// Whether it only draws the vehicle ([`DRAWING_ONLY`]).
    pub fn drawing_only(&self) -> bool {
        DRAWING_ONLY.contains(&self.name.as_str())
    }
    /// Whether the model is even in it and it is 0, so that every
    /// derivative in it is 0 exactly: the outer track's speed at rest
    /// (MODEL.md S1–S4: the centrifugal force goes with ω² = (Ω_o·V_to)²).
    /// A difference there, one-sided (a speed is ≥ 0) with the step's
    /// floor, is the re-solves' noise over a step of 6e-7 cm/s.
    pub fn even_at_zero(&self) -> bool {
        self.name == "operation.outer_track_speed_cm_s" && self.value == 0.0
    }
    /// Whether it is the given quantity λ of the operation.
    pub fn is_given(&self) -> bool {
        self.name.starts_with("operation.mode.")
    }
}

/// Every numeric input of `raw`, in file order: a value per row of
/// [`inputs::INPUTS`] (the given quantity as `operation.mode.OuterSlip` or
/// `operation.mode.DrawbarPull`, arrays element by element:
/// `vehicle.road_roller_x_cm[1]`), with its row's unit; the grid's
/// `operation.sections` is not a row. A new row is a parameter without a
/// change here.
pub fn parameters(raw: &RawPreset) -> Vec<Parameter> {
    inputs::INPUTS
        .iter()
        .flat_map(|input| {
            input.values(raw).map(|(index, value)| Parameter {
                name: input.name(index),
                value,
                unit: input.unit,
            })
        })
        .collect()
}

/// The input at `path` ([`Parameter::name`]) set to `value` (file units),
/// unvalidated; `Err` names an unknown path.
pub fn set_parameter(raw: &RawPreset, path: &str, value: f64) -> Result<RawPreset, String> {
    inputs::set(raw, path, value).ok_or_else(|| format!("unknown parameter `{path}`"))
}

/// The main outputs for a given quantity: T4 (or `i_o` when T4 is given),
/// `i_i`, R, M, `x_p`, pitch, roll, the sinkages front and rear of the
/// outer then the inner track.
pub fn main_outputs(given: Given) -> [Output; N_OUTPUTS] {
    let first = match given {
        Given::OuterSlip => &output::DRAWBAR_PULL,
        Given::DrawbarPull => &output::OUTER_SLIP,
    };
    [
        Output::of(first),
        Output::of(&output::INNER_SLIP),
        Output::of(&output::TURNING_RADIUS),
        Output::of(&output::TURNING_MOMENT),
        Output::of(&output::POLE_X),
        Output::of(&output::PITCH),
        Output::of(&output::ROLL),
        Output::track(&output::SINKAGE_FRONT, Side::Outer),
        Output::track(&output::SINKAGE_REAR, Side::Outer),
        Output::track(&output::SINKAGE_FRONT, Side::Inner),
        Output::track(&output::SINKAGE_REAR, Side::Inner),
    ]
}

/// The main outputs ([`main_outputs`], display units: degrees for angles)
/// at `(u, λ)`, with `moment` the evaluation's M; generic, so a dual
/// evaluation gives their derivatives in the unknowns. The same numbers as
/// `solver::point_from_detail` (checked by the tests).
pub fn outputs<T: Scalar>(
    model: &Model,
    u: &[T; N_UNKNOWNS],
    lambda: T,
    moment: T,
) -> [T; N_OUTPUTS] {
    let v = &model.params.vehicle;
    let (c, d) = (v.track_gauge_cm, v.contact_length_cm);
    let dec = model.decode(u, lambda);
    let first = match model.given {
        Given::OuterSlip => dec.drawbar_pull_n,
        Given::DrawbarPull => dec.outer_slip,
    };
    // K3.
    let a = (T::cst(1.0) - dec.outer_slip) * model.params.operation.steering_ratio;
    let b = T::cst(1.0) - dec.inner_slip;
    let radius = if model.straight() {
        T::cst(f64::INFINITY)
    } else {
        (a + b) / (a - b) * (0.5 * c)
    };
    // G1, G2.
    let pitch = ((dec.rear_inner_cm - dec.front_inner_cm) / d).atan();
    let s_l = dec.roll_rad.sin();
    let deg = 180.0 / std::f64::consts::PI;
    [
        first,
        dec.inner_slip,
        radius,
        moment,
        dec.pole_x_cm,
        pitch * deg,
        dec.roll_rad * deg,
        geometry::outer_sinkage(dec.front_inner_cm, s_l, c),
        geometry::outer_sinkage(dec.rear_inner_cm, s_l, c),
        dec.front_inner_cm,
        dec.rear_inner_cm,
    ]
}

/// The sensitivities of one input.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterSensitivity {
    pub parameter: Parameter,
    /// `dy/dp` per main output (its display unit per the input's file
    /// unit: degrees for angles on both sides), NaN where there is none.
    pub derivatives: [f64; N_OUTPUTS],
    /// `(p/y)·dy/dp` per main output (NaN where `y = 0` or not finite).
    pub elasticities: [f64; N_OUTPUTS],
    /// `du/dp`, the unknowns' derivatives (NaN where there is none): a
    /// fit's first-order predictor of a row's unknowns at new values.
    pub unknowns: [f64; N_UNKNOWNS],
}

/// How `F_p` and `g_p` are differenced ([`sensitivities_with`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Differences {
    /// The central difference (the module doc): where a node switches
    /// within `±h` it gives the mean of the two one-sided slopes.
    Central,
    /// The central difference where the two one-sided slopes agree, else
    /// the smaller of them in magnitude, per residual and output: for a
    /// fit's Jacobian. A span root that appears or changes branch within
    /// `±h` (MODEL.md G4) makes the residual at fixed unknowns grow like
    /// `√(p − p₀)` on one side, and the central difference there is that
    /// side's slope over `h`, thousands of times the slope on the scale
    /// of a fit's steps (measured: dR/dk1 = −3,825 cm where the rows
    /// around give −1 to −18); the side without the switch is the smooth
    /// slope.
    Robust,
    /// The forward difference `(f(p + h) − f(p))/h` (backward where
    /// `p + h` is not a valid input): one evaluation an input instead of
    /// two, truncation error `h·|f''|/2`, ≈ 1e-5 of the slope at the step
    /// of [`step`]; a fit's Jacobian between rounds, checked against the
    /// row's slopes before ([`crate::fit`]).
    Forward,
}

/// The sensitivities of a solved point to every input.
#[derive(Clone)]
pub struct Sensitivities {
    /// The main outputs ([`main_outputs`]).
    pub outputs: [Output; N_OUTPUTS],
    /// Their values at the point (display units).
    pub values: [f64; N_OUTPUTS],
    /// One per input of [`parameters`], in its order.
    pub parameters: Vec<ParameterSensitivity>,
}

type Residuals = SVector<f64, N_UNKNOWNS>;
type Outs = SVector<f64, N_OUTPUTS>;

/// One-sided slopes that differ by more than this fraction of their sum
/// in magnitude are taken for a switch within the step
/// ([`Differences::Robust`]); a smooth function's differ by
/// `h·|f''|`, which at the step of [`step`] is about 1e-5 of the slope.
pub const ROBUST_AGREEMENT: f64 = 0.25;

/// Per component, the central slope of `f(p − h)`, `f(p)`, `f(p + h)`
/// where the two one-sided slopes agree within [`ROBUST_AGREEMENT`], else
/// the smaller one-sided slope in magnitude ([`Differences::Robust`]).
fn robust_slope<const R: usize>(
    plus: &SVector<f64, R>,
    base: &SVector<f64, R>,
    minus: &SVector<f64, R>,
    h: f64,
) -> SVector<f64, R> {
    SVector::from_fn(|k, _| {
        let forward = (plus[k] - base[k]) / h;
        let backward = (base[k] - minus[k]) / h;
        if (forward - backward).abs() <= ROBUST_AGREEMENT * (forward.abs() + backward.abs()) {
            0.5 * (forward + backward)
        } else if forward.abs() < backward.abs() {
            forward
        } else {
            backward
        }
    })
}

/// Residuals and outputs at the fixed unknowns `u` for the preset `raw`
/// with one input at `value`; `None` where that value is not a valid input
/// (or the evaluation fails).
fn evaluate_at(
    raw: &RawPreset,
    name: &str,
    value: f64,
    u: &[f64; N_UNKNOWNS],
    lambda: f64,
    base_ws: &Workspace,
) -> Option<(Residuals, Outs)> {
    let raw = set_parameter(raw, name, value).ok()?;
    let params = Preset::try_from(raw).ok()?.params;
    let model = Model::new(&params);
    let mut ws = warm_workspace(&model, base_ws);
    let ev = model.residuals(u, lambda, &mut ws, None).ok()?;
    let y = outputs(&model, u, lambda, ev.turning_moment_ncm);
    Some((
        Residuals::from_column_slice(&ev.residuals),
        Outs::from_column_slice(&y),
    ))
}

/// The workspace of an evaluation at the base point's unknowns with one
/// input moved: the base evaluation's, with its span roots as the start of
/// each span's Newton ([`Workspace::warm_spans`]: at the same unknowns the
/// predicted root is the base root) and its node roots as first guesses;
/// a fresh one where the input changed the grid (D, a roller position
/// moving a span's section count).
fn warm_workspace(model: &Model, base: &Workspace) -> Workspace {
    let fresh = model.workspace();
    if fresh.deflection_outer_cm.len() != base.deflection_outer_cm.len()
        || fresh.guesses_outer.nodes() != base.guesses_outer.nodes()
    {
        return fresh;
    }
    let mut ws = base.clone();
    ws.warm_spans = true;
    ws
}

/// `(F_p, g_p)` of input `name` at value `p` by a central difference (or
/// the one-sided second-order one at the end of its range), or as `how`
/// says where both sides are valid; `None` where neither side is valid.
#[allow(clippy::too_many_arguments)]
fn differences(
    raw: &RawPreset,
    name: &str,
    p: f64,
    u: &[f64; N_UNKNOWNS],
    lambda: f64,
    base: &(Residuals, Outs),
    base_ws: &Workspace,
    how: Differences,
) -> Option<(Residuals, Outs)> {
    let h = step(p);
    let at = |x: f64| evaluate_at(raw, name, x, u, lambda, base_ws);
    if how == Differences::Forward {
        let (s, (f1, g1)) = match at(p + h) {
            Some(e) => (1.0, e),
            None => (-1.0, at(p - h)?),
        };
        return Some(((f1 - base.0) / (s * h), (g1 - base.1) / (s * h)));
    }
    let plus = at(p + h);
    if let Some((fp, gp)) = &plus
        && let Some((fm, gm)) = at(p - h)
    {
        return Some(match how {
            Differences::Central | Differences::Forward => {
                ((fp - fm) / (2.0 * h), (gp - gm) / (2.0 * h))
            }
            Differences::Robust => (
                robust_slope(fp, &base.0, &fm, h),
                robust_slope(gp, &base.1, &gm, h),
            ),
        });
    }
    // One-sided: toward the side that is valid.
    let (s, first) = match plus {
        Some(e) => (1.0, e),
        None => (-1.0, at(p - h)?),
    };
    let (f2, g2) = at(p + 2.0 * s * h)?;
    let one_sided =
        |f0: &Residuals, f1: &Residuals, f2: &Residuals| (f1 * 4.0 - f0 * 3.0 - f2) / (2.0 * s * h);
    let one_sided_g = |g0: &Outs, g1: &Outs, g2: &Outs| (g1 * 4.0 - g0 * 3.0 - g2) / (2.0 * s * h);
    Some((
        one_sided(&base.0, &first.0, &f2),
        one_sided_g(&base.1, &first.1, &g2),
    ))
}

/// The sensitivities of the operating point `point` of the preset `raw`
/// (a converged solve of `Preset::try_from(raw)`'s parameters) to every
/// input of [`parameters`]. `Err` if `raw` is not a valid preset or the
/// point cannot be evaluated.
pub fn sensitivities(raw: &RawPreset, point: &OperatingPoint) -> Result<Sensitivities, String> {
    sensitivities_of(raw, point, |_| true)
}

/// [`sensitivities`] of the inputs whose name `wanted` accepts only (a fit
/// needs its free parameters' alone), in [`parameters`]' order.
pub fn sensitivities_of(
    raw: &RawPreset,
    point: &OperatingPoint,
    wanted: impl Fn(&str) -> bool,
) -> Result<Sensitivities, String> {
    sensitivities_with(raw, point, wanted, Differences::Central)
}

/// The residuals and outputs at a solved point and their exact derivatives
/// in the unknowns and λ ([`linear_at`]).
struct Linear {
    f0: Residuals,
    f_u: solver::Matrix,
    f_l: Residuals,
    y0: Outs,
    g_u: nalgebra::SMatrix<f64, N_OUTPUTS, N_UNKNOWNS>,
    g_l: Outs,
}

/// Exact `F_u`, `F_λ`, `g_u`, `g_λ` at `(u, λ)` from one dual evaluation
/// (its workspace left in `ws`, whose span roots the differences start
/// from).
fn linear_at(
    model: &Model,
    u: &[f64; N_UNKNOWNS],
    lambda: f64,
    ws: &mut Workspace,
) -> Result<Linear, String> {
    let uj: [Jet; N_UNKNOWNS] = std::array::from_fn(|k| Dual::var(u[k], k));
    let lj: Jet = Dual::var(lambda, LAMBDA);
    let ev = model.residuals(&uj, lj, ws, None)?;
    let yj = outputs(model, &uj, lj, ev.turning_moment_ncm);
    let mut l = Linear {
        f0: Residuals::zeros(),
        f_u: solver::Matrix::zeros(),
        f_l: Residuals::zeros(),
        y0: Outs::zeros(),
        g_u: nalgebra::SMatrix::zeros(),
        g_l: Outs::zeros(),
    };
    for (r, res) in ev.residuals.iter().enumerate() {
        l.f0[r] = res.re;
        for c in 0..N_UNKNOWNS {
            l.f_u[(r, c)] = res.eps[c];
        }
        l.f_l[r] = res.eps[LAMBDA];
    }
    for (r, y) in yj.iter().enumerate() {
        l.y0[r] = y.re;
        for c in 0..N_UNKNOWNS {
            l.g_u[(r, c)] = y.eps[c];
        }
        l.g_l[r] = y.eps[LAMBDA];
    }
    Ok(l)
}

/// [`sensitivities_of`] with the differences of `how`.
pub fn sensitivities_with(
    raw: &RawPreset,
    point: &OperatingPoint,
    wanted: impl Fn(&str) -> bool,
    how: Differences,
) -> Result<Sensitivities, String> {
    let params = Preset::try_from(raw.clone())
        .map_err(|e| e.to_string())?
        .params;
    let model = Model::new(&params);
    let (given, lambda) = Given::of(params.operation.mode);
    let u: Vector = solver::unknowns_from(&model, point);
    let ua: [f64; N_UNKNOWNS] = std::array::from_fn(|k| u[k]);

    let mut ws = model.workspace();
    let Linear {
        f0,
        f_u,
        f_l,
        y0,
        g_u,
        g_l,
    } = linear_at(&model, &ua, lambda, &mut ws)?;
    let lu = f_u.lu();
    let base = (f0, y0);

    let mut out = Vec::new();
    for par in parameters(raw).into_iter().filter(|p| wanted(&p.name)) {
        let (f_p, g_p) = if par.drawing_only() || par.even_at_zero() {
            (Some(Residuals::zeros()), Outs::zeros())
        } else if par.is_given() {
            (Some(f_l), g_l)
        } else if par.name == "operation.steering_ratio" && model.straight() {
            (None, Outs::zeros())
        } else {
            match differences(raw, &par.name, par.value, &ua, lambda, &base, &ws, how) {
                Some((f, g)) => (Some(f), g),
                None => (None, Outs::zeros()),
            }
        };
        let du = f_p.and_then(|f| lu.solve(&(-f)));
        let dy = du
            .map(|du| g_u * du + g_p)
            .unwrap_or_else(|| Outs::from_element(f64::NAN));
        let unknowns: [f64; N_UNKNOWNS] = std::array::from_fn(|k| du.map_or(f64::NAN, |d| d[k]));
        let derivatives: [f64; N_OUTPUTS] =
            std::array::from_fn(|k| if y0[k].is_finite() { dy[k] } else { f64::NAN });
        let elasticities: [f64; N_OUTPUTS] = std::array::from_fn(|k| {
            let e = par.value / y0[k] * derivatives[k];
            if e.is_finite() { e } else { f64::NAN }
        });
        out.push(ParameterSensitivity {
            parameter: par,
            derivatives,
            elasticities,
            unknowns,
        });
    }
    Ok(Sensitivities {
        outputs: main_outputs(given),
        values: std::array::from_fn(|k| y0[k]),
        parameters: out,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::preset::load_builtin;

    #[test]
    fn parameters_are_the_preset_paths() {
        let raw = load_builtin("model_bulldozer").unwrap().to_raw();
        let ps = parameters(&raw);
        let names: Vec<&str> = ps.iter().map(|p| p.name.as_str()).collect();
        for n in [
            "vehicle.weight_n",
            "vehicle.road_roller_x_cm[1]",
            "soil.shear_lat.friction",
            "soil.friction_angle_deg",
            "operation.steering_ratio",
            "operation.traction_angle_deg",
            "operation.mode.OuterSlip",
        ] {
            assert!(names.contains(&n), "{n} missing from {names:?}");
        }
        assert!(!names.contains(&"operation.sections"));
        assert_eq!(ps.len(), 14 + 2 + 19 + 4);
        let k1 = ps.iter().find(|p| p.name == "soil.k1").unwrap();
        assert_eq!((k1.value, k1.unit), (0.278, "N/cm^(2+n1)"));
        let phi = ps
            .iter()
            .find(|p| p.name == "soil.friction_angle_deg")
            .unwrap();
        assert_eq!(phi.unit, "°");
        assert!((phi.value - 35.0).abs() < 1e-12);
        // Every path can be set, and reads back.
        for p in &ps {
            let r = set_parameter(&raw, &p.name, p.value + 0.5).unwrap();
            let q = parameters(&r);
            let got = q.iter().find(|x| x.name == p.name).unwrap().value;
            assert_eq!(got, p.value + 0.5, "{}", p.name);
        }
        assert!(set_parameter(&raw, "soil.k9", 1.0).is_err());
        assert!(set_parameter(&raw, "vehicle.road_roller_x_cm[7]", 1.0).is_err());
        assert!(set_parameter(&raw, "operation.closure", 1.0).is_err());
    }

    #[test]
    fn outputs_are_the_solved_points() {
        for id in ["model_bulldozer", "crawler_dozer_sandy_loam"] {
            let pre = load_builtin(id).unwrap();
            let sol = crate::solve(&pre.params);
            let pt = sol.point.as_ref().unwrap();
            let s = sensitivities(&pre.to_raw(), pt).unwrap();
            for (o, y) in s.outputs.iter().zip(s.values) {
                let want = o.value(pt);
                assert!(
                    (y - want).abs() <= 1e-9 * (1.0 + want.abs()),
                    "{id} {}: {y} vs {want}",
                    o.json_path()
                );
            }
        }
    }
}
