//! The units a lab test's column may carry in its name (`sinkage_mm`,
//! `pressure_psi`, `load_lbf`): each suffix with its factor to the unit the
//! readings are kept in (cm for lengths, kPa for pressures and stresses, N
//! for forces, cm² for areas). Exact definitions: 1 in = 2.54 cm, 1 lbf =
//! 0.45359237 kg × 9.80665 m/s², 1 psi = 1 lbf/in², 1 psf = 1 lbf/ft².

/// What a column measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dimension {
    /// Kept in cm.
    Length,
    /// Pressures and stresses, kept in kPa.
    Pressure,
    /// Kept in N.
    Force,
    /// Kept in cm².
    Area,
}

impl Dimension {
    /// The unit the readings are kept in.
    pub fn unit(self) -> &'static str {
        match self {
            Dimension::Length => "cm",
            Dimension::Pressure => "kPa",
            Dimension::Force => "N",
            Dimension::Area => "cm²",
        }
    }

    /// The suffixes this dimension accepts, each with its factor to
    /// [`Dimension::unit`], longest first where one ends another.
    pub fn suffixes(self) -> &'static [(&'static str, f64)] {
        match self {
            Dimension::Length => LENGTHS,
            Dimension::Pressure => PRESSURES,
            Dimension::Force => FORCES,
            Dimension::Area => AREAS,
        }
    }
}

/// cm per inch (exact).
pub const CM_PER_IN: f64 = 2.54;

/// N per pound-force (exact: 0.45359237 kg × 9.80665 m/s²).
pub const N_PER_LBF: f64 = 4.448_221_615_260_5;

/// kPa per psi: one lbf on a square inch.
pub const KPA_PER_PSI: f64 = N_PER_LBF / (CM_PER_IN * CM_PER_IN) * 10.0;

/// kPa per psf: one lbf on a square foot (144 in²).
pub const KPA_PER_PSF: f64 = KPA_PER_PSI / 144.0;

const LENGTHS: &[(&str, f64)] = &[
    ("_mm", 0.1),
    ("_cm", 1.0),
    ("_m", 100.0),
    ("_in", CM_PER_IN),
    ("_mil", CM_PER_IN / 1000.0),
];

const PRESSURES: &[(&str, f64)] = &[
    ("_kpa", 1.0),
    ("_pa", 0.001),
    // 1 N/cm² = 10⁴ N/m² = 10 kPa.
    ("_n_per_cm2", 10.0),
    ("_psi", KPA_PER_PSI),
    ("_psf", KPA_PER_PSF),
];

const FORCES: &[(&str, f64)] = &[("_n", 1.0), ("_kn", 1000.0), ("_lbf", N_PER_LBF)];

const AREAS: &[(&str, f64)] = &[
    ("_cm2", 1.0),
    ("_mm2", 0.01),
    ("_m2", 1.0e4),
    ("_in2", CM_PER_IN * CM_PER_IN),
];

/// The factor of column `name` whose base is `base` (`sinkage` in
/// `sinkage_mm`): `Some` where the rest is a suffix of `dimension`.
pub fn factor_of(name: &str, base: &str, dimension: Dimension) -> Option<f64> {
    let rest = name.strip_prefix(base)?;
    dimension
        .suffixes()
        .iter()
        .find(|(s, _)| *s == rest)
        .map(|(_, f)| *f)
}

/// The suffixes of a dimension in words, for an error: "_mm, _cm, _m, _in,
/// _mil".
pub fn suffix_list(dimension: Dimension) -> String {
    dimension
        .suffixes()
        .iter()
        .map(|(s, _)| *s)
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Hand-worked: 1 psi = 4.4482216 N / 6.4516 cm² = 0.68947573 N/cm²
    /// = 6.8947573 kPa; 1 psf = 6.8947573/144 = 0.04788026 kPa; 1 mil =
    /// 0.00254 cm; 1 in = 2.54 cm; 1 lbf = 4.4482216 N.
    #[test]
    fn conversions_match_hand_worked_values() {
        let f = |name: &str, base: &str, d| factor_of(name, base, d).unwrap();
        assert!((f("pressure_psi", "pressure", Dimension::Pressure) - 6.894_757_3).abs() < 1e-6);
        assert!((f("pressure_psf", "pressure", Dimension::Pressure) - 0.047_880_26).abs() < 1e-8);
        assert!((f("sinkage_mil", "sinkage", Dimension::Length) - 0.00254).abs() < 1e-15);
        assert!((f("plate_width_in", "plate_width", Dimension::Length) - 2.54).abs() < 1e-15);
        assert!((f("load_lbf", "load", Dimension::Force) - 4.448_221_6).abs() < 1e-7);
        assert_eq!(
            f("pressure_n_per_cm2", "pressure", Dimension::Pressure),
            10.0
        );
        assert_eq!(f("load_kn", "load", Dimension::Force), 1000.0);
        assert_eq!(f("plate_area_in2", "plate_area", Dimension::Area), 6.4516);
    }

    #[test]
    fn a_name_without_a_known_suffix_has_no_factor() {
        assert_eq!(factor_of("sinkage_ft", "sinkage", Dimension::Length), None);
        assert_eq!(factor_of("sinkage", "sinkage", Dimension::Length), None);
        assert_eq!(
            factor_of("pressure_kpa", "sinkage", Dimension::Length),
            None
        );
        assert_eq!(suffix_list(Dimension::Force), "_n, _kn, _lbf");
    }
}
