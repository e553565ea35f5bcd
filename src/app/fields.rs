//! The table of editable numeric inputs: for each one, where it lives in a
//! [`RawPreset`], its label, symbol, unit, meaning, MODEL.md tag and the
//! range a control lets a user enter. One table drives the inputs panel's
//! soil, vehicle and numerics sections, so every control has a unit and a
//! tooltip by construction.
//!
//! The ranges are the core's ([`crate::limits`]), which the preset
//! validator applies too, so a control, a preset file, a CLI option and a
//! share link accept the same values; cross-field rules (road
//! rollers inside the contact length, CG offset within ±D/2, …) are the
//! preset validator's (`TryFrom<RawPreset>`), whose message the panel shows.

use crate::limits;
use crate::preset::RawPreset;
use std::ops::RangeInclusive;

/// One editable number.
pub struct Field {
    /// Label shown beside the control (also its accessibility label).
    pub label: &'static str,
    /// The symbol in MODEL.md / the paper.
    pub symbol: &'static str,
    /// Unit suffix shown in the control ("" for dimensionless).
    pub unit: &'static str,
    /// What it means, for the tooltip.
    pub meaning: &'static str,
    /// Where MODEL.md defines or uses it.
    pub tag: &'static str,
    /// Values the control accepts.
    pub range: RangeInclusive<f64>,
    /// Accessor into the raw preset.
    pub get: fn(&mut RawPreset) -> &mut f64,
}

impl Field {
    /// The tooltip: symbol, meaning, unit and tag.
    pub fn tooltip(&self) -> String {
        let unit = if self.unit.is_empty() {
            "dimensionless".to_string()
        } else {
            self.unit.trim().to_string()
        };
        format!(
            "{} — {}\nUnit: {unit}. Allowed here: {} … {}.\nMODEL.md {}",
            self.symbol,
            self.meaning,
            self.range.start(),
            self.range.end(),
            self.tag
        )
    }
}

macro_rules! field {
    ($label:expr, $sym:expr, $unit:expr, $meaning:expr, $tag:expr, $limit:expr, |$p:ident| $path:expr) => {
        Field {
            label: $label,
            symbol: $sym,
            unit: $unit,
            meaning: $meaning,
            tag: $tag,
            range: $limit.lo..=$limit.hi,
            get: |$p: &mut RawPreset| &mut $path,
        }
    };
}

/// Soil: pressure–sinkage constants.
pub static SOIL_SINKAGE: &[Field] = &[
    field!(
        "k1",
        "k1",
        " N/cm^(2+n1)",
        "loading pressure–sinkage modulus, p = k1·s^n1",
        "§2, P1",
        limits::K1,
        |p| p.soil.k1
    ),
    field!(
        "n1",
        "n1",
        "",
        "loading sinkage exponent",
        "§2, P1",
        limits::N1,
        |p| p.soil.n1
    ),
    field!(
        "k2",
        "k2",
        " N/cm^(2+n2)",
        "unloading–reloading modulus",
        "§2, P1",
        limits::K2,
        |p| p.soil.k2
    ),
    field!(
        "n2",
        "n2",
        "",
        "unloading–reloading exponent",
        "§2, P1",
        limits::N2,
        |p| p.soil.n2
    ),
];

/// Soil: the two Janosi–Hanamoto shear sets.
pub static SOIL_SHEAR: &[Field] = &[
    field!(
        "mcL",
        "mc_L",
        " N/cm²",
        "longitudinal cohesive shear term",
        "§2, T1",
        limits::SHEAR_COHESION,
        |p| p.soil.shear_long.cohesion_n_per_cm2
    ),
    field!(
        "mrL",
        "mr_L",
        "",
        "longitudinal friction (shear per unit pressure)",
        "§2, T1",
        limits::SHEAR_FRICTION,
        |p| p.soil.shear_long.friction
    ),
    field!(
        "aL",
        "a_L",
        " 1/cm",
        "longitudinal shear deformation modulus",
        "§2, T1",
        limits::SHEAR_MODULUS,
        |p| p.soil.shear_long.modulus_per_cm
    ),
    field!(
        "mcT",
        "mc_T",
        " N/cm²",
        "lateral cohesive shear term",
        "§2, T1",
        limits::SHEAR_COHESION,
        |p| p.soil.shear_lat.cohesion_n_per_cm2
    ),
    field!(
        "mrT",
        "mr_T",
        "",
        "lateral friction (shear per unit pressure)",
        "§2, T1",
        limits::SHEAR_FRICTION,
        |p| p.soil.shear_lat.friction
    ),
    field!(
        "aT",
        "a_T",
        " 1/cm",
        "lateral shear deformation modulus",
        "§2, T1",
        limits::SHEAR_MODULUS,
        |p| p.soil.shear_lat.modulus_per_cm
    ),
];

/// Soil: the two slip-sinkage sets.
pub static SOIL_SLIP_SINKAGE: &[Field] = &[
    field!(
        "c0L",
        "c0_L",
        "",
        "longitudinal slip-sinkage coefficient (cm per (N/cm²)^c1·cm^c2)",
        "§2, P2",
        limits::SLIP_C0,
        |p| p.soil.slip_sinkage_long.c0
    ),
    field!(
        "c1L",
        "c1_L",
        "",
        "longitudinal slip-sinkage pressure exponent",
        "§2, P2",
        limits::SLIP_C1,
        |p| p.soil.slip_sinkage_long.c1
    ),
    field!(
        "c2L",
        "c2_L",
        "",
        "longitudinal slip-sinkage path exponent (0, 1]",
        "§2, P2",
        limits::SLIP_C2,
        |p| p.soil.slip_sinkage_long.c2
    ),
    field!(
        "c0T",
        "c0_T",
        "",
        "lateral slip-sinkage coefficient",
        "§2, P2",
        limits::SLIP_C0,
        |p| p.soil.slip_sinkage_lat.c0
    ),
    field!(
        "c1T",
        "c1_T",
        "",
        "lateral slip-sinkage pressure exponent",
        "§2, P2",
        limits::SLIP_C1,
        |p| p.soil.slip_sinkage_lat.c1
    ),
    field!(
        "c2T",
        "c2_T",
        "",
        "lateral slip-sinkage path exponent (0, 1]",
        "§2, P2",
        limits::SLIP_C2,
        |p| p.soil.slip_sinkage_lat.c2
    ),
];

/// Soil: bulldozing constants.
pub static SOIL_BULLDOZING: &[Field] = &[
    field!(
        "γ",
        "γ",
        " N/cm³",
        "soil unit weight for bulldozing",
        "§2, T2",
        limits::UNIT_WEIGHT,
        |p| p.soil.unit_weight_n_per_cm3
    ),
    field!(
        "c",
        "c",
        " N/cm²",
        "soil cohesion for bulldozing",
        "§2, T2",
        limits::COHESION,
        |p| p.soil.cohesion_n_per_cm2
    ),
    field!(
        "φ",
        "φ",
        " °",
        "internal friction angle for bulldozing",
        "§2, T2",
        limits::FRICTION_ANGLE_DEG,
        |p| p.soil.friction_angle_deg
    ),
];

/// Vehicle dimensions and mass (road rollers are edited separately).
pub static VEHICLE: &[Field] = &[
    field!(
        "W",
        "W",
        " N",
        "vehicle weight",
        "§2",
        limits::WEIGHT,
        |p| p.vehicle.weight_n
    ),
    field!(
        "D",
        "D",
        " cm",
        "contact length, idler bottom to sprocket bottom",
        "§2, §6",
        limits::CONTACT_LENGTH,
        |p| p.vehicle.contact_length_cm
    ),
    field!(
        "B",
        "B",
        " cm",
        "width of one track",
        "§2",
        limits::TRACK_WIDTH,
        |p| p.vehicle.track_width_cm
    ),
    field!(
        "C",
        "C",
        " cm",
        "track gauge, centre to centre",
        "§2, K1",
        limits::TRACK_GAUGE,
        |p| p.vehicle.track_gauge_cm
    ),
    field!(
        "Hg",
        "Hg",
        " cm",
        "height of the centre of gravity above track bottom",
        "§2, §8",
        limits::CG_HEIGHT,
        |p| p.vehicle.cg_height_cm
    ),
    field!(
        "x_g",
        "x_g",
        " cm",
        "longitudinal CG offset from mid-contact, forward positive",
        "§2, §8",
        limits::CG_OFFSET,
        |p| p.vehicle.cg_offset_cm
    ),
    field!(
        "Hdp",
        "Hdp",
        " cm",
        "drawbar hitch height above track bottom",
        "§2, §8",
        limits::HITCH_HEIGHT,
        |p| p.vehicle.hitch_height_cm
    ),
    field!(
        "Ldp",
        "Ldp",
        " cm",
        "hitch distance behind the centre of gravity",
        "§2, §8",
        limits::HITCH_DISTANCE,
        |p| p.vehicle.hitch_distance_cm
    ),
    field!(
        "δmax",
        "δmax",
        " cm",
        "maximum track deflection between supports (0 = inextensible)",
        "§2, G4",
        limits::MAX_DEFLECTION,
        |p| p.vehicle.max_track_deflection_cm
    ),
    field!(
        "H0",
        "H0",
        " N",
        "initial track tension",
        "§2, G4",
        limits::TRACK_TENSION,
        |p| p.vehicle.track_tension_n
    ),
    field!(
        "idler r",
        "r_idler",
        " cm",
        "front idler radius (drawing only)",
        "§2",
        limits::IDLER_RADIUS,
        |p| p.vehicle.idler_radius_cm
    ),
    field!(
        "sprocket r",
        "r_sprocket",
        " cm",
        "rear sprocket radius (drawing only)",
        "§2",
        limits::SPROCKET_RADIUS,
        |p| p.vehicle.sprocket_radius_cm
    ),
    field!(
        "roller r",
        "r_roller",
        " cm",
        "road roller radius (drawing only)",
        "§2",
        limits::ROLLER_RADIUS,
        |p| p.vehicle.road_roller_radius_cm
    ),
];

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

    /// Each accessor reaches a distinct field: writing a marker through one
    /// changes exactly one validated parameter.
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
}
