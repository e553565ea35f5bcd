//! The allowed range of every numeric input, in file units (degrees for
//! angles): one table that the preset validator (so a preset file, a CLI
//! option and a share link) and the app's controls (`app::fields`) obey
//! alike, and whose bounds the error message names.
//!
//! The ranges are physical ones, wide enough for a model bulldozer of a few
//! hundred newtons and a 100-tonne crawler, narrow enough that no
//! intermediate of the model overflows (issue 8: `c1L = 1e308` or
//! `D = 1e308` used to pass and end in a NaN or a 65-s solve).

/// A closed range `[lo, hi]` of one input.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limit {
    pub lo: f64,
    pub hi: f64,
}

impl Limit {
    const fn new(lo: f64, hi: f64) -> Limit {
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

// Soil (MODEL.md §2).
pub const K1: Limit = Limit::new(1e-4, 1e4);
pub const N1: Limit = Limit::new(0.05, 5.0);
pub const K2: Limit = Limit::new(1e-4, 1e5);
pub const N2: Limit = Limit::new(0.05, 5.0);
pub const SHEAR_COHESION: Limit = Limit::new(0.0, 100.0);
pub const SHEAR_FRICTION: Limit = Limit::new(0.0, 3.0);
pub const SHEAR_MODULUS: Limit = Limit::new(1e-3, 100.0);
pub const SLIP_C0: Limit = Limit::new(0.0, 10.0);
pub const SLIP_C1: Limit = Limit::new(0.0, 3.0);
pub const SLIP_C2: Limit = Limit::new(0.01, 1.0);
pub const UNIT_WEIGHT: Limit = Limit::new(0.0, 0.1);
pub const COHESION: Limit = Limit::new(0.0, 100.0);
pub const FRICTION_ANGLE_DEG: Limit = Limit::new(0.0, 60.0);
// Vehicle (MODEL.md §2).
pub const WEIGHT: Limit = Limit::new(1.0, 1e7);
pub const CONTACT_LENGTH: Limit = Limit::new(1.0, 2000.0);
pub const TRACK_WIDTH: Limit = Limit::new(0.5, 500.0);
pub const TRACK_GAUGE: Limit = Limit::new(1.0, 2000.0);
pub const CG_HEIGHT: Limit = Limit::new(0.0, 1000.0);
pub const CG_OFFSET: Limit = Limit::new(-1000.0, 1000.0);
pub const HITCH_HEIGHT: Limit = Limit::new(0.0, 1000.0);
pub const HITCH_DISTANCE: Limit = Limit::new(0.0, 2000.0);
pub const MAX_DEFLECTION: Limit = Limit::new(0.0, 50.0);
pub const TRACK_TENSION: Limit = Limit::new(1e-3, 1e7);
pub const IDLER_RADIUS: Limit = Limit::new(0.1, 200.0);
pub const SPROCKET_RADIUS: Limit = Limit::new(0.1, 200.0);
pub const ROLLER_RADIUS: Limit = Limit::new(0.1, 100.0);
