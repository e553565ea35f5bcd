//! The allowed range of every numeric input, in file units (degrees for
//! angles), by name: each constant is the range of its row of the table of
//! inputs ([`crate::inputs::INPUTS`]), which the preset validator (so a
//! preset file, a CLI option and a share link), the app's controls
//! (`app::fields`) and the fit's bounds obey alike, and whose bounds the
//! error message names.
//!
//! The ranges are physical ones, wide enough for a model bulldozer of a few
//! hundred newtons and a 100-tonne crawler, narrow enough that no
//! intermediate of the model overflows (issue 8: `c1L = 1e308` or
//! `D = 1e308` used to pass and end in a NaN or a 65-s solve).

pub use crate::inputs::Limit;
use crate::inputs::range_of;

// Soil (MODEL.md §2).
pub const K1: Limit = range_of("soil.k1");
pub const N1: Limit = range_of("soil.n1");
pub const K2: Limit = range_of("soil.k2");
pub const N2: Limit = range_of("soil.n2");
pub const SHEAR_COHESION: Limit = range_of("soil.shear_long.cohesion_n_per_cm2");
pub const SHEAR_FRICTION: Limit = range_of("soil.shear_long.friction");
pub const SHEAR_MODULUS: Limit = range_of("soil.shear_long.modulus_per_cm");
pub const SLIP_C0: Limit = range_of("soil.slip_sinkage_long.c0");
pub const SLIP_C1: Limit = range_of("soil.slip_sinkage_long.c1");
pub const SLIP_C2: Limit = range_of("soil.slip_sinkage_long.c2");
pub const UNIT_WEIGHT: Limit = range_of("soil.unit_weight_n_per_cm3");
pub const COHESION: Limit = range_of("soil.cohesion_n_per_cm2");
pub const FRICTION_ANGLE_DEG: Limit = range_of("soil.friction_angle_deg");
// Vehicle (MODEL.md §2).
pub const WEIGHT: Limit = range_of("vehicle.weight_n");
pub const CONTACT_LENGTH: Limit = range_of("vehicle.contact_length_cm");
pub const TRACK_WIDTH: Limit = range_of("vehicle.track_width_cm");
pub const TRACK_GAUGE: Limit = range_of("vehicle.track_gauge_cm");
pub const CG_HEIGHT: Limit = range_of("vehicle.cg_height_cm");
pub const CG_OFFSET: Limit = range_of("vehicle.cg_offset_cm");
pub const HITCH_HEIGHT: Limit = range_of("vehicle.hitch_height_cm");
pub const HITCH_DISTANCE: Limit = range_of("vehicle.hitch_distance_cm");
pub const MAX_DEFLECTION: Limit = range_of("vehicle.max_track_deflection_cm");
pub const TRACK_TENSION: Limit = range_of("vehicle.track_tension_n");
pub const IDLER_RADIUS: Limit = range_of("vehicle.idler_radius_cm");
pub const SPROCKET_RADIUS: Limit = range_of("vehicle.sprocket_radius_cm");
pub const ROLLER_RADIUS: Limit = range_of("vehicle.road_roller_radius_cm");

// The operating point (MODEL.md §2, §8): rows of the table with no fixed
// range, bounded by the validator's rules ([`crate::inputs::Rule`]). Their
// numbers are written here once; the preset validator (`preset`) and the
// measurement reader (`measured`) check them.
/// The steering ratio `K` in `[1, 20]`, closed (`Rule::SteeringRatio`).
pub const STEERING_RATIO: Limit = Limit::new(1.0, 20.0);
/// The traction angle's bound in degrees, open: `|α| < 90°`
/// (`Rule::TractionAngle`).
pub const TRACTION_ANGLE_ABS_DEG: f64 = 90.0;
/// The outer slip's bound, open: `|i_o| < 1` (`Rule::OuterSlip`).
pub const OUTER_SLIP_ABS: f64 = 1.0;
/// The drawbar pull's bound as a multiple of the vehicle weight:
/// `|T4| ≤ 10·W` (`Rule::DrawbarPull`).
pub const DRAWBAR_PULL_PER_WEIGHT: f64 = 10.0;

/// The range of the input at a preset path (`soil.k1`,
/// `soil.shear_lat.friction`, `vehicle.weight_n`), for the numbers that
/// have one range of their own (their row's [`crate::inputs::Input::range`]);
/// `None` for the others (road roller positions, bounded by the contact
/// length; the operation, bounded by the preset validator's rules).
pub fn of_path(path: &str) -> Option<Limit> {
    crate::inputs::find(path)?.0.range
}
