//! Speed in the model (MODEL.md §8a): λ as the outer track's speed
//! ([`Swept::Speed`]) and the centrifugal force of the turn with its terms
//! in the equilibrium (S1–S4).

use super::{Equilibrium, GRAVITY_CM_S2, Given, Model, Pose, Swept};
use crate::dual::Scalar;
use crate::params::{Mode, Params};

impl Model {
    /// The model of `params` with λ the outer track's speed `V_to`, cm/s,
    /// and the given quantity held at its value in `params`.
    pub fn over_speed(params: &Params) -> Model {
        Model {
            swept: Swept::Speed,
            ..Model::new(params)
        }
    }

    /// The same model for other parameters (`p`), λ meaning the same.
    pub fn with_params(&self, p: &Params) -> Model {
        Model {
            swept: self.swept,
            ..Model::new(p)
        }
    }

    /// The value of the given quantity (`i_o` or `T4`, N) at λ.
    pub fn given_at(&self, lambda: f64) -> f64 {
        match self.swept {
            Swept::Given => lambda,
            Swept::Speed => Given::of(self.params.operation.mode).1,
        }
    }

    /// The outer track's speed `V_to`, cm/s, at λ.
    pub fn speed_at(&self, lambda: f64) -> f64 {
        match self.swept {
            Swept::Given => self.params.operation.outer_track_speed_cm_s,
            Swept::Speed => lambda,
        }
    }

    /// The parameters of the point at λ: the given quantity or the speed
    /// set to λ.
    pub fn params_at(&self, lambda: f64) -> Params {
        let mut p = self.params.clone();
        match self.swept {
            Swept::Given => {
                p.operation.mode = match self.given {
                    Given::OuterSlip => Mode::OuterSlip(lambda),
                    Given::DrawbarPull => Mode::DrawbarPull(lambda),
                }
            }
            Swept::Speed => p.operation.outer_track_speed_cm_s = lambda,
        }
        p
    }

    /// Whether the centrifugal terms (MODEL.md §8a) can be non-zero: a
    /// turn (K > 1) with a speed that is swept or not zero. Where they
    /// cannot, they are not evaluated, so `V_to = 0` is the quasi-static
    /// model to the last bit (C5).
    fn has_speed(&self) -> bool {
        !self.straight()
            && (self.swept == Swept::Speed || self.params.operation.outer_track_speed_cm_s != 0.0)
    }

    /// MODEL.md S1–S3: the centrifugal force of the turn at the centre of
    /// gravity, `F_c = (W/g)·ω²·(x_G − x_p, y_G − R)`, N, with
    /// `ω = Ω_o·V_to`; `None` where it is zero by construction (at rest or
    /// running straight, [`Model::has_speed`]).
    pub(super) fn centrifugal<T: Scalar>(&self, pose: &Pose<T>) -> Option<Centrifugal<T>> {
        if !self.has_speed() {
            return None;
        }
        let v = &self.params.vehicle;
        let k = self.params.operation.steering_ratio;
        let dec = &pose.dec;
        // K3: R = (C/2)(a + b)/(a − b), a = K(1−i_o), b = 1−i_i; finite
        // inside the domain that `pose` checked.
        let a = (-dec.outer_slip + 1.0) * k;
        let b = -dec.inner_slip + 1.0;
        let radius = (a + b) / (a - b) * (0.5 * v.track_gauge_cm);
        let omega = pose.om_o * dec.speed_cm_s;
        let mass = v.weight_n / GRAVITY_CM_S2;
        // S2: the CG's horizontal position in the body frame.
        let x_g = pose.c_t * v.cg_offset_cm - pose.s_t * v.cg_height_cm;
        let y_g = -(pose.s_l * v.cg_height_cm);
        let f = omega * omega * mass;
        Some(Centrifugal {
            x_g,
            y_g,
            force: [f * (x_g - dec.pole_x_cm), f * (y_g - radius)],
        })
    }

    /// MODEL.md S4: the centrifugal force's terms in eqs. 1, 3, 4, 5 and
    /// 6b (eq. 2 has none: the force is horizontal).
    pub(super) fn add_centrifugal<T: Scalar>(
        &self,
        eq: &mut Equilibrium<T>,
        pose: &Pose<T>,
        fc: &Centrifugal<T>,
    ) {
        let v = &self.params.vehicle;
        let [fx, fy] = fc.force;
        let xp = pose.dec.pole_x_cm;
        let [e1, _, e3, e4, e5] = &mut eq.forces;
        *e1 += fx;
        *e3 += fy;
        *e4 += fy * (pose.c_l * v.cg_height_cm);
        *e5 = *e5 - (fc.x_g - xp) * fy + fc.y_g * fx;
        // The CG's height above mid-contact: x_g sin θt + Hg cos θt.
        let z_g = pose.s_t * v.cg_offset_cm + pose.c_t * v.cg_height_cm;
        eq.pitch_ncm -= fx * z_g;
        eq.centrifugal_n = fc.force;
    }
}

/// The centrifugal force at one point (MODEL.md S2, S3).
pub(super) struct Centrifugal<T> {
    /// `x_G`, `y_G`: the CG's horizontal position in the body frame, cm.
    x_g: T,
    y_g: T,
    /// `(F_cx, F_cy)`, N.
    force: [T; 2],
}
