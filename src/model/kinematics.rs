//! Skid-steering kinematics (MODEL.md §3, K1–K6).

use crate::dual::Scalar;

/// Yaw rates per unit theoretical track speed, `Ω_o = ω/V_to` and
/// `Ω_i = ω/V_ti`, 1/cm (MODEL.md K3–K5).
///
/// Written without `R`, so it stays finite as `K → 1` (`R → ∞`):
/// with `a = K(1−i_o)`, `b = 1−i_i`, K3 gives `ρ_o = C·a/(a−b)` and
/// `ρ_i = C·b/(a−b)`, hence `Ω_o = (a−b)/(C·K)` and `Ω_i = (a−b)/C`.
pub fn yaw_rates<T: Scalar>(
    steering_ratio: f64,
    gauge_cm: f64,
    outer_slip: T,
    inner_slip: T,
) -> (T, T) {
    let a = (-outer_slip + 1.0) * steering_ratio;
    let b = -inner_slip + 1.0;
    let omega_i = (a - b) / gauge_cm;
    (omega_i / steering_ratio, omega_i)
}

/// MODEL.md K3: centreline turning radius
/// `R = (C/2)·[K(1−i_o) + (1−i_i)] / [K(1−i_o) − (1−i_i)]`, cm
/// (`+∞` when the two track speeds are equal).
pub fn turning_radius_cm(
    steering_ratio: f64,
    gauge_cm: f64,
    outer_slip: f64,
    inner_slip: f64,
) -> f64 {
    let a = steering_ratio * (1.0 - outer_slip);
    let b = 1.0 - inner_slip;
    if a == b {
        f64::INFINITY
    } else {
        0.5 * gauge_cm * (a + b) / (a - b)
    }
}

/// MODEL.md C1: kinematic radius at zero slip, `R0 = (C/2)(K+1)/(K−1)`, cm.
pub fn zero_slip_radius_cm(steering_ratio: f64, gauge_cm: f64) -> f64 {
    turning_radius_cm(steering_ratio, gauge_cm, 0.0, 0.0)
}

/// MODEL.md K3 domain: `1 − i_o > 0`, `K(1−i_o) > (1−i_i)` and `R > C/2`
/// (both hold when `1 − i_i > 0`). For `K = 1` (straight running, K7) equal
/// speeds are allowed. Returns the violated condition.
pub fn check_domain(steering_ratio: f64, outer_slip: f64, inner_slip: f64) -> Result<(), String> {
    let a = steering_ratio * (1.0 - outer_slip);
    let b = 1.0 - inner_slip;
    if !(outer_slip.is_finite() && inner_slip.is_finite()) {
        return Err("slip is not finite".into());
    }
    if outer_slip >= 1.0 {
        return Err(format!("outer slip i_o = {outer_slip:.4} must be < 1"));
    }
    if b <= 0.0 {
        return Err(format!(
            "inner slip i_i = {inner_slip:.4} ≥ 1 puts the turning centre inside the inner track (R ≤ C/2)"
        ));
    }
    if steering_ratio > 1.0 && a <= b {
        return Err(format!(
            "K(1−i_o) = {a:.4} must exceed 1−i_i = {b:.4} for a left turn (K3)"
        ));
    }
    Ok(())
}

/// MODEL.md K6: sliding velocity of a track element at `x`, per `V_tk`, in
/// body axes: `v_k(x) = (−i_k, Ω_k·(x − x_p))`.
#[inline]
pub fn sliding_velocity<T: Scalar>(slip: T, omega: T, x_cm: f64, pole_x_cm: T) -> (T, T) {
    (-slip, omega * (-pole_x_cm + x_cm))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn c1_zero_slip_radius() {
        // MODEL.md C1: 49.83, 30.67, 21.95 cm for K = 1.6, 2.2, 3.2 and C = 23.
        for (k, want) in [(1.6, 49.83), (2.2, 30.67), (3.2, 21.95)] {
            let r = zero_slip_radius_cm(k, 23.0);
            assert!((r - want).abs() < 0.005, "K={k}: R0={r}");
        }
    }

    #[test]
    fn yaw_rates_agree_with_radius() {
        let (k, c, io, ii) = (1.6, 23.0, 0.2, -0.05);
        let r = turning_radius_cm(k, c, io, ii);
        let (wo, wi) = yaw_rates(k, c, io, ii);
        assert!(((1.0 - io) / (r + c / 2.0) - wo).abs() < 1e-14);
        assert!(((1.0 - ii) / (r - c / 2.0) - wi).abs() < 1e-14);
        // Straight running: equal speeds, no yaw.
        let (wo, wi) = yaw_rates(1.0, c, 0.3, 0.3);
        assert_eq!((wo, wi), (0.0, 0.0));
    }

    #[test]
    fn domain_rejects_centre_inside_inner_track() {
        assert!(check_domain(1.6, 0.2, 0.0).is_ok());
        assert!(check_domain(1.6, 0.2, 1.0).is_err());
        assert!(check_domain(1.6, 0.5, 0.3).is_ok()); // a = 0.80 > b = 0.70
        assert!(check_domain(1.6, 0.6, 0.3).is_err()); // a = 0.64 < b = 0.70
    }
}
