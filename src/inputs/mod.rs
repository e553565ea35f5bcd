//! The numeric inputs of a preset, one row each ([`INPUTS`]): its dotted
//! path in the file, label, symbol, unit (file units: degrees for angles),
//! meaning, MODEL.md tag, allowed range, slider scale, and how to read and
//! write it in a [`RawPreset`] and, where it is a plain copy, in the
//! validated [`Params`].
//!
//! Everything that lists inputs reads this table: the preset validator
//! (each row's range, then the rule that relates it to the inputs before
//! it, in file order), [`crate::limits::of_path`] (and so the fit's
//! bounds), the app's fields (`app::fields`) and the sensitivities'
//! parameters and units. A new numeric input is a row here, its field in
//! the raw and the validated structs, and the physics that uses it.
//!
//! The rows are in file order (the order of the fields in [`RawPreset`]),
//! which is the order of the sensitivities. `operation.sections`, the
//! grid's integer, is not a row: the validator checks it by hand.

use crate::params::Params;
use crate::preset::raw::RawPreset;

/// A closed range `[lo, hi]` of one input.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limit {
    pub lo: f64,
    pub hi: f64,
}

impl Limit {
    /// The range `[lo, hi]`.
    pub const fn new(lo: f64, hi: f64) -> Limit {
        Limit { lo, hi }
    }
    /// Whether `v` is a finite number in the range.
    pub fn contains(&self, v: f64) -> bool {
        v.is_finite() && v >= self.lo && v <= self.hi
    }
    /// "must be in [lo, hi]" with the unit, as the validator says it.
    pub fn rule(&self, unit: &str) -> String {
        let unit = if unit.is_empty() {
            String::new()
        } else {
            format!(" {unit}")
        };
        format!("must be in [{}, {}]{unit}", self.lo, self.hi)
    }
}

/// How an input's slider maps its range (the app draws it).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scale {
    /// Even steps: ranges of one or two decades (exponents, friction).
    Linear,
    /// Even steps in the logarithm: ranges that span decades (k1, k2, the
    /// shear moduli, weights and lengths).
    Log,
    /// No slider, the number box only: a signed range much wider than any
    /// vehicle's (the CG offset, ±1000 cm, where the preset check allows
    /// ±D/2), or numbers bounded by another input (road roller positions).
    NumberOnly,
}

/// Where an input belongs: its part of the preset and its section of the
/// app's inputs panel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Group {
    /// Vehicle dimensions and mass.
    Vehicle,
    /// The road rollers' positions (an array, edited on their own).
    Rollers,
    /// Soil: pressure–sinkage constants.
    SoilSinkage,
    /// Soil: the two Janosi–Hanamoto shear sets.
    SoilShear,
    /// Soil: the two slip-sinkage sets.
    SoilSlipSinkage,
    /// Soil: bulldozing constants.
    SoilBulldozing,
    /// The operating point (drawn by the operating controls of the app).
    Operation,
}

impl Group {
    /// Whether the group is part of the operating point.
    pub const fn is_operation(self) -> bool {
        matches!(self, Group::Operation)
    }
}

/// A rule of the preset validator that bounds an input by more than a
/// fixed range: an open range, or a bound set by another input. The
/// validator (`preset`) writes each by hand and checks it right after the
/// input's range, so the first error of a preset is the first in the file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rule {
    /// The gauge is wider than a track: `C > B`.
    GaugeOverWidth,
    /// The CG is inside the contact: `|x_g| < D/2`.
    CgInsideContact,
    /// The rollers are inside the contact and listed front to rear.
    RollersInsideContact,
    /// `K` in `[1, 20]`, each end with its own message.
    SteeringRatio,
    /// `|α| < 90°`.
    TractionAngle,
    /// `i_o` in `(−1, 1)`.
    OuterSlip,
    /// `|T4| ≤ 10·W`.
    DrawbarPull,
}

/// How to read and write an input in a [`RawPreset`].
#[derive(Clone, Copy)]
pub enum Access {
    /// A number of the file: `get` reads it, `place` is where to write it.
    Number {
        get: fn(&RawPreset) -> f64,
        place: fn(&mut RawPreset) -> &mut f64,
    },
    /// An array of numbers, element by element (`vehicle.road_roller_x_cm[1]`).
    Array {
        get: fn(&RawPreset) -> &[f64],
        place: fn(&mut RawPreset) -> &mut [f64],
    },
    /// The number an enum variant holds (`operation.mode.OuterSlip`),
    /// `None` while the enum holds another variant.
    Payload {
        get: fn(&RawPreset) -> Option<f64>,
        place: fn(&mut RawPreset) -> Option<&mut f64>,
    },
}

/// How to read and write an input that the validated [`Params`] hold as a
/// plain copy of the file's number.
#[derive(Clone, Copy)]
pub struct Plain {
    pub get: fn(&Params) -> f64,
    pub place: fn(&mut Params) -> &mut f64,
}

/// One numeric input of a preset.
#[derive(Clone, Copy)]
pub struct Input {
    /// The dotted path in a preset file (`soil.shear_lat.friction`), as
    /// validation errors, the sensitivities and the soil library's
    /// estimates name it; an array's elements add `[i]`.
    pub path: &'static str,
    /// Label shown beside the app's control (also its accessibility label).
    pub label: &'static str,
    /// The symbol in MODEL.md / the paper.
    pub symbol: &'static str,
    /// Unit in file units ("" for dimensionless), as the sensitivities list it.
    pub unit: &'static str,
    /// The unit is too long to show beside a number or in a range message
    /// (c0's): those show none, the meaning gives it.
    pub long_unit: bool,
    /// What it means, for a tooltip.
    pub meaning: &'static str,
    /// Where MODEL.md defines or uses it.
    pub tag: &'static str,
    /// Its part of the preset and section of the app.
    pub group: Group,
    /// The fixed range the validator checks (and the fit keeps to), or
    /// `None` where its [`Rule`] alone bounds it.
    pub range: Option<Limit>,
    /// The validator's rule after the range, if any.
    pub rule: Option<Rule>,
    /// The app's slider scale.
    pub scale: Scale,
    /// How to read and write it in the raw preset.
    pub raw: Access,
    /// How to read and write it in the validated parameters, where it is a
    /// plain copy (`None`: the validator converts it by hand, e.g. degrees
    /// to radians).
    pub params: Option<Plain>,
}

impl Input {
    /// The unit as a number box and a range message show it.
    pub const fn shown_unit(&self) -> &'static str {
        if self.long_unit { "" } else { self.unit }
    }

    /// The values of this input in `raw`: one for a number, one or none for
    /// an enum's payload, one per element (with its index) for an array.
    pub fn values<'a>(
        &self,
        raw: &'a RawPreset,
    ) -> impl Iterator<Item = (Option<usize>, f64)> + 'a {
        let (one, many): (Option<f64>, &[f64]) = match self.raw {
            Access::Number { get, .. } => (Some(get(raw)), &[]),
            Access::Payload { get, .. } => (get(raw), &[]),
            Access::Array { get, .. } => (None, get(raw)),
        };
        let many = many.iter().enumerate().map(|(i, &v)| (Some(i), v));
        one.map(|v| (None, v)).into_iter().chain(many)
    }

    /// The name of one value: the path, with `[i]` for an array's element.
    pub fn name(&self, index: Option<usize>) -> String {
        match index {
            Some(i) => format!("{}[{i}]", self.path),
            None => self.path.to_string(),
        }
    }

    /// Where the value `index` of this input is in `raw` (`None`: past an
    /// array's end, another variant of an enum, or an index on a number).
    pub fn place<'a>(&self, raw: &'a mut RawPreset, index: Option<usize>) -> Option<&'a mut f64> {
        match (self.raw, index) {
            (Access::Number { place, .. }, None) => Some(place(raw)),
            (Access::Payload { place, .. }, None) => place(raw),
            (Access::Array { place, .. }, Some(i)) => place(raw).get_mut(i),
            _ => None,
        }
    }
}

/// The input of a value's name ([`Input::name`]) and the index in it.
pub fn find(name: &str) -> Option<(&'static Input, Option<usize>)> {
    let (path, index) = match name.split_once('[') {
        Some((path, rest)) => (path, Some(rest.strip_suffix(']')?.parse().ok()?)),
        None => (name, None),
    };
    let input = INPUTS.iter().find(|i| i.path == path)?;
    Some((input, index))
}

/// `raw` with the value named `name` ([`Input::name`]) set to `value`,
/// unvalidated; `None` where no value has that name.
pub fn set(raw: &RawPreset, name: &str, value: f64) -> Option<RawPreset> {
    let (input, index) = find(name)?;
    let mut raw = raw.clone();
    *input.place(&mut raw, index)? = value;
    Some(raw)
}

/// The range of the input at `path`, for building named constants
/// ([`crate::limits`]) at compile time; a path without a fixed range does
/// not compile.
pub const fn range_of(path: &str) -> Limit {
    let mut i = 0;
    while i < INPUTS.len() {
        if same(INPUTS[i].path, path)
            && let Some(l) = INPUTS[i].range
        {
            return l;
        }
        i += 1;
    }
    panic!("no input with a fixed range at this path")
}

/// String equality in a constant.
const fn same(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// The fields every row sets for itself, blank; the macros fill the path
/// and the accessors.
const BLANK: Input = Input {
    path: "",
    label: "",
    symbol: "",
    unit: "",
    long_unit: false,
    meaning: "",
    tag: "",
    group: Group::Vehicle,
    range: None,
    rule: None,
    scale: Scale::Linear,
    raw: Access::Payload {
        get: |_| None,
        place: |_| None,
    },
    params: None,
};

/// A number at the same path in the raw preset and the parameters
/// (`plain!(soil.k1)`): its path and both pairs of accessors.
macro_rules! plain {
    ($first:ident $(. $rest:ident)*) => {
        Input {
            params: Some(Plain {
                get: |q: &Params| q.$first $(.$rest)*,
                place: |q: &mut Params| &mut q.$first $(.$rest)*,
            }),
            ..file_only!($first $(. $rest)*)
        }
    };
}

/// A number of the raw preset that the validator converts by hand
/// (`file_only!(soil.friction_angle_deg)`): its path and accessors.
macro_rules! file_only {
    ($first:ident $(. $rest:ident)*) => {
        Input {
            path: concat!(stringify!($first) $(, ".", stringify!($rest))*),
            raw: Access::Number {
                get: |p: &RawPreset| p.$first $(.$rest)*,
                place: |p: &mut RawPreset| &mut p.$first $(.$rest)*,
            },
            ..BLANK
        }
    };
}

mod table;

pub use table::INPUTS;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::preset::load_builtin;

    /// The table's names are exactly the numeric leaves of a preset's
    /// serde form, in its order, but the grid's integer.
    #[test]
    fn rows_are_the_numeric_leaves_in_file_order() {
        fn walk(v: &serde_json::Value, path: String, out: &mut Vec<(String, f64)>) {
            match v {
                serde_json::Value::Number(n) => out.push((path, n.as_f64().unwrap())),
                serde_json::Value::Array(a) => {
                    for (i, x) in a.iter().enumerate() {
                        walk(x, format!("{path}[{i}]"), out);
                    }
                }
                serde_json::Value::Object(m) => {
                    for (k, x) in m {
                        walk(x, format!("{path}.{k}"), out);
                    }
                }
                _ => {}
            }
        }
        for id in crate::preset::builtin_ids() {
            let mut raw = load_builtin(id).unwrap().to_raw();
            // Written only when not 0 (files without it are at rest).
            raw.operation.outer_track_speed_cm_s = 5.0;
            for slip in [false, true] {
                if slip {
                    raw.operation.mode = crate::params::Mode::DrawbarPull(10.0);
                }
                let json = serde_json::to_value(&raw).unwrap();
                let mut leaves = Vec::new();
                for part in ["vehicle", "soil", "operation"] {
                    walk(&json[part], part.to_string(), &mut leaves);
                }
                leaves.retain(|(p, _)| p != "operation.sections");
                let rows: Vec<(String, f64)> = INPUTS
                    .iter()
                    .flat_map(|i| i.values(&raw).map(|(k, v)| (i.name(k), v)))
                    .collect();
                assert_eq!(rows, leaves, "{id}");
            }
        }
    }

    /// Each row's accessors reach its own field: writing through one
    /// changes the value of its name only, and `find` and `set` agree.
    #[test]
    fn accessors_reach_their_own_field() {
        let base = load_builtin("model_bulldozer").unwrap().to_raw();
        for input in INPUTS {
            for (index, v) in input.values(&base).collect::<Vec<_>>() {
                let name = input.name(index);
                let moved = set(&base, &name, v + 0.5).unwrap();
                for other in INPUTS {
                    for ((k, a), (_, b)) in other.values(&base).zip(other.values(&moved)) {
                        let want = if other.name(k) == name { v + 0.5 } else { a };
                        assert_eq!(b, want, "{name} moved {}", other.name(k));
                    }
                }
            }
        }
        assert!(set(&base, "soil.k9", 1.0).is_none());
        assert!(set(&base, "soil.k1[0]", 1.0).is_none());
        assert!(set(&base, "vehicle.road_roller_x_cm", 1.0).is_none());
        assert!(set(&base, "vehicle.road_roller_x_cm[7]", 1.0).is_none());
        assert!(set(&base, "operation.mode.DrawbarPull", 1.0).is_none());
    }

    /// A plain row's two accessors are the same number: the validated
    /// parameters hold the file's value.
    #[test]
    fn plain_rows_copy_the_file_value() {
        let preset = load_builtin("crawler_dozer_sandy_loam").unwrap();
        let raw = preset.to_raw();
        for input in INPUTS {
            if let (Some(p), Access::Number { get, .. }) = (input.params, input.raw) {
                assert_eq!((p.get)(&preset.params), get(&raw), "{}", input.path);
            }
        }
    }
}
