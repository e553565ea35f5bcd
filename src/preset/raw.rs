//! The file format: the raw serde types of a preset file ([`RawPreset`] and
//! its parts), which mirror the file one to one (units in the field names,
//! angles in degrees, optional fields with defaults, `deny_unknown_fields`
//! everywhere). `Default` is a blank (zeros) that the validator's copies
//! fill, not a valid preset.

use serde::{Deserialize, Serialize};

use crate::params::{Closure, Mode};

/// Default number of sections per track (MODEL.md §2, "Numerics").
pub const DEFAULT_SECTIONS: usize = 100;

/// A preset file as written: metadata, vehicle, soil and operating point.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawPreset {
    /// Short human-readable name (shown in the GUI's preset list).
    pub name: String,
    /// One or two sentences: what vehicle, what soil, where the numbers come from.
    pub description: String,
    /// Vehicle geometry and mass (MODEL.md §2, "Vehicle").
    pub vehicle: RawVehicle,
    /// Soil constants (MODEL.md §2, "Soil").
    pub soil: RawSoil,
    /// Operating point and numerics (MODEL.md §2, "Operation").
    pub operation: RawOperation,
}

/// Vehicle geometry and mass as written in a preset (MODEL.md §2, "Vehicle").
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawVehicle {
    /// `W`, vehicle weight, N. > 0. (MODEL.md §2, eq. 2)
    pub weight_n: f64,
    /// `D`, contact length, front idler bottom to rear sprocket bottom, cm. > 0. (MODEL.md §2, G1)
    pub contact_length_cm: f64,
    /// `B`, width of one track, cm. > 0. (MODEL.md §2, R1)
    pub track_width_cm: f64,
    /// `C`, track gauge, centre to centre, cm. > B (tracks must not overlap). (MODEL.md §2, K3)
    pub track_gauge_cm: f64,
    /// `Hg`, height of the centre of gravity above track bottom, cm. ≥ 0. (MODEL.md §2, eq. 4)
    pub cg_height_cm: f64,
    /// `x_g`, longitudinal offset of the centre of gravity from mid-contact,
    /// forward positive, cm. |x_g| < D/2. Optional, default 0. (MODEL.md §2, eq. 5, 6b)
    #[serde(default)]
    pub cg_offset_cm: f64,
    /// `Hdp`, drawbar hitch height above track bottom, cm. ≥ 0. (MODEL.md §2, eq. 4, 5)
    pub hitch_height_cm: f64,
    /// `Ldp`, horizontal distance from the hitch to the centre of gravity
    /// (hitch behind), cm. ≥ 0. (MODEL.md §2, eq. 5)
    pub hitch_distance_cm: f64,
    /// `X_1 > … > X_m`, road roller positions from mid-contact, forward
    /// positive, cm; strictly decreasing, strictly inside (−D/2, D/2). (MODEL.md §2, G3)
    pub road_roller_x_cm: Vec<f64>,
    /// `δmax`, maximum track deflection between supports, cm. ≥ 0
    /// (0 = non-extendable track). (MODEL.md §2, G4)
    pub max_track_deflection_cm: f64,
    /// `H0`, initial track tension, N. > 0. (MODEL.md §2, G4)
    pub track_tension_n: f64,
    /// Front idler radius, cm. > 0. Drawing only. (MODEL.md §2)
    pub idler_radius_cm: f64,
    /// Rear sprocket radius, cm. > 0. Drawing only. (MODEL.md §2)
    pub sprocket_radius_cm: f64,
    /// Road roller radius, cm. > 0. Drawing only. (MODEL.md §2)
    pub road_roller_radius_cm: f64,
}

/// One Janosi–Hanamoto shear set as written (MODEL.md T1):
/// `τ = (mc + mr·p)(1 − e^(−a·j))`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawShearSet {
    /// `mc`, cohesive shear term, N/cm². ≥ 0. (From Bekker/Wong: `mc = c`.) (MODEL.md T1)
    pub cohesion_n_per_cm2: f64,
    /// `mr`, shear per unit pressure, dimensionless. ≥ 0. (`mr = tan φ`.) (MODEL.md T1)
    pub friction: f64,
    /// `a`, inverse shear deformation modulus, 1/cm. > 0. (`a = 1/K`, K in cm.) (MODEL.md T1)
    pub modulus_per_cm: f64,
}

/// One slip-sinkage set as written (MODEL.md P2): `ΔS_sl = c0·p̄^c1·Δ(J^c2)`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSlipSinkageSet {
    /// `c0`, coefficient, cm / ((N/cm²)^c1 · cm^c2). ≥ 0. (MODEL.md P2)
    pub c0: f64,
    /// `c1`, pressure exponent, dimensionless. ≥ 0. (MODEL.md P2)
    pub c1: f64,
    /// `c2`, sliding-path exponent, dimensionless. In (0, 1]. (MODEL.md P2)
    pub c2: f64,
}

/// Soil constants as written in a preset (MODEL.md §2, "Soil").
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSoil {
    /// `k1`, loading pressure-sinkage modulus, N/cm^(2+n1): `p = k1·s^n1`. > 0. (MODEL.md P1)
    pub k1: f64,
    /// `n1`, loading sinkage exponent, dimensionless. > 0. (MODEL.md P1)
    pub n1: f64,
    /// `k2`, unloading-reloading modulus, N/cm^(2+n2). > 0. (MODEL.md P1)
    pub k2: f64,
    /// `n2`, unloading-reloading exponent, dimensionless. > 0. (MODEL.md P1)
    pub n2: f64,
    /// Longitudinal shear set `mcL, mrL, aL`. (MODEL.md T1)
    pub shear_long: RawShearSet,
    /// Lateral shear set `mcT, mrT, aT`. (MODEL.md T1, T2)
    pub shear_lat: RawShearSet,
    /// Longitudinal slip-sinkage set `c0L, c1L, c2L`. (MODEL.md P2)
    pub slip_sinkage_long: RawSlipSinkageSet,
    /// Lateral slip-sinkage set `c0T, c1T, c2T`. (MODEL.md P2)
    pub slip_sinkage_lat: RawSlipSinkageSet,
    /// `γ`, soil unit weight for bulldozing, N/cm³. ≥ 0. (MODEL.md T2)
    pub unit_weight_n_per_cm3: f64,
    /// `c`, soil cohesion for bulldozing, N/cm². ≥ 0. (MODEL.md T2)
    pub cohesion_n_per_cm2: f64,
    /// `φ`, internal friction angle for bulldozing, **degrees**. In [0, 90). (MODEL.md T2)
    pub friction_angle_deg: f64,
}

/// Operating point and numerics as written (MODEL.md §2, "Operation").
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawOperation {
    /// `K = V_to/V_ti`, steering ratio, dimensionless. In [1, 20]. (MODEL.md K1)
    pub steering_ratio: f64,
    /// `α`, traction (drawbar) angle, **degrees**, positive toward the turn
    /// centre. |α| < 90. (MODEL.md §1, eq. 1, 3)
    pub traction_angle_deg: f64,
    /// The given quantity: `OuterSlip(i_o)` with `i_o` in (−1, 1), or
    /// `DrawbarPull(T4)` with `T4` in N, finite, `|T4| ≤ 10·W`. (MODEL.md §2, §8)
    pub mode: Mode,
    /// `Full` (eq. 6b, default) or `Paper` (eq. 6a). Optional. (MODEL.md §8)
    #[serde(default)]
    pub closure: Closure,
    /// `n`, sections per track. In [10, 4000]. Optional, default 100. (MODEL.md §6)
    #[serde(default = "default_sections")]
    pub sections: usize,
    /// `V_to`, theoretical (sprocket) speed of the outer track, cm/s. In
    /// [0, 3000]. Optional, default 0: the paper's quasi-static model, so
    /// files written before speed entered the model load unchanged (and a
    /// quasi-static case is written without it). (MODEL.md §8a)
    #[serde(default, skip_serializing_if = "is_zero")]
    pub outer_track_speed_cm_s: f64,
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

fn default_sections() -> usize {
    DEFAULT_SECTIONS
}
