//! The editable numbers of the inputs panel's soil, vehicle and numerics
//! sections: for each one, where it lives in a [`RawPreset`], its label,
//! symbol, unit, meaning, MODEL.md tag and the range a control lets a user
//! enter, so every control has a unit and a tooltip by construction.
//!
//! Each [`Field`] is a row of the core's table of inputs
//! ([`crate::inputs::INPUTS`], at compile time), whose ranges the preset
//! validator applies too, so a control, a preset file, a CLI option and a
//! share link accept the same values; cross-field rules (road rollers
//! inside the contact length, CG offset within ±D/2, …) are the preset
//! validator's (`TryFrom<RawPreset>`), whose message the panel shows. The
//! road rollers and the operating point have controls of their own.

use crate::inputs::{Access, Group, INPUTS, Input};
use crate::preset::RawPreset;
use crate::units::{Shown, UnitSystem};
use std::ops::RangeInclusive;

pub use crate::inputs::Scale;

/// One editable number.
pub struct Field {
    /// Label shown beside the control (also its accessibility label).
    pub label: &'static str,
    /// The symbol in MODEL.md / the paper.
    pub symbol: &'static str,
    /// Unit shown after the number ("" for dimensionless, or where the
    /// meaning gives it), in file units.
    pub unit: &'static str,
    /// The unit in file units, long or not (what [`crate::units`] converts).
    pub file_unit: &'static str,
    /// What it means, for the tooltip.
    pub meaning: &'static str,
    /// Where MODEL.md defines or uses it.
    pub tag: &'static str,
    /// Values the control accepts.
    pub range: RangeInclusive<f64>,
    /// The control: a slider (linear or logarithmic) with its number box
    /// beside it, or the number box alone.
    pub scale: Scale,
    /// Accessor into the raw preset.
    pub get: fn(&mut RawPreset) -> &mut f64,
    /// The field's dotted path in a preset (`soil.shear_lat.friction`), as
    /// validation errors and the soil library's estimates name it.
    pub path: &'static str,
}

/// The smallest positive value of a logarithmic slider whose range starts
/// at zero, relative to its upper end (three decades of slider; 0 itself
/// is at the left end).
pub const LOG_FLOOR: f64 = 1e-3;

impl Field {
    /// The field of a row: a number of the file with a fixed range (a row
    /// without one does not compile into a table).
    const fn of(input: &Input) -> Field {
        let (Access::Number { place, .. }, Some(limit)) = (input.raw, input.range) else {
            panic!("a field is a number of the file with a fixed range");
        };
        Field {
            label: input.label,
            symbol: input.symbol,
            unit: input.shown_unit(),
            file_unit: input.unit,
            meaning: input.meaning,
            tag: input.tag,
            range: limit.lo..=limit.hi,
            scale: input.scale,
            get: place,
            path: input.path,
        }
    }

    /// How the field's number is shown in `units` (a slider edits the
    /// shown value and writes back the file value, [`Shown::to_file`]).
    pub fn shown(&self, units: UnitSystem) -> Shown {
        crate::units::of_input(self.file_unit, units)
    }

    /// The unit as the number box's suffix in `units`: a space, then the
    /// unit ("" where the unit is too long to show).
    pub fn suffix(&self, units: UnitSystem) -> String {
        if self.unit.is_empty() {
            String::new()
        } else {
            self.shown(units).suffix()
        }
    }

    /// The field's range in `units`.
    pub fn shown_range(&self, units: UnitSystem) -> RangeInclusive<f64> {
        let s = self.shown(units);
        s.value(*self.range.start())..=s.value(*self.range.end())
    }

    /// The travel of the field's slider for a loaded value `reference`:
    /// on a logarithmic scale two decades around it (÷10 … ×10, inside the
    /// field's range), so that a drag explores the neighbourhood of the
    /// loaded soil or vehicle (the whole range, up to eight decades on a
    /// slider of 150 px, made a drag of 18 px multiply k1 by 36); from
    /// zero, the lowest three decades below a hundredth of the range's end.
    /// On a linear scale the field's range. The number box beside it
    /// takes any value of the field's range.
    pub fn slider_range(&self, reference: f64) -> RangeInclusive<f64> {
        let (lo, hi) = (*self.range.start(), *self.range.end());
        match self.scale {
            Scale::Log if reference > 0.0 => {
                (reference / 10.0).max(lo)..=(reference * 10.0).min(hi)
            }
            Scale::Log => lo..=hi * 1e-2,
            _ => lo..=hi,
        }
    }

    /// The smallest positive value of the logarithmic slider over `range`.
    pub fn log_floor(range: &RangeInclusive<f64>) -> f64 {
        let (lo, hi) = (*range.start(), *range.end());
        if lo > 0.0 { lo } else { hi * LOG_FLOOR }
    }

    /// The tooltip in `units`: symbol, meaning, unit, range and tag, and
    /// why a unit stays the paper's in SI ([`Shown::note`]).
    pub fn tooltip(&self, units: UnitSystem) -> String {
        let shown = self.shown(units);
        let unit = if self.unit.is_empty() {
            "dimensionless".to_string()
        } else {
            shown.symbol.to_string()
        };
        let range = self.shown_range(units);
        let note = shown.note.map_or(String::new(), |n| format!("\n{n}"));
        format!(
            "{} — {}\nUnit: {unit}. Allowed here: {} … {}.{note}\nMODEL.md {}",
            self.symbol,
            self.meaning,
            range.start(),
            range.end(),
            self.tag
        )
    }
}

/// The number of rows in `group`.
const fn count(group: Group) -> usize {
    let (mut i, mut n) = (0, 0);
    while i < INPUTS.len() {
        if INPUTS[i].group as u8 == group as u8 {
            n += 1;
        }
        i += 1;
    }
    n
}

/// The fields of the rows in `group`, in table order (`N` = [`count`]).
const fn fields<const N: usize>(group: Group) -> [Field; N] {
    const BLANK: Field = Field {
        label: "",
        symbol: "",
        unit: "",
        file_unit: "",
        meaning: "",
        tag: "",
        range: 0.0..=0.0,
        scale: Scale::NumberOnly,
        get: |p| &mut p.vehicle.weight_n,
        path: "",
    };
    let mut out = [BLANK; N];
    let (mut i, mut n) = (0, 0);
    while i < INPUTS.len() {
        if INPUTS[i].group as u8 == group as u8 {
            out[n] = Field::of(&INPUTS[i]);
            n += 1;
        }
        i += 1;
    }
    out
}

static SINKAGE: [Field; count(Group::SoilSinkage)] = fields(Group::SoilSinkage);
static SHEAR: [Field; count(Group::SoilShear)] = fields(Group::SoilShear);
static SLIP_SINKAGE: [Field; count(Group::SoilSlipSinkage)] = fields(Group::SoilSlipSinkage);
static BULLDOZING: [Field; count(Group::SoilBulldozing)] = fields(Group::SoilBulldozing);
static DIMENSIONS: [Field; count(Group::Vehicle)] = fields(Group::Vehicle);

/// Soil: pressure–sinkage constants.
pub static SOIL_SINKAGE: &[Field] = &SINKAGE;

/// Soil: the two Janosi–Hanamoto shear sets.
pub static SOIL_SHEAR: &[Field] = &SHEAR;

/// Soil: the two slip-sinkage sets.
pub static SOIL_SLIP_SINKAGE: &[Field] = &SLIP_SINKAGE;

/// Soil: bulldozing constants.
pub static SOIL_BULLDOZING: &[Field] = &BULLDOZING;

/// Vehicle dimensions and mass (road rollers are edited separately).
pub static VEHICLE: &[Field] = &DIMENSIONS;

/// Every table, for tests that walk all fields.
pub fn all_tables() -> [&'static [Field]; 5] {
    [
        SOIL_SINKAGE,
        SOIL_SHEAR,
        SOIL_SLIP_SINKAGE,
        SOIL_BULLDOZING,
        VEHICLE,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::preset::{Preset, builtin};

    /// Every built-in preset's values lie inside the control ranges, so
    /// loading one never clamps a value the user did not touch.
    #[test]
    fn builtin_values_fit_the_control_ranges() {
        for b in builtin() {
            let mut raw = b.load().unwrap().to_raw();
            for table in all_tables() {
                for f in table {
                    let v = *(f.get)(&mut raw);
                    assert!(
                        f.range.contains(&v),
                        "{}: {} = {v} outside {:?}",
                        b.id,
                        f.label,
                        f.range
                    );
                }
            }
        }
    }

    /// Where a value sits along a slider over `range`, 0 (left) … 1
    /// (right), as egui maps it: linear, or logarithmic from the range's
    /// start (from `Field::log_floor` where it starts at zero).
    fn travel(f: &Field, range: &RangeInclusive<f64>, v: f64) -> f64 {
        let (lo, hi) = (*range.start(), *range.end());
        match f.scale {
            Scale::Log => {
                let floor = Field::log_floor(range);
                (v.max(floor) / floor).ln() / (hi / floor).ln()
            }
            _ => (v - lo) / (hi - lo),
        }
    }

    /// Each slider's scale suits its range: every built-in preset's value
    /// sits inside the travel of a linear slider over the field's range,
    /// not squashed against an end (a value at the range's start, such as
    /// zero cohesion, excepted); on a logarithmic slider it sits in the
    /// middle (its travel is two decades around the loaded value). On a
    /// linear slider over 1e-4 … 1e4, k1 = 0.278 would sit at 3e-5 of the
    /// way. And another preset's value, out of this one's slider travel, is
    /// kept by the number box (the slider's ends only stop a drag).
    #[test]
    fn every_builtin_value_sits_inside_its_slider() {
        for b in builtin() {
            let mut raw = b.load().unwrap().to_raw();
            for table in all_tables() {
                for f in table.iter().filter(|f| f.scale != Scale::NumberOnly) {
                    let v = *(f.get)(&mut raw);
                    let range = f.slider_range(v);
                    assert!(
                        f.range.contains(range.start()) && f.range.contains(range.end()),
                        "{}: {} slider {range:?} outside {:?}",
                        b.id,
                        f.label,
                        f.range
                    );
                    if v == *f.range.start() {
                        continue;
                    }
                    let t = travel(f, &range, v);
                    let (lo_t, hi_t) = match f.scale {
                        Scale::Log => (0.2, 0.8),
                        _ => (0.02, 0.98),
                    };
                    assert!(
                        (lo_t..=hi_t).contains(&t),
                        "{}: {} = {v} at {t:.4} of its {:?} slider {range:?}",
                        b.id,
                        f.label,
                        f.scale
                    );
                }
            }
        }
    }

    /// Only the CG offset has no slider (its range, ±1000 cm, is far wider
    /// than the ±D/2 the preset check allows); every soil constant has one.
    #[test]
    fn every_soil_constant_has_a_slider() {
        for table in [SOIL_SINKAGE, SOIL_SHEAR, SOIL_SLIP_SINKAGE, SOIL_BULLDOZING] {
            for f in table {
                assert_ne!(f.scale, Scale::NumberOnly, "{}", f.label);
            }
        }
        let number_only: Vec<&str> = VEHICLE
            .iter()
            .filter(|f| f.scale == Scale::NumberOnly)
            .map(|f| f.label)
            .collect();
        assert_eq!(number_only.len(), 1, "{number_only:?}");
    }

    /// Each accessor reaches a distinct field: writing a marker through one
    /// changes exactly one validated parameter.
    #[test]
    fn paths_name_the_preset_fields_and_the_library_estimates() {
        let paths: Vec<&str> = all_tables()
            .iter()
            .flat_map(|t| t.iter())
            .map(|f| f.path)
            .collect();
        for p in &paths {
            assert!(
                p.starts_with("soil.") || p.starts_with("vehicle.") || p.starts_with("operation."),
                "{p}"
            );
        }
        // The path reaches the field its accessor reaches.
        let raw = crate::preset::load_builtin("model_bulldozer")
            .unwrap()
            .to_raw();
        let json = serde_json::to_value(&raw).unwrap();
        for f in all_tables().iter().flat_map(|t| t.iter()) {
            let mut r = raw.clone();
            let v = *(f.get)(&mut r);
            let at = f.path.split('.').fold(&json, |j, k| &j[k]);
            assert_eq!(at.as_f64(), Some(v), "{}", f.path);
        }
        for s in crate::library::soils() {
            for e in s.estimates() {
                assert!(paths.contains(&e.field), "{}: {}", s.id, e.field);
            }
        }
    }

    #[test]
    fn accessors_are_distinct() {
        let base = builtin()[0].load().unwrap().to_raw();
        let mut seen = std::collections::HashSet::new();
        for table in all_tables() {
            for f in table {
                let mut raw = base.clone();
                *(f.get)(&mut raw) += 1e-3;
                assert_ne!(raw, base, "{}", f.label);
                let dump = format!("{raw:?}");
                assert!(seen.insert(dump), "{} aliases another field", f.label);
                let _ = Preset::try_from(raw);
            }
        }
    }

    /// In SI every field shows its file value converted (its unit's SI
    /// form and factor, written out here), its range too, and a value
    /// shown is written back as the file value; the paper's units show the
    /// file's number itself. The soil moduli whose SI form needs an
    /// exponent stay in file units and say so.
    #[test]
    fn every_input_row_in_si_is_the_file_value_converted() {
        use crate::units::UnitSystem::{Paper, Si};
        let si = |unit: &'static str| match unit {
            "N" => ("kN", 1e-3),
            "cm" => ("m", 1e-2),
            "N/cm²" => ("kPa", 10.0),
            "N/cm³" => ("kN/m³", 1e3),
            "1/cm" => ("1/m", 1e2),
            "cm/s" => ("km/h", 0.036),
            u => (u, 1.0),
        };
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1e-300);
        for b in builtin() {
            let mut raw = b.load().unwrap().to_raw();
            for f in all_tables().iter().flat_map(|t| t.iter()) {
                let file = *(f.get)(&mut raw);
                let (symbol, factor) = si(f.file_unit);
                let shown = f.shown(Si);
                assert_eq!(shown.symbol, symbol, "{}", f.path);
                assert!(close(shown.value(file), file * factor), "{}", f.path);
                assert!(close(shown.to_file(shown.value(file)), file), "{}", f.path);
                let range = f.shown_range(Si);
                assert!(close(*range.end(), f.range.end() * factor), "{}", f.path);
                assert_eq!(f.shown(Paper).value(file), file, "{}", f.path);
                assert_eq!(f.shown(Paper).to_file(file), file, "{}", f.path);
                if factor == 1.0 && !f.file_unit.is_empty() && f.file_unit != "°" {
                    assert!(f.tooltip(Si).contains("paper's units"), "{}", f.path);
                }
            }
        }
        let w = VEHICLE
            .iter()
            .find(|f| f.path == "vehicle.weight_n")
            .unwrap();
        assert_eq!(w.suffix(Si), " kN");
        assert!(w.tooltip(Si).contains("Unit: kN."), "{}", w.tooltip(Si));
    }
}
