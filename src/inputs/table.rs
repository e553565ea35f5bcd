//! The rows of the table of inputs ([`INPUTS`]), in file order.

use super::{Access, BLANK, Group, Input, Limit, Plain, Rule, Scale};
use crate::params::{Mode, Params};
use crate::preset::raw::RawPreset;

/// The road rollers' positions, an array (`vehicle.road_roller_x_cm[i]`).
const ROLLERS: Input = Input {
    path: "vehicle.road_roller_x_cm",
    raw: Access::Array {
        get: |p| &p.vehicle.road_roller_x_cm,
        place: |p| &mut p.vehicle.road_roller_x_cm,
    },
    ..BLANK
};

/// The given outer slip, the payload of `Mode::OuterSlip`.
const OUTER_SLIP: Input = Input {
    path: "operation.mode.OuterSlip",
    raw: Access::Payload {
        get: |p| match p.operation.mode {
            Mode::OuterSlip(i) => Some(i),
            Mode::DrawbarPull(_) => None,
        },
        place: |p| match &mut p.operation.mode {
            Mode::OuterSlip(i) => Some(i),
            Mode::DrawbarPull(_) => None,
        },
    },
    ..BLANK
};

/// The given drawbar pull, the payload of `Mode::DrawbarPull`.
const DRAWBAR_PULL: Input = Input {
    path: "operation.mode.DrawbarPull",
    raw: Access::Payload {
        get: |p| match p.operation.mode {
            Mode::DrawbarPull(t4) => Some(t4),
            Mode::OuterSlip(_) => None,
        },
        place: |p| match &mut p.operation.mode {
            Mode::DrawbarPull(t4) => Some(t4),
            Mode::OuterSlip(_) => None,
        },
    },
    ..BLANK
};

// Ranges that two rows share (the longitudinal and the lateral set).
const SHEAR_COHESION: Limit = Limit::new(0.0, 100.0);
const SHEAR_FRICTION: Limit = Limit::new(0.0, 3.0);
const SHEAR_MODULUS: Limit = Limit::new(1e-3, 100.0);
const SLIP_C0: Limit = Limit::new(0.0, 10.0);
const SLIP_C1: Limit = Limit::new(0.0, 3.0);
const SLIP_C2: Limit = Limit::new(0.01, 1.0);

/// Every numeric input of a preset, in file order.
pub static INPUTS: &[Input] = &[
    Input {
        label: "W",
        symbol: "W",
        unit: "N",
        meaning: "vehicle weight",
        tag: "§2",
        group: Group::Vehicle,
        range: Some(Limit::new(1.0, 1e7)),
        scale: Scale::Log,
        ..plain!(vehicle.weight_n)
    },
    Input {
        label: "D",
        symbol: "D",
        unit: "cm",
        meaning: "contact length, idler bottom to sprocket bottom",
        tag: "§2, §6",
        group: Group::Vehicle,
        range: Some(Limit::new(1.0, 2000.0)),
        scale: Scale::Log,
        ..plain!(vehicle.contact_length_cm)
    },
    Input {
        label: "B",
        symbol: "B",
        unit: "cm",
        meaning: "width of one track",
        tag: "§2",
        group: Group::Vehicle,
        range: Some(Limit::new(0.5, 500.0)),
        scale: Scale::Log,
        ..plain!(vehicle.track_width_cm)
    },
    Input {
        label: "C",
        symbol: "C",
        unit: "cm",
        meaning: "track gauge, centre to centre",
        tag: "§2, K1",
        group: Group::Vehicle,
        range: Some(Limit::new(1.0, 2000.0)),
        rule: Some(Rule::GaugeOverWidth),
        scale: Scale::Log,
        ..plain!(vehicle.track_gauge_cm)
    },
    Input {
        label: "Hg",
        symbol: "Hg",
        unit: "cm",
        meaning: "height of the centre of gravity above track bottom",
        tag: "§2, §8",
        group: Group::Vehicle,
        range: Some(Limit::new(0.0, 1000.0)),
        scale: Scale::Log,
        ..plain!(vehicle.cg_height_cm)
    },
    Input {
        label: "x_g",
        symbol: "x_g",
        unit: "cm",
        meaning: "longitudinal CG offset from mid-contact, forward positive",
        tag: "§2, §8",
        group: Group::Vehicle,
        range: Some(Limit::new(-1000.0, 1000.0)),
        rule: Some(Rule::CgInsideContact),
        scale: Scale::NumberOnly,
        ..plain!(vehicle.cg_offset_cm)
    },
    Input {
        label: "Hdp",
        symbol: "Hdp",
        unit: "cm",
        meaning: "drawbar hitch height above track bottom",
        tag: "§2, §8",
        group: Group::Vehicle,
        range: Some(Limit::new(0.0, 1000.0)),
        scale: Scale::Log,
        ..plain!(vehicle.hitch_height_cm)
    },
    Input {
        label: "Ldp",
        symbol: "Ldp",
        unit: "cm",
        meaning: "hitch distance behind the centre of gravity",
        tag: "§2, §8",
        group: Group::Vehicle,
        range: Some(Limit::new(0.0, 2000.0)),
        scale: Scale::Log,
        ..plain!(vehicle.hitch_distance_cm)
    },
    Input {
        label: "X",
        symbol: "X_j",
        unit: "cm",
        meaning: "road roller positions from mid-contact, forward positive, front to rear",
        tag: "§2, G4",
        group: Group::Rollers,
        rule: Some(Rule::RollersInsideContact),
        scale: Scale::NumberOnly,
        ..ROLLERS
    },
    Input {
        label: "δmax",
        symbol: "δmax",
        unit: "cm",
        meaning: "maximum track deflection between supports (0 = inextensible)",
        tag: "§2, G4",
        group: Group::Vehicle,
        range: Some(Limit::new(0.0, 50.0)),
        scale: Scale::Log,
        ..plain!(vehicle.max_track_deflection_cm)
    },
    Input {
        label: "H0",
        symbol: "H0",
        unit: "N",
        meaning: "initial track tension",
        tag: "§2, G4",
        group: Group::Vehicle,
        range: Some(Limit::new(1e-3, 1e7)),
        scale: Scale::Log,
        ..plain!(vehicle.track_tension_n)
    },
    Input {
        label: "idler r",
        symbol: "r_idler",
        unit: "cm",
        meaning: "front idler radius (drawing only)",
        tag: "§2",
        group: Group::Vehicle,
        range: Some(Limit::new(0.1, 200.0)),
        scale: Scale::Log,
        ..plain!(vehicle.idler_radius_cm)
    },
    Input {
        label: "sprocket r",
        symbol: "r_sprocket",
        unit: "cm",
        meaning: "rear sprocket radius (drawing only)",
        tag: "§2",
        group: Group::Vehicle,
        range: Some(Limit::new(0.1, 200.0)),
        scale: Scale::Log,
        ..plain!(vehicle.sprocket_radius_cm)
    },
    Input {
        label: "roller r",
        symbol: "r_roller",
        unit: "cm",
        meaning: "road roller radius (drawing only)",
        tag: "§2",
        group: Group::Vehicle,
        range: Some(Limit::new(0.1, 100.0)),
        scale: Scale::Log,
        ..plain!(vehicle.road_roller_radius_cm)
    },
    Input {
        label: "k1",
        symbol: "k1",
        unit: "N/cm^(2+n1)",
        meaning: "loading pressure–sinkage modulus, p = k1·s^n1",
        tag: "§2, P1",
        group: Group::SoilSinkage,
        range: Some(Limit::new(1e-4, 1e4)),
        scale: Scale::Log,
        ..plain!(soil.k1)
    },
    Input {
        label: "n1",
        symbol: "n1",
        unit: "",
        meaning: "loading sinkage exponent",
        tag: "§2, P1",
        group: Group::SoilSinkage,
        range: Some(Limit::new(0.05, 5.0)),
        ..plain!(soil.n1)
    },
    Input {
        label: "k2",
        symbol: "k2",
        unit: "N/cm^(2+n2)",
        meaning: "unloading–reloading modulus",
        tag: "§2, P1",
        group: Group::SoilSinkage,
        range: Some(Limit::new(1e-4, 1e5)),
        scale: Scale::Log,
        ..plain!(soil.k2)
    },
    Input {
        label: "n2",
        symbol: "n2",
        unit: "",
        meaning: "unloading–reloading exponent",
        tag: "§2, P1",
        group: Group::SoilSinkage,
        range: Some(Limit::new(0.05, 5.0)),
        ..plain!(soil.n2)
    },
    Input {
        label: "mcL",
        symbol: "mc_L",
        unit: "N/cm²",
        meaning: "longitudinal cohesive shear term",
        tag: "§2, T1",
        group: Group::SoilShear,
        range: Some(SHEAR_COHESION),
        scale: Scale::Log,
        ..plain!(soil.shear_long.cohesion_n_per_cm2)
    },
    Input {
        label: "mrL",
        symbol: "mr_L",
        unit: "",
        meaning: "longitudinal friction (shear per unit pressure)",
        tag: "§2, T1",
        group: Group::SoilShear,
        range: Some(SHEAR_FRICTION),
        ..plain!(soil.shear_long.friction)
    },
    Input {
        label: "aL",
        symbol: "a_L",
        unit: "1/cm",
        meaning: "longitudinal shear deformation modulus",
        tag: "§2, T1",
        group: Group::SoilShear,
        range: Some(SHEAR_MODULUS),
        scale: Scale::Log,
        ..plain!(soil.shear_long.modulus_per_cm)
    },
    Input {
        label: "mcT",
        symbol: "mc_T",
        unit: "N/cm²",
        meaning: "lateral cohesive shear term",
        tag: "§2, T1",
        group: Group::SoilShear,
        range: Some(SHEAR_COHESION),
        scale: Scale::Log,
        ..plain!(soil.shear_lat.cohesion_n_per_cm2)
    },
    Input {
        label: "mrT",
        symbol: "mr_T",
        unit: "",
        meaning: "lateral friction (shear per unit pressure)",
        tag: "§2, T1",
        group: Group::SoilShear,
        range: Some(SHEAR_FRICTION),
        ..plain!(soil.shear_lat.friction)
    },
    Input {
        label: "aT",
        symbol: "a_T",
        unit: "1/cm",
        meaning: "lateral shear deformation modulus",
        tag: "§2, T1",
        group: Group::SoilShear,
        range: Some(SHEAR_MODULUS),
        scale: Scale::Log,
        ..plain!(soil.shear_lat.modulus_per_cm)
    },
    Input {
        label: "c0L",
        symbol: "c0_L",
        unit: "cm/((N/cm²)^c1·cm^c2)",
        long_unit: true,
        meaning: "longitudinal slip-sinkage coefficient (cm per (N/cm²)^c1·cm^c2)",
        tag: "§2, P2",
        group: Group::SoilSlipSinkage,
        range: Some(SLIP_C0),
        scale: Scale::Log,
        ..plain!(soil.slip_sinkage_long.c0)
    },
    Input {
        label: "c1L",
        symbol: "c1_L",
        unit: "",
        meaning: "longitudinal slip-sinkage pressure exponent",
        tag: "§2, P2",
        group: Group::SoilSlipSinkage,
        range: Some(SLIP_C1),
        ..plain!(soil.slip_sinkage_long.c1)
    },
    Input {
        label: "c2L",
        symbol: "c2_L",
        unit: "",
        meaning: "longitudinal slip-sinkage path exponent (0, 1]",
        tag: "§2, P2",
        group: Group::SoilSlipSinkage,
        range: Some(SLIP_C2),
        ..plain!(soil.slip_sinkage_long.c2)
    },
    Input {
        label: "c0T",
        symbol: "c0_T",
        unit: "cm/((N/cm²)^c1·cm^c2)",
        long_unit: true,
        meaning: "lateral slip-sinkage coefficient",
        tag: "§2, P2",
        group: Group::SoilSlipSinkage,
        range: Some(SLIP_C0),
        scale: Scale::Log,
        ..plain!(soil.slip_sinkage_lat.c0)
    },
    Input {
        label: "c1T",
        symbol: "c1_T",
        unit: "",
        meaning: "lateral slip-sinkage pressure exponent",
        tag: "§2, P2",
        group: Group::SoilSlipSinkage,
        range: Some(SLIP_C1),
        ..plain!(soil.slip_sinkage_lat.c1)
    },
    Input {
        label: "c2T",
        symbol: "c2_T",
        unit: "",
        meaning: "lateral slip-sinkage path exponent (0, 1]",
        tag: "§2, P2",
        group: Group::SoilSlipSinkage,
        range: Some(SLIP_C2),
        ..plain!(soil.slip_sinkage_lat.c2)
    },
    Input {
        label: "γ",
        symbol: "γ",
        unit: "N/cm³",
        meaning: "soil unit weight for bulldozing",
        tag: "§2, T2",
        group: Group::SoilBulldozing,
        range: Some(Limit::new(0.0, 0.1)),
        ..plain!(soil.unit_weight_n_per_cm3)
    },
    Input {
        label: "c",
        symbol: "c",
        unit: "N/cm²",
        meaning: "soil cohesion for bulldozing",
        tag: "§2, T2",
        group: Group::SoilBulldozing,
        range: Some(Limit::new(0.0, 100.0)),
        scale: Scale::Log,
        ..plain!(soil.cohesion_n_per_cm2)
    },
    Input {
        label: "φ",
        symbol: "φ",
        unit: "°",
        meaning: "internal friction angle for bulldozing",
        tag: "§2, T2",
        group: Group::SoilBulldozing,
        range: Some(Limit::new(0.0, 60.0)),
        ..file_only!(soil.friction_angle_deg)
    },
    Input {
        label: "steering ratio K",
        symbol: "K",
        unit: "",
        meaning: "speed of the outer over the inner track, V_to / V_ti",
        tag: "§2, K1",
        group: Group::Operation,
        rule: Some(Rule::SteeringRatio),
        ..plain!(operation.steering_ratio)
    },
    Input {
        label: "traction angle α",
        symbol: "α",
        unit: "°",
        meaning: "angle of the drawbar pull, positive toward the turning centre",
        tag: "§1, §8",
        group: Group::Operation,
        rule: Some(Rule::TractionAngle),
        ..file_only!(operation.traction_angle_deg)
    },
    Input {
        label: "outer slip i_o",
        symbol: "i_o",
        unit: "",
        meaning: "slip of the outer track, 1 − V_o/V_to (given)",
        tag: "§2, K2",
        group: Group::Operation,
        rule: Some(Rule::OuterSlip),
        ..OUTER_SLIP
    },
    Input {
        label: "drawbar pull T4",
        symbol: "T4",
        unit: "N",
        meaning: "pull of the towed load at the hitch (given)",
        tag: "§1, §8",
        group: Group::Operation,
        rule: Some(Rule::DrawbarPull),
        ..DRAWBAR_PULL
    },
    Input {
        label: "outer track speed V_to",
        symbol: "V_to",
        unit: "cm/s",
        meaning: "speed at which the outer sprocket drives its track (0: the paper's slow, quasi-static turn)",
        tag: "§2, §8a S1",
        group: Group::Operation,
        // Up to 108 km/h: beyond any tracked vehicle's top speed.
        range: Some(Limit::new(0.0, 3000.0)),
        ..plain!(operation.outer_track_speed_cm_s)
    },
];
