//! Display units: the numbers a person reads, in *the paper's* units (N,
//! cm, N·cm, N/cm², cm/s: the units of the files, the model and the
//! records) or in *SI* (kN, m, kN·m, kPa, km/h: the units an engineer of a
//! real vehicle thinks in).
//!
//! Only what is shown changes: JSON and CSV records keep the file units
//! (the unit is in every key), the model computes in them, and an edit in
//! SI is written back to the file in file units ([`Shown::to_file`]).
//!
//! Each unit has a [`Shown`]: its display symbol, the factor (display =
//! file × factor) and the decimals to add to the file unit's (a kN needs
//! more decimals than an N for the same number). [`of_output`] converts an
//! output's [`Unit`]; [`of_input`] an input's unit string (the rows of
//! [`crate::inputs::INPUTS`]).
//!
//! **Units that depend on another input stay in file units.** The soil's
//! moduli k1 in N/cm^(2+n1) and k2 in N/cm^(2+n2), and the slip-sinkage
//! coefficients c0 in cm/((N/cm²)^c1·cm^c2), have SI forms whose factor
//! depends on an exponent (k1 in kN/m^(2+n1) is k1 × 10·100^n1). Converting
//! them with the current exponent would make their number move while the
//! user drags n1 (or c1, c2), with the modulus itself untouched, and a
//! slider of k1 would write back through a factor that changes under it.
//! The soil tables and the papers give them in these units, so the app and
//! the CLI show the file's number and say in the tooltip that it is in the
//! paper's units ([`Shown::note`]).
//!
//! **The default follows the vehicle** ([`UnitSystem::for_vehicle`]): a
//! vehicle under [`UnitSystem::PAPER_WEIGHT_LIMIT_N`] (10 kN, a mass of
//! about a tonne) is a laboratory model such as the paper's bulldozer
//! (582 N) and is shown in the paper's units; anything heavier is a real
//! vehicle (the presets' M113, 108.6 kN; a dozer, 180 kN) and is shown in
//! SI.

use crate::output::{Output, Unit};
use crate::solution::OperatingPoint;
use serde::{Deserialize, Serialize};

/// `n` with a comma between thousands, as a count is shown: 10,000.
pub fn thousands(n: usize) -> String {
    let digits = n.to_string();
    let mut s = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            s.push(',');
        }
        s.push(c);
    }
    s
}

/// Which units the numbers are shown in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum UnitSystem {
    /// The paper's units, those of the files: N, cm, N·cm, N/cm², cm/s.
    Paper,
    /// SI with engineering prefixes: kN, m, kN·m, kPa, km/h.
    Si,
}

impl UnitSystem {
    /// The weight below which a vehicle is a laboratory model and shown in
    /// the paper's units: 10 kN (about a tonne). The paper's model weighs
    /// 582 N, the lightest real vehicle of the presets 108.6 kN.
    pub const PAPER_WEIGHT_LIMIT_N: f64 = 10_000.0;

    /// The default for a vehicle of weight `weight_n` (N): the paper's
    /// units for a laboratory model, SI for a real vehicle.
    pub fn for_vehicle(weight_n: f64) -> UnitSystem {
        if weight_n < Self::PAPER_WEIGHT_LIMIT_N {
            UnitSystem::Paper
        } else {
            UnitSystem::Si
        }
    }

    /// The name the CLI takes: "paper" or "si".
    pub fn name(self) -> &'static str {
        match self {
            UnitSystem::Paper => "paper",
            UnitSystem::Si => "si",
        }
    }
}

impl std::str::FromStr for UnitSystem {
    type Err = String;
    /// "si" or "paper" (any case).
    fn from_str(s: &str) -> Result<UnitSystem, String> {
        match s.to_ascii_lowercase().as_str() {
            "si" => Ok(UnitSystem::Si),
            "paper" => Ok(UnitSystem::Paper),
            _ => Err(format!("unknown unit system `{s}`: si or paper")),
        }
    }
}

/// The user's choice of units: follow the vehicle, or one system always.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum UnitChoice {
    /// [`UnitSystem::for_vehicle`] of the current vehicle.
    #[default]
    FollowVehicle,
    /// Always this system.
    Fixed(UnitSystem),
}

impl UnitChoice {
    /// The system for a vehicle of weight `weight_n` (N).
    pub fn system(self, weight_n: f64) -> UnitSystem {
        match self {
            UnitChoice::FollowVehicle => UnitSystem::for_vehicle(weight_n),
            UnitChoice::Fixed(s) => s,
        }
    }
}

/// How a file unit is shown in a unit system. The decimals added suit a
/// real vehicle (16.2451 kN·m, not 16.245108); a small number gets more
/// ([`Shown::decimals`]) so that it keeps three significant figures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shown {
    /// The unit's symbol on screen ("" for dimensionless).
    pub symbol: &'static str,
    /// display value = file value × factor.
    pub factor: f64,
    /// Decimals to add to those of the file unit.
    pub extra_decimals: usize,
    /// Why a unit is kept in file units in SI (its tooltip says so).
    pub note: Option<&'static str>,
}

/// Why the soil's exponent-dependent units are not converted.
pub const KEPT_NOTE: &str = "Shown in the paper's units in SI too: its SI form depends on an exponent, \
     so a converted number would change when the exponent does.";

impl Shown {
    /// A unit shown as it is written.
    const fn same(symbol: &'static str) -> Shown {
        Shown {
            symbol,
            factor: 1.0,
            extra_decimals: 0,
            note: None,
        }
    }

    /// A unit converted by `factor`, with `extra_decimals`.
    const fn to(symbol: &'static str, factor: f64, extra_decimals: usize) -> Shown {
        Shown {
            symbol,
            factor,
            extra_decimals,
            note: None,
        }
    }

    /// The decimals to show a file value `file` with, for a file unit's
    /// `decimals`: those plus [`Shown::extra_decimals`]; where that leaves
    /// fewer than three significant figures of a converted number (the
    /// paper's 287.3 N·cm as 0.0029 kN·m), more, down to the file unit's
    /// own resolution (0.00287 kN·m).
    pub fn decimals(&self, file: f64, decimals: usize) -> usize {
        let base = decimals + self.extra_decimals;
        let v = self.value(file).abs();
        if self.factor >= 1.0 || v == 0.0 || !v.is_finite() {
            return base;
        }
        let finest = decimals + (-self.factor.log10()).ceil() as usize;
        let figures = v.log10().floor() as i64 + 1 + base as i64;
        (base + (3 - figures).max(0) as usize).min(finest.max(base))
    }

    /// The display value of a file value.
    pub fn value(&self, file: f64) -> f64 {
        file * self.factor
    }

    /// The file value of a display value (an edit written back).
    pub fn to_file(&self, shown: f64) -> f64 {
        shown / self.factor
    }

    /// The symbol after a number: a space and the symbol, or "".
    pub fn suffix(&self) -> String {
        if self.symbol.is_empty() {
            String::new()
        } else {
            format!(" {}", self.symbol)
        }
    }

    /// "12.35 kN": a file value shown with `decimals` (the file unit's;
    /// [`Shown::extra_decimals`] are added), "∞" for +∞, "—" for any other
    /// non-finite value.
    pub fn text(&self, file: f64, decimals: usize) -> String {
        let v = self.value(file);
        let number = if v == f64::INFINITY {
            "∞".to_string()
        } else if !v.is_finite() {
            "—".to_string()
        } else {
            format!("{v:.*}", self.decimals(file, decimals))
        };
        format!("{number}{}", self.suffix())
    }
}

/// km/h per cm/s (3600 s/h over 100,000 cm/km): the one factor between
/// the file's speed unit and the one people drive in.
pub const KM_H_PER_CM_S: f64 = 0.036;

/// How an output's unit is shown in `system`.
pub fn of_output(unit: Unit, system: UnitSystem) -> Shown {
    match (system, unit) {
        (UnitSystem::Paper, u) => Shown::same(u.symbol()),
        (UnitSystem::Si, Unit::Cm) => Shown::to("m", 1e-2, 2),
        (UnitSystem::Si, Unit::Newton) => Shown::to("kN", 1e-3, 2),
        (UnitSystem::Si, Unit::NewtonCm) => Shown::to("kN·m", 1e-5, 3),
        (UnitSystem::Si, Unit::PerCm) => Shown::to("1/m", 1e2, 0),
        (UnitSystem::Si, Unit::CmPerS) => Shown::to("km/h", KM_H_PER_CM_S, 1),
        (UnitSystem::Si, u @ (Unit::One | Unit::Degree | Unit::DegreePerS | Unit::Gee)) => {
            Shown::same(u.symbol())
        }
    }
}

/// How an input's unit string (file units, as in
/// [`crate::inputs::Input::unit`]) is shown in `system`. Units not listed
/// (the exponent-dependent soil moduli, module doc) are shown as written,
/// with [`KEPT_NOTE`] in SI.
pub fn of_input(unit: &'static str, system: UnitSystem) -> Shown {
    if system == UnitSystem::Paper {
        return Shown::same(unit);
    }
    match unit {
        "N" => of_output(Unit::Newton, system),
        "cm" => of_output(Unit::Cm, system),
        "N·cm" => of_output(Unit::NewtonCm, system),
        "1/cm" => of_output(Unit::PerCm, system),
        "cm/s" => of_output(Unit::CmPerS, system),
        // 1 N/cm² = 10 kN/m² = 10 kPa.
        "N/cm²" => Shown::to("kPa", 10.0, 0),
        // 1 N/cm³ = 1e-3 kN / 1e-6 m³ = 1000 kN/m³.
        "N/cm³" => Shown::to("kN/m³", 1e3, 0),
        "" | "°" | "°/s" | "g" => Shown::same(unit),
        _ => Shown {
            note: Some(KEPT_NOTE),
            ..Shown::same(unit)
        },
    }
}

/// A file value of an output's unit as text in `system` ("15.81 kN·m").
pub fn output_text(unit: Unit, file: f64, decimals: usize, system: UnitSystem) -> String {
    of_output(unit, system).text(file, decimals)
}

/// A file value of an input's unit as text in `system` ("0.58 kN").
pub fn input_text(unit: &'static str, file: f64, decimals: usize, system: UnitSystem) -> String {
    of_input(unit, system).text(file, decimals)
}

/// An output's value at `p` in `system` (its file value × the factor).
pub fn output_value(o: &Output, p: &OperatingPoint, system: UnitSystem) -> f64 {
    of_output(o.quantity.unit, system).value(o.value(p))
}

/// An output's value at `p` as the numbers panel shows it, without the
/// unit: the row's decimals plus the unit's, "∞ (straight)" for an
/// infinite turning radius.
pub fn output_number(o: &Output, p: &OperatingPoint, system: UnitSystem) -> String {
    let shown = of_output(o.quantity.unit, system);
    let file = o.value(p);
    let x = shown.value(file);
    if x == f64::INFINITY {
        "∞ (straight)".to_string()
    } else {
        format!("{x:.*}", shown.decimals(file, o.quantity.decimals))
    }
}

/// A plot axis in `system`: "R (m)", "i_i (–)".
pub fn axis(o: &Output, system: UnitSystem) -> String {
    let unit = match o.quantity.unit {
        Unit::One => "–",
        u => of_output(u, system).symbol,
    };
    format!("{} ({unit})", o.symbol())
}

#[cfg(test)]
mod tests {
    use super::*;
    use UnitSystem::{Paper, Si};

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * b.abs().max(1.0)
    }

    #[test]
    fn si_conversions_of_the_outputs() {
        let cases = [
            (Unit::Newton, 1000.0, 1.0, "kN"),
            (Unit::Cm, 100.0, 1.0, "m"),
            (Unit::NewtonCm, 1.0, 1e-5, "kN·m"),
            (Unit::NewtonCm, 1_581_233.0, 15.81233, "kN·m"),
            (Unit::PerCm, 0.01, 1.0, "1/m"),
            (Unit::CmPerS, 100.0, 3.6, "km/h"),
            (Unit::One, 0.25, 0.25, ""),
            (Unit::Degree, 3.0, 3.0, "°"),
            (Unit::DegreePerS, 3.0, 3.0, "°/s"),
            (Unit::Gee, 0.3, 0.3, "g"),
        ];
        for (unit, file, want, symbol) in cases {
            let s = of_output(unit, Si);
            assert!(close(s.value(file), want), "{unit:?}: {}", s.value(file));
            assert_eq!(s.symbol, symbol);
            assert!(close(s.to_file(s.value(file)), file), "{unit:?}");
            let p = of_output(unit, Paper);
            assert_eq!((p.factor, p.symbol), (1.0, unit.symbol()));
        }
    }

    #[test]
    fn si_conversions_of_the_inputs() {
        let cases = [
            ("N", 582.0, 0.582, "kN"),
            ("cm", 33.0, 0.33, "m"),
            ("N/cm²", 1.0, 10.0, "kPa"),
            ("N/cm³", 0.015, 15.0, "kN/m³"),
            ("1/cm", 2.0, 200.0, "1/m"),
            ("cm/s", 100.0, 3.6, "km/h"),
            ("°", 10.0, 10.0, "°"),
            ("", 0.4, 0.4, ""),
        ];
        for (unit, file, want, symbol) in cases {
            let s = of_input(unit, Si);
            assert!(close(s.value(file), want), "{unit}: {}", s.value(file));
            assert_eq!((s.symbol, s.note), (symbol, None), "{unit}");
            assert_eq!(of_input(unit, Paper).factor, 1.0);
        }
        // Every unit of the table converts or is kept with the note.
        for input in crate::inputs::INPUTS {
            let s = of_input(input.unit, Si);
            if s.note.is_some() {
                assert_eq!((s.factor, s.symbol), (1.0, input.unit), "{}", input.path);
                assert!(input.unit.contains('^'), "{}", input.path);
            } else {
                assert!(!s.symbol.contains("cm"), "{}: {}", input.path, s.symbol);
            }
        }
        for kept in ["N/cm^(2+n1)", "N/cm^(2+n2)", "cm/((N/cm²)^c1·cm^c2)"] {
            assert_eq!(of_input(kept, Si).note, Some(KEPT_NOTE));
        }
    }

    #[test]
    fn text_adds_the_unit_and_decimals() {
        assert_eq!(output_text(Unit::Newton, 12345.67, 2, Si), "12.3457 kN");
        // A small number keeps three figures (a laboratory model in SI).
        assert_eq!(output_text(Unit::NewtonCm, 287.3, 1, Si), "0.00287 kN·m");
        assert_eq!(
            output_text(Unit::NewtonCm, 1_624_510.8, 1, Si),
            "16.2451 kN·m"
        );
        assert_eq!(output_text(Unit::NewtonCm, 0.0, 1, Si), "0.0000 kN·m");
        assert_eq!(output_text(Unit::Newton, 12345.67, 2, Paper), "12345.67 N");
        assert_eq!(output_text(Unit::Cm, f64::INFINITY, 2, Si), "∞ m");
        assert_eq!(output_text(Unit::One, 0.25, 2, Si), "0.25");
        assert_eq!(input_text("N/cm²", 0.43, 2, Si), "4.30 kPa");
    }

    #[test]
    fn the_default_follows_the_vehicle() {
        assert_eq!(UnitSystem::for_vehicle(582.0), Paper);
        assert_eq!(UnitSystem::for_vehicle(9_999.0), Paper);
        assert_eq!(UnitSystem::for_vehicle(10_000.0), Si);
        assert_eq!(UnitSystem::for_vehicle(108_600.0), Si);
        assert_eq!(UnitChoice::default().system(582.0), Paper);
        assert_eq!(UnitChoice::Fixed(Si).system(582.0), Si);
        assert_eq!("SI".parse::<UnitSystem>(), Ok(Si));
        assert_eq!("paper".parse::<UnitSystem>(), Ok(Paper));
        assert!("imperial".parse::<UnitSystem>().is_err());
    }
}
