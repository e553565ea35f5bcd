//! Guided experiments: a starting case, one sentence of what to change and
//! what to watch, and what the model shows. Together they cover the
//! paper's findings (MODEL.md §10, F1–F6) and two questions the paper does
//! not ask: the kind of soil, and the direction of the pull.
//!
//! Where this model departs from the paper (the inner track sinks less only
//! at small K, R has no minimum over slip), the experiment says so and why.
//! `tests/experiments.rs` checks every claim against the model, so a text
//! here cannot drift from what the app then shows.

use crate::library::{self, LibraryError};
use crate::params::Mode;
use crate::preset::{self, RawPreset};

/// Which view of the app an experiment is watched in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Focus {
    /// The curves against outer slip (sinkage, T4, i_i, R, M).
    Curves,
    /// The side views and the pressure and shear along the tracks.
    Tracks,
    /// The curves against speed (MODEL.md §8a).
    Speed,
}

/// The starting case of an experiment: a built-in preset, optionally with
/// its vehicle or soil swapped from the libraries, and an operating point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Case {
    pub preset: &'static str,
    pub vehicle: Option<&'static str>,
    pub soil: Option<&'static str>,
    pub steering_ratio: f64,
    pub outer_slip: f64,
    pub traction_angle_deg: f64,
    /// The outer track's speed, cm/s; `None` keeps the preset's.
    pub speed_cm_s: Option<f64>,
}

/// One guided experiment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Experiment {
    pub id: &'static str,
    /// A question, as the menu shows it.
    pub title: &'static str,
    pub case: Case,
    /// What to change (one sentence).
    pub change: &'static str,
    /// What to watch, and what it shows (one or two sentences).
    pub watch: &'static str,
    /// Where the model departs from the paper here, and why.
    pub departs: Option<&'static str>,
    /// The paper's finding it is about (MODEL.md §10), for the tooltip.
    pub finding: &'static str,
    pub focus: Focus,
}

impl Case {
    /// The case as a preset (the name says it is an experiment's start).
    pub fn raw_preset(&self) -> Result<RawPreset, LibraryError> {
        let base = preset::load_builtin_raw(self.preset)?;
        let mut raw = library::compose(&base, self.vehicle, self.soil)?;
        raw.operation.steering_ratio = self.steering_ratio;
        raw.operation.mode = Mode::OuterSlip(self.outer_slip);
        raw.operation.traction_angle_deg = self.traction_angle_deg;
        if let Some(v) = self.speed_cm_s {
            raw.operation.outer_track_speed_cm_s = v;
        }
        Ok(raw)
    }
}

const fn bulldozer(steering_ratio: f64, outer_slip: f64) -> Case {
    Case {
        preset: "model_bulldozer",
        vehicle: None,
        soil: None,
        steering_ratio,
        outer_slip,
        traction_angle_deg: 0.0,
        speed_cm_s: None,
    }
}

static EXPERIMENTS: &[Experiment] = &[
    Experiment {
        id: "sinkage",
        title: "Which track sinks deeper?",
        case: bulldozer(1.6, 0.2),
        change: "Move the steering ratio K from 1.6 to 3.2.",
        watch: "On the sinkage plots the inner track (dashed) sinks less than the outer at K = 1.6, at every slip; at K = 3.2 it sinks more.",
        departs: Some(
            "The paper finds the inner track shallower at every K. Here the tight turn of K = 3.2 makes the inner track slide sideways much further per metre travelled, and that sideways slip sinkage outweighs its smaller forward slip: set the lateral slip-sinkage c0 to 0 and the inner track is shallower again.",
        ),
        finding: "MODEL.md §10 F1: the inner track sinks less than the outer",
        focus: Focus::Curves,
    },
    Experiment {
        id: "drawbar_pull",
        title: "How hard can it pull while turning?",
        case: bulldozer(1.6, 0.2),
        change: "Drag the outer slip from 0.05 to 0.8, then set K to 2.2 and 3.2.",
        watch: "The drawbar pull T4 rises with slip toward a maximum (about 290 N here); at the same slip it is largest for the gentlest turn, K = 1.6.",
        departs: None,
        finding: "MODEL.md §10 F2: T4 rises with i_o toward a maximum, larger for smaller K",
        focus: Focus::Curves,
    },
    Experiment {
        id: "inner_slip",
        title: "How do the two tracks' slips go together?",
        case: bulldozer(1.6, 0.2),
        change: "Drag the outer slip from 0.1 to 0.8.",
        watch: "The inner slip i_i follows the outer slip i_o almost on a straight line (about 1.07 per unit of i_o above 0.2), a little below it.",
        departs: None,
        finding: "MODEL.md §10 F3: i_i rises almost linearly with i_o",
        focus: Focus::Curves,
    },
    Experiment {
        id: "turning_radius",
        title: "How tight does it turn?",
        case: bulldozer(1.6, 0.2),
        change: "Set the steering ratio K to 1.6, 2.2 and 3.2 in turn and compare the turning-radius curves.",
        watch: "At equal outer slip the turning radius R is larger for the smaller K, and it grows as the tracks slip more.",
        departs: Some(
            "The paper also reports a minimum of R at moderate slip. This model's R rises steadily with slip, with either sixth equation (the paper's pole closure gives the same shape): the paper does not state the choice that makes the dip, and the model is not tuned toward it.",
        ),
        finding: "MODEL.md §10 F4: R is larger for the smaller steering ratio",
        focus: Focus::Curves,
    },
    Experiment {
        id: "turning_moment",
        title: "How much moment does the turn take?",
        case: bulldozer(1.6, 0.2),
        change: "Drag the outer slip from 0.2 to 0.8.",
        watch: "The turning moment M falls as the slip grows (from about 290 to 30 N·cm here), because the more the tracks slip lengthwise, the more of the soil's shear points along them and the less of it resists the turn; below i_o ≈ 0.2 it first rises.",
        departs: Some(
            "The paper's M falls over its whole range; here it rises at the smallest slips first, where the turn is tightest and the tracks barely slip sideways.",
        ),
        finding: "MODEL.md §10 F5: M falls as i_o rises",
        focus: Focus::Curves,
    },
    Experiment {
        id: "pressure",
        title: "Where does the track press hardest?",
        case: bulldozer(1.6, 0.2),
        change: "On the Tracks view, lower the maximum track deflection δmax from 1 cm toward 0.",
        watch: "The contact pressure peaks under the three road rollers and drops between them, where the track sags; with δmax = 0 the track cannot sag, and the pressure rises smoothly toward the rear with no peak at the rollers.",
        departs: None,
        finding: "MODEL.md §10 F6: the contact pressure peaks under the road rollers",
        focus: Focus::Tracks,
    },
    Experiment {
        id: "soil",
        title: "What does the soil change?",
        case: Case {
            preset: "crawler_dozer_sandy_loam",
            vehicle: None,
            // The preset's own soil, from the library (so the picker names it).
            soil: Some("sandy_loam_lll_15"),
            steering_ratio: 1.6,
            outer_slip: 0.2,
            traction_angle_deg: 0.0,
            speed_cm_s: None,
        },
        change: "Pick another soil from the soil library: dry sand, then LETE sand, then the clayey soil at 55 % moisture.",
        watch: "On dry sand the dozer sinks several times deeper than on the firm LETE sand and pulls less at the same slip; watch the sinkage and drawbar-pull curves.",
        departs: None,
        finding: "Soil type (Wong, Table 2.3)",
        focus: Focus::Curves,
    },
    Experiment {
        id: "traction_angle",
        title: "What if the load pulls sideways?",
        case: bulldozer(1.6, 0.2),
        change: "Move the traction angle α from 0° to +20° (the drawbar line toward the turn centre), then to −20°.",
        watch: "Toward the centre the turn widens (R from about 66 to 91 cm) and the drawbar pull falls; away from it the turn tightens sharply and the inner track slips far more.",
        departs: None,
        finding: "Traction angle α (MODEL.md §1, eq. 1, 3)",
        focus: Focus::Curves,
    },
    Experiment {
        id: "speed",
        title: "How fast can it turn?",
        case: Case {
            preset: "m113_dry_sand",
            vehicle: None,
            soil: None,
            steering_ratio: 1.8,
            outer_slip: 0.2,
            traction_angle_deg: 0.0,
            speed_cm_s: Some(0.0),
        },
        change: "Drag the speed from 0 to 18 km/h, and watch the curves against speed.",
        watch: "The turning centre moves forward with speed, from 18 cm behind the middle of the track at rest to about 1 m ahead of it at 17 km/h, and the outer track takes the load: it carries 0.9 kN more than the inner one at rest, 23 kN more at 17 km/h. A little above 17 km/h the turning centre reaches the front of the track: faster, no steady turn is left and the vehicle skids sideways.",
        departs: Some(
            "The paper's model turns at 3.2 cm/s, where none of this shows: its finding that the inner track carries and sinks less becomes, at speed, the centrifugal force tipping the load onto the outer track. The turn here is the steady one (MODEL.md §8a); the skid itself, past the limit, is not modelled.",
        ),
        finding: "MODEL.md §8a: the centrifugal force of the turn (F1 at speed)",
        focus: Focus::Speed,
    },
];

/// The built-in experiments, in menu order.
pub fn all() -> &'static [Experiment] {
    EXPERIMENTS
}

/// An experiment by id.
pub fn find(id: &str) -> Option<&'static Experiment> {
    EXPERIMENTS.iter().find(|e| e.id == id)
}
