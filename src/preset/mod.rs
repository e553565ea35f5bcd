//! Presets: RON files that describe a vehicle, a soil and an operating point.
//!
//! A preset file is parsed into the raw serde types of [`raw`]
//! ([`RawPreset`] and its parts), which mirror the file one to one: units in
//! the field names, angles in **degrees**, optional fields with defaults and
//! `deny_unknown_fields` everywhere so that a misspelt field is an error, not
//! a silently ignored line. [`Preset`] is the validated form: `TryFrom<RawPreset>`
//! checks every number once, in file order, by the table of inputs
//! ([`crate::inputs::INPUTS`]: each row's range, then its rule, such as
//! `C > B` and rollers inside the contact, written here by hand), copies the
//! plain rows and converts degrees to radians, producing the [`Params`] the
//! model takes. The reverse conversion
//! ([`Preset::to_raw`], [`to_ron_string`]) lets a GUI save a preset.
//!
//! The built-in presets live in `presets/*.ron` and are embedded in the
//! binary with `include_str!` ([`builtin`], [`load_builtin`]).
//!
//! Units: N, cm, degrees in the file; N, cm, rad in [`Params`]
//! (MODEL.md §2). A typical file:
//!
//! ```ron
//! (
//!     name: "Model bulldozer",
//!     description: "Thai & Muro (1999), Table 1",
//!     vehicle: (weight_n: 582.0, contact_length_cm: 33.0, /* ... */),
//!     soil: (k1: 0.278, n1: 2.66, /* ... */
//!            shear_long: (cohesion_n_per_cm2: 0.0, friction: 0.738, modulus_per_cm: 0.141),
//!            slip_sinkage_long: (c0: 0.386, c1: 0.573, c2: 0.601), /* ... */),
//!     operation: (steering_ratio: 1.6, traction_angle_deg: 0.0, mode: OuterSlip(0.2)),
//! )
//! ```

pub mod raw;

pub use raw::{
    DEFAULT_SECTIONS, RawOperation, RawPreset, RawShearSet, RawSlipSinkageSet, RawSoil, RawVehicle,
};

use crate::inputs::{Access, Group, INPUTS, Limit, Rule};
use crate::limits;
use crate::params::{Mode, Operation, Params};

/// Id of the preset loaded when none is named: the paper's model bulldozer.
pub const DEFAULT_PRESET: &str = "model_bulldozer";

/// Smallest allowed number of sections per track (MODEL.md §6).
pub const MIN_SECTIONS: usize = 10;
/// Largest allowed number of sections per track (MODEL.md §6).
pub const MAX_SECTIONS: usize = 4000;
/// Largest allowed steering ratio `K` ([`limits::STEERING_RATIO`]).
pub const MAX_STEERING_RATIO: f64 = limits::STEERING_RATIO.hi;
/// Largest allowed drawbar pull, as a multiple of the weight: `|T4| ≤ 10·W`
/// ([`limits::DRAWBAR_PULL_PER_WEIGHT`]).
pub const MAX_DRAWBAR_PULL_PER_WEIGHT: f64 = limits::DRAWBAR_PULL_PER_WEIGHT;

// ---------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------

/// Why a preset could not be loaded.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PresetError {
    /// The text is not valid RON for a [`RawPreset`] (syntax error, missing
    /// or unknown field, wrong type). `line` and `column` are ron's, 1-based.
    #[error("preset parse error at line {line}, column {column}: {message}")]
    Parse {
        line: usize,
        column: usize,
        message: String,
    },
    /// A field parsed but its value is not allowed. `field` is the path in
    /// the file (e.g. `vehicle.weight_n`, `vehicle.road_roller_x_cm[2]`),
    /// `value` the value as written (degrees for angles), `allowed` the rule.
    #[error("{field} = {} is out of range: {allowed}", show_value(*.value))]
    Invalid {
        field: String,
        value: f64,
        allowed: String,
    },
    /// [`load_builtin`] was asked for an id that is not built in.
    #[error("unknown built-in preset `{id}`; known presets: {}", known.join(", "))]
    UnknownBuiltin { id: String, known: Vec<String> },
}

/// A number as an error message shows it: as written for ordinary
/// magnitudes, in scientific notation where that would take over a dozen
/// digits (`1e308`, not 309 of them).
pub(crate) fn show_value(v: f64) -> String {
    let plain = v.to_string();
    if plain.len() > 12 && v.is_finite() && v != 0.0 {
        format!("{v:e}")
    } else {
        plain
    }
}

impl PresetError {
    fn invalid(field: impl Into<String>, value: f64, allowed: impl Into<String>) -> Self {
        PresetError::Invalid {
            field: field.into(),
            value,
            allowed: allowed.into(),
        }
    }
}

impl From<ron::error::SpannedError> for PresetError {
    fn from(e: ron::error::SpannedError) -> Self {
        PresetError::Parse {
            line: e.span.start.line,
            column: e.span.start.col,
            message: e.code.to_string(),
        }
    }
}

/// Checks `ok` for a finite `value`; a non-finite value is always rejected.
fn require(field: &str, value: f64, ok: bool, allowed: &str) -> Result<(), PresetError> {
    if !value.is_finite() {
        Err(PresetError::invalid(
            field,
            value,
            format!("must be a finite number ({allowed})"),
        ))
    } else if !ok {
        Err(PresetError::invalid(field, value, allowed))
    } else {
        Ok(())
    }
}

/// Checks `v` against an input's fixed range (the message names the range
/// and the unit).
fn within(field: &str, v: f64, limit: Limit, unit: &str) -> Result<(), PresetError> {
    if limit.contains(v) {
        Ok(())
    } else {
        require(field, v, false, &limit.rule(unit))
    }
}

// ---------------------------------------------------------------------------
// Validation: raw → validated, by the table of inputs
// ---------------------------------------------------------------------------

/// A validated preset: metadata and the [`Params`] the model takes.
#[derive(Debug, Clone, PartialEq)]
pub struct Preset {
    pub name: String,
    pub description: String,
    pub params: Params,
}

/// Checks the inputs of `raw` whose group `part` accepts, in file order:
/// each row's fixed range, then its rule ([`holds`]), so the error is the
/// first one in the file.
fn check_inputs(raw: &RawPreset, part: impl Fn(Group) -> bool) -> Result<(), PresetError> {
    for input in INPUTS.iter().filter(|i| part(i.group)) {
        if let Some(limit) = input.range {
            for (index, v) in input.values(raw) {
                within(&input.name(index), v, limit, input.shown_unit())?;
            }
        }
        if let Some(rule) = input.rule {
            holds(rule, raw)?;
        }
    }
    Ok(())
}

/// The validator's rules, by hand: the bounds an input's fixed range
/// cannot say (an open range, or one set by another input checked before
/// it in the file).
fn holds(rule: Rule, raw: &RawPreset) -> Result<(), PresetError> {
    let (v, op) = (&raw.vehicle, &raw.operation);
    let half = v.contact_length_cm / 2.0;
    match rule {
        Rule::GaugeOverWidth => {
            let (b, c) = (v.track_width_cm, v.track_gauge_cm);
            require(
                "vehicle.track_gauge_cm",
                c,
                c > b,
                &format!("must be > track_width_cm (B = {b}) so that the tracks do not overlap"),
            )
        }
        Rule::CgInsideContact => {
            let xg = v.cg_offset_cm;
            require(
                "vehicle.cg_offset_cm",
                xg,
                xg.abs() < half,
                &format!("must satisfy |x_g| < D/2 = {half}"),
            )
        }
        Rule::RollersInsideContact => rollers_inside(&v.road_roller_x_cm, half),
        Rule::SteeringRatio => {
            let k = op.steering_ratio;
            let field = "operation.steering_ratio";
            let range = limits::STEERING_RATIO;
            let low = format!("steering ratio K must be ≥ {}", range.lo);
            require(field, k, k >= range.lo, &low)?;
            let high = format!("steering ratio K must be ≤ {}", range.hi);
            require(field, k, k <= range.hi, &high)
        }
        Rule::TractionAngle => {
            let alpha = op.traction_angle_deg;
            let ok = alpha.abs() < limits::TRACTION_ANGLE_ABS_DEG;
            require(
                "operation.traction_angle_deg",
                alpha,
                ok,
                &traction_angle_rule(),
            )
        }
        Rule::OuterSlip => match op.mode {
            Mode::OuterSlip(i) => require(
                "operation.mode.OuterSlip",
                i,
                i.abs() < limits::OUTER_SLIP_ABS,
                &outer_slip_rule(),
            ),
            Mode::DrawbarPull(_) => Ok(()),
        },
        Rule::DrawbarPull => match op.mode {
            Mode::DrawbarPull(t4) => {
                let limit = MAX_DRAWBAR_PULL_PER_WEIGHT * v.weight_n;
                require(
                    "operation.mode.DrawbarPull",
                    t4,
                    t4.abs() <= limit,
                    &drawbar_pull_rule(limit),
                )
            }
            Mode::OuterSlip(_) => Ok(()),
        },
    }
}

/// The traction angle's rule in the validator's words: `must satisfy
/// |α| < 90°` (the measurement reader says it too).
pub(crate) fn traction_angle_rule() -> String {
    format!("must satisfy |α| < {}°", limits::TRACTION_ANGLE_ABS_DEG)
}

/// The outer slip's rule in the validator's words: `outer slip i_o must
/// be in (−1, 1)` (the measurement reader says it too).
pub(crate) fn outer_slip_rule() -> String {
    let m = limits::OUTER_SLIP_ABS;
    format!("outer slip i_o must be in (−{m}, {m})")
}

/// The drawbar pull's rule in the validator's words, with `limit` = 10·W
/// in N (the measurement reader names it too).
pub(crate) fn drawbar_pull_rule(limit: f64) -> String {
    let per = limits::DRAWBAR_PULL_PER_WEIGHT;
    format!("drawbar pull must satisfy |T4| ≤ {per}·W = {limit} N")
}

/// The road rollers strictly inside the contact `(−half, half)` and
/// listed front to rear, strictly decreasing (MODEL.md G3).
fn rollers_inside(xs: &[f64], half: f64) -> Result<(), PresetError> {
    for (i, &x) in xs.iter().enumerate() {
        let field = format!("vehicle.road_roller_x_cm[{i}]");
        require(
            &field,
            x,
            x.abs() < half,
            &format!(
                "must be strictly inside the contact (−D/2, D/2) = ({}, {half})",
                -half
            ),
        )?;
        if i > 0 {
            let prev = xs[i - 1];
            require(
                &field,
                x,
                x < prev,
                &format!(
                    "must be < the previous roller ({prev}): rollers are listed front to rear, strictly decreasing"
                ),
            )?;
        }
    }
    Ok(())
}

/// The grid's integer, `n` in [10, 4000] (MODEL.md §6): not a row of the
/// table.
fn check_sections(n: usize) -> Result<(), PresetError> {
    if !(MIN_SECTIONS..=MAX_SECTIONS).contains(&n) {
        return Err(PresetError::invalid(
            "operation.sections",
            n as f64,
            format!("must be an integer in [{MIN_SECTIONS}, {MAX_SECTIONS}]"),
        ));
    }
    Ok(())
}

/// The validated parameters of a checked `raw`: every plain row copied
/// ([`crate::inputs::Input::params`]), the rest converted by hand (degrees
/// to radians).
fn params_of(raw: &RawPreset) -> Params {
    let mut p = Params::default();
    for input in INPUTS {
        if let (Some(plain), Access::Number { get, .. }) = (input.params, input.raw) {
            *(plain.place)(&mut p) = get(raw);
        }
    }
    p.vehicle.road_roller_x_cm = raw.vehicle.road_roller_x_cm.clone();
    p.soil.friction_angle_rad = raw.soil.friction_angle_deg.to_radians();
    let op = &raw.operation;
    p.operation.traction_angle_rad = op.traction_angle_deg.to_radians();
    p.operation.mode = op.mode;
    p.operation.closure = op.closure;
    p.operation.sections = op.sections;
    p
}

/// The raw (file) form of `params`: every plain row copied back, the rest
/// converted by hand (radians to degrees); no name or description.
fn raw_of(params: &Params) -> RawPreset {
    let mut raw = RawPreset::default();
    for input in INPUTS {
        if let (Some(plain), Access::Number { place, .. }) = (input.params, input.raw) {
            *place(&mut raw) = (plain.get)(params);
        }
    }
    raw.vehicle.road_roller_x_cm = params.vehicle.road_roller_x_cm.clone();
    raw.soil.friction_angle_deg = params.soil.friction_angle_rad.to_degrees();
    let op = &params.operation;
    raw.operation.traction_angle_deg = op.traction_angle_rad.to_degrees();
    raw.operation.mode = op.mode;
    raw.operation.closure = op.closure;
    raw.operation.sections = op.sections;
    raw
}

impl RawOperation {
    /// Validates the operating point. `weight_n` is the (validated) vehicle
    /// weight `W`, which bounds the drawbar pull: `|T4| ≤ 10·W`.
    pub fn validate(&self, weight_n: f64) -> Result<Operation, PresetError> {
        let mut raw = RawPreset::default();
        raw.vehicle.weight_n = weight_n;
        raw.operation = *self;
        check_inputs(&raw, Group::is_operation)?;
        check_sections(self.sections)?;
        Ok(params_of(&raw).operation)
    }
}

impl TryFrom<RawPreset> for Preset {
    type Error = PresetError;

    fn try_from(r: RawPreset) -> Result<Self, PresetError> {
        check_inputs(&r, |_| true)?;
        check_sections(r.operation.sections)?;
        Ok(Preset {
            params: params_of(&r),
            name: r.name,
            description: r.description,
        })
    }
}

// ---------------------------------------------------------------------------
// Reverse: validated → raw → RON text
// ---------------------------------------------------------------------------

impl From<&Operation> for RawOperation {
    fn from(o: &Operation) -> Self {
        let params = Params {
            operation: *o,
            ..Params::default()
        };
        raw_of(&params).operation
    }
}

impl From<&Preset> for RawPreset {
    fn from(p: &Preset) -> Self {
        RawPreset {
            name: p.name.clone(),
            description: p.description.clone(),
            ..raw_of(&p.params)
        }
    }
}

impl Preset {
    /// The raw (file) form of this preset: angles back in degrees.
    pub fn to_raw(&self) -> RawPreset {
        self.into()
    }
}

impl std::str::FromStr for Preset {
    type Err = PresetError;

    fn from_str(s: &str) -> Result<Self, PresetError> {
        parse_preset(s)
    }
}

/// Parses and validates a preset from RON text.
pub fn parse_preset(text: &str) -> Result<Preset, PresetError> {
    let raw: RawPreset = ron::from_str(text)?;
    Preset::try_from(raw)
}

/// Pretty RON text of a preset, with a `//` header, that [`parse_preset`]
/// reads back to the same parameters (angles may move by an ulp through the
/// degree ↔ radian conversions).
pub fn to_ron_string(preset: &Preset) -> String {
    let raw = preset.to_raw();
    // Raw (unescaped) strings keep apostrophes and non-ASCII text readable.
    let config = ron::ser::PrettyConfig::new()
        .escape_strings(false)
        .compact_arrays(true);
    let body =
        ron::ser::to_string_pretty(&raw, config).expect("a RawPreset always serialises to RON");
    format!("// trackturn preset (units: N, cm, degrees; see MODEL.md §2).\n{body}\n")
}

// ---------------------------------------------------------------------------
// Built-in presets
// ---------------------------------------------------------------------------

/// A preset shipped with the crate: its id (the file stem in `presets/`) and
/// its RON source.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BuiltinPreset {
    pub id: &'static str,
    pub source: &'static str,
}

impl BuiltinPreset {
    /// Parses and validates this preset.
    pub fn load(&self) -> Result<Preset, PresetError> {
        parse_preset(self.source)
    }

    /// The preset as written (parsed, not validated).
    pub fn raw(&self) -> Result<RawPreset, PresetError> {
        Ok(ron::from_str(self.source)?)
    }
}

static BUILTIN: &[BuiltinPreset] = &[
    BuiltinPreset {
        id: "model_bulldozer",
        source: include_str!("../../presets/model_bulldozer.ron"),
    },
    BuiltinPreset {
        id: "crawler_dozer_sandy_loam",
        source: include_str!("../../presets/crawler_dozer_sandy_loam.ron"),
    },
    BuiltinPreset {
        id: "rubber_track_tractor_clay",
        source: include_str!("../../presets/rubber_track_tractor_clay.ron"),
    },
    BuiltinPreset {
        id: "m113_dry_sand",
        source: include_str!("../../presets/m113_dry_sand.ron"),
    },
];

/// All built-in presets, the default ([`DEFAULT_PRESET`]) first.
pub fn builtin() -> &'static [BuiltinPreset] {
    BUILTIN
}

/// The ids of the built-in presets, in [`builtin`] order.
pub fn builtin_ids() -> impl Iterator<Item = &'static str> {
    BUILTIN.iter().map(|b| b.id)
}

/// Looks up a built-in preset by id; an unknown id gives
/// [`PresetError::UnknownBuiltin`] listing the known ids.
pub fn find_builtin(id: &str) -> Result<&'static BuiltinPreset, PresetError> {
    BUILTIN
        .iter()
        .find(|b| b.id == id)
        .ok_or_else(|| unknown_builtin(id))
}

fn unknown_builtin(id: &str) -> PresetError {
    PresetError::UnknownBuiltin {
        id: id.to_string(),
        known: builtin_ids().map(str::to_string).collect(),
    }
}

/// A built-in preset as written (the libraries take its parts from it),
/// parsed once.
pub fn load_builtin_raw(id: &str) -> Result<RawPreset, PresetError> {
    static PARSED: std::sync::OnceLock<Vec<Result<RawPreset, PresetError>>> =
        std::sync::OnceLock::new();
    let index = BUILTIN
        .iter()
        .position(|b| b.id == id)
        .ok_or_else(|| unknown_builtin(id))?;
    PARSED.get_or_init(|| BUILTIN.iter().map(BuiltinPreset::raw).collect())[index].clone()
}

/// Loads a built-in preset by id; an unknown id gives
/// [`PresetError::UnknownBuiltin`] listing the known ids.
pub fn load_builtin(id: &str) -> Result<Preset, PresetError> {
    match BUILTIN.iter().find(|b| b.id == id) {
        Some(b) => b.load(),
        None => Err(PresetError::UnknownBuiltin {
            id: id.to_string(),
            known: builtin_ids().map(str::to_string).collect(),
        }),
    }
}
