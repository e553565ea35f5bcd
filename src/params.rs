//! Validated model parameters: vehicle, soil and operating point.
//!
//! These are the types the model and solver take. They are built only from a
//! raw preset ([`crate::preset::RawPreset`]) through `TryFrom`, which checks
//! every field once, at the edge; everything downstream may assume the
//! invariants documented here. Units are in the field names (N, cm, rad);
//! see `MODEL.md` §2 for the meaning of each symbol. Each number's path,
//! range and unit are its row of [`crate::inputs::INPUTS`].

use serde::{Deserialize, Serialize};

/// Vehicle geometry and mass (MODEL.md §2, "Vehicle").
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Vehicle {
    /// `W`, vehicle weight, N. > 0.
    pub weight_n: f64,
    /// `D`, contact length (front idler bottom to rear sprocket bottom), cm. > 0.
    pub contact_length_cm: f64,
    /// `B`, width of one track, cm. > 0.
    pub track_width_cm: f64,
    /// `C`, track gauge (centre to centre), cm. > 0.
    pub track_gauge_cm: f64,
    /// `Hg`, height of the centre of gravity above track bottom, cm. ≥ 0.
    pub cg_height_cm: f64,
    /// `x_g`, longitudinal offset of the centre of gravity from mid-contact,
    /// forward positive, cm. |x_g| < D/2.
    pub cg_offset_cm: f64,
    /// `Hdp`, drawbar hitch height above track bottom, cm. ≥ 0.
    pub hitch_height_cm: f64,
    /// `Ldp`, horizontal distance from the hitch to the centre of gravity
    /// (hitch behind), cm. ≥ 0.
    pub hitch_distance_cm: f64,
    /// `X_1 > … > X_m`, road roller positions from mid-contact, forward
    /// positive, cm; strictly decreasing and strictly inside (−D/2, D/2).
    pub road_roller_x_cm: Vec<f64>,
    /// `δmax`, maximum deflection of the track between supports, cm. ≥ 0
    /// (0 = non-extendable track, MODEL.md G4).
    pub max_track_deflection_cm: f64,
    /// `H0`, initial track tension, N. > 0.
    pub track_tension_n: f64,
    /// Front idler radius, cm (drawing only). > 0.
    pub idler_radius_cm: f64,
    /// Rear sprocket radius, cm (drawing only). > 0.
    pub sprocket_radius_cm: f64,
    /// Road roller radius, cm (drawing only). > 0.
    pub road_roller_radius_cm: f64,
}

/// One Janosi–Hanamoto shear set (MODEL.md T1): `τ = (mc + mr·p)(1 − e^(−a·j))`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct ShearSet {
    /// `mc`, cohesive shear term, N/cm². ≥ 0.
    pub cohesion_n_per_cm2: f64,
    /// `mr`, friction coefficient (shear per unit pressure), dimensionless. ≥ 0.
    pub friction: f64,
    /// `a`, shear deformation modulus (inverse length), 1/cm. > 0.
    pub modulus_per_cm: f64,
}

/// One slip-sinkage set (MODEL.md P2): `ΔS_sl = c0·p̄^c1·Δ(J^c2)`.
///
/// `c0` is in cm / ((N/cm²)^c1 · cm^c2), so that `S_sl` is in cm.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct SlipSinkageSet {
    /// `c0`, coefficient. ≥ 0.
    pub c0: f64,
    /// `c1`, pressure exponent. ≥ 0.
    pub c1: f64,
    /// `c2`, sliding-path exponent. In (0, 1].
    pub c2: f64,
}

/// Soil constants (MODEL.md §2, "Soil").
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Soil {
    /// `k1`, loading pressure-sinkage modulus, N/cm^(2+n1): `p = k1·s^n1`. > 0.
    pub k1: f64,
    /// `n1`, loading sinkage exponent. > 0.
    pub n1: f64,
    /// `k2`, unloading-reloading modulus, N/cm^(2+n2). > 0.
    pub k2: f64,
    /// `n2`, unloading-reloading exponent. > 0.
    pub n2: f64,
    /// Longitudinal shear set (`mcL, mrL, aL`).
    pub shear_long: ShearSet,
    /// Lateral shear set (`mcT, mrT, aT`).
    pub shear_lat: ShearSet,
    /// Longitudinal slip-sinkage set (`c0L, c1L, c2L`).
    pub slip_sinkage_long: SlipSinkageSet,
    /// Lateral slip-sinkage set (`c0T, c1T, c2T`).
    pub slip_sinkage_lat: SlipSinkageSet,
    /// `γ`, unit weight for bulldozing, N/cm³. ≥ 0.
    pub unit_weight_n_per_cm3: f64,
    /// `c`, cohesion for bulldozing, N/cm². ≥ 0.
    pub cohesion_n_per_cm2: f64,
    /// `φ`, internal friction angle for bulldozing, rad. In [0, π/2).
    pub friction_angle_rad: f64,
}

/// Which sixth equation closes the system (MODEL.md §8, eq. 6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
pub enum Closure {
    /// Eq. 6b: rigid-body pitch balance, pole `x_p` free (the default).
    #[default]
    Full,
    /// Eq. 6a: the paper's closure, pole at the mean eccentricity.
    Paper,
}

impl Closure {
    /// Lower-case name as used on the command line and in output.
    pub fn name(self) -> &'static str {
        match self {
            Closure::Full => "full",
            Closure::Paper => "paper",
        }
    }
}

impl std::fmt::Display for Closure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Which quantity is given; the other is solved for (MODEL.md §2, "Operation").
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Mode {
    /// Outer-track slip `i_o` is given (in (−1, 1)); `T4` is solved for.
    OuterSlip(f64),
    /// Drawbar pull `T4`, N, is given; `i_o` is solved for.
    DrawbarPull(f64),
}

/// A blank: zero outer slip given (see [`Params`]'s `Default`).
impl Default for Mode {
    fn default() -> Mode {
        Mode::OuterSlip(0.0)
    }
}

/// Operating point and numerics (MODEL.md §2, "Operation" and "Numerics").
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Operation {
    /// `K = V_to/V_ti`, steering ratio. ≥ 1 (1 = straight running, §9).
    pub steering_ratio: f64,
    /// `α`, traction (drawbar) angle, rad, positive toward the turn centre. |α| < π/2.
    pub traction_angle_rad: f64,
    /// The given quantity.
    pub mode: Mode,
    /// The closure of the equilibrium system.
    pub closure: Closure,
    /// `n`, sections per track (MODEL.md §6). In [10, 4000].
    pub sections: usize,
    /// `V_to`, theoretical (sprocket) speed of the outer track, cm/s. ≥ 0
    /// (0 = the paper's quasi-static model; MODEL.md §8a).
    pub outer_track_speed_cm_s: f64,
}

/// A complete, validated parameter set.
///
/// `Default` is a blank (zeros, an empty roller list), not a valid set:
/// the preset validator starts from it and copies the inputs in
/// ([`crate::inputs::Input::params`]).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Params {
    pub vehicle: Vehicle,
    pub soil: Soil,
    pub operation: Operation,
}
