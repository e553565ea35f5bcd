//! Soil constitutive laws: pressure–sinkage with unloading–reloading (P1),
//! shear (T1), bulldozing (T2), compaction resistance (R4), and the closed
//! forms of MODEL.md §11 (C2–C4) used to check them.

use crate::dual::Scalar;
use crate::params::{ShearSet, Soil};

/// Load history of the soil under one track during the march (MODEL.md P1):
/// the largest static sinkage reached so far ahead, its pressure, and the
/// rebound-free sinkage `s_e` of the unloading–reloading curve through it.
#[derive(Debug, Clone, Copy)]
pub struct LoadHistory<T> {
    pub s_max_cm: T,
    pub p_max_n_per_cm2: T,
    pub s_e_cm: T,
}

impl<T: Scalar> LoadHistory<T> {
    /// Virgin soil loaded to static sinkage `s` (MODEL.md P1, P4).
    pub fn loaded_to(soil: &Soil, s_cm: T) -> Self {
        if s_cm.re() <= 0.0 {
            let z = T::cst(0.0);
            return LoadHistory {
                s_max_cm: z,
                p_max_n_per_cm2: z,
                s_e_cm: z,
            };
        }
        Self::loaded_with(soil, s_cm, s_cm.powf(soil.n1) * soil.k1)
    }

    /// As [`Self::loaded_to`] when the pressure `p = k1·s^n1` is known.
    pub fn loaded_with(soil: &Soil, s_cm: T, p: T) -> Self {
        let rebound = (p / soil.k2).powf(1.0 / soil.n2);
        let s_e = s_cm - rebound;
        let s_e = if s_e.re() > 0.0 { s_e } else { T::cst(0.0) };
        LoadHistory {
            s_max_cm: s_cm,
            p_max_n_per_cm2: p,
            s_e_cm: s_e,
        }
    }

    pub fn re(&self) -> LoadHistory<f64> {
        LoadHistory {
            s_max_cm: self.s_max_cm.re(),
            p_max_n_per_cm2: self.p_max_n_per_cm2.re(),
            s_e_cm: self.s_e_cm.re(),
        }
    }
}

/// MODEL.md P1 inverted: pressure at static sinkage `z` given the load
/// history, and its slope `dp/dz` (real numbers; the hot path of the march,
/// powers as `exp(n·ln x)`).
///
/// Virgin loading `p = k1·z^n1` for `z ≥ s_max`; on the unloading–reloading
/// curve `p = p_max·((z − s_e)/(s_max − s_e))^n2` for `s_e < z < s_max`
/// (the inverse of `s = s_e + (s_max − s_e)(p/p_max)^(1/n2)`); `0` at or
/// above the rebound surface `z ≤ s_e`.
#[inline]
pub fn pressure_and_slope(soil: &Soil, h: &LoadHistory<f64>, z: f64) -> (f64, f64) {
    if z >= h.s_max_cm {
        if z > 0.0 {
            let p = soil.k1 * (soil.n1 * z.ln()).exp();
            (p, soil.n1 * p / z)
        } else {
            (0.0, 0.0)
        }
    } else if z <= h.s_e_cm {
        (0.0, 0.0)
    } else {
        let r = z - h.s_e_cm;
        let p = h.p_max_n_per_cm2 * (soil.n2 * (r / (h.s_max_cm - h.s_e_cm)).ln()).exp();
        (p, soil.n2 * p / r)
    }
}

/// MODEL.md P1, forward: static sinkage for pressure `p` on virgin loading,
/// `s = (p/k1)^(1/n1)`.
pub fn virgin_sinkage_cm(soil: &Soil, p: f64) -> f64 {
    (p / soil.k1).max(0.0).powf(1.0 / soil.n1)
}

/// MODEL.md T1: the mobilised fraction `1 − e^(−a·|j|)` of a shear set at
/// shear displacement `j` (shared by the lateral shear and the bulldozing).
#[inline]
pub fn mobilisation<T: Scalar>(set: &ShearSet, j_cm: T) -> T {
    -((j_cm * (-set.modulus_per_cm)).exp()) + 1.0
}

/// MODEL.md T1: shear-stress magnitude `(mc + mr·p)·mob` for one direction,
/// with `mob` from [`mobilisation`]; the caller multiplies by the sliding
/// direction cosine.
#[inline]
pub fn shear_strength<T: Scalar>(set: &ShearSet, p: T, mobilised: T) -> T {
    (p * set.friction + set.cohesion_n_per_cm2) * mobilised
}

/// MODEL.md T2: coefficients `(a2, a1)` of the passive side-face force per
/// unit length at full mobilisation, `q = a2·S² + a1·S`, with
/// `a2 = ½γN_φ`, `a1 = 2c√N_φ`, `N_φ = tan²(45° + φ/2)`.
pub fn bulldozing_coefficients(soil: &Soil) -> (f64, f64) {
    let n_phi = (std::f64::consts::FRAC_PI_4 + 0.5 * soil.friction_angle_rad)
        .tan()
        .powi(2);
    (
        0.5 * soil.unit_weight_n_per_cm3 * n_phi,
        2.0 * soil.cohesion_n_per_cm2 * n_phi.sqrt(),
    )
}

/// MODEL.md R4: compaction resistance from the front idler sinkage,
/// `T2 = B·k1·S_f^(n1+1)/(n1+1)`, N (zero when the idler is above ground).
#[inline]
pub fn compaction_resistance_n<T: Scalar>(
    soil: &Soil,
    track_width_cm: f64,
    front_sinkage_cm: T,
) -> T {
    front_sinkage_cm.powf(soil.n1 + 1.0) * (track_width_cm * soil.k1 / (soil.n1 + 1.0))
}

/// MODEL.md C4: static sinkage under uniform load, `(W/(2BDk1))^(1/n1)`, cm.
pub fn uniform_static_sinkage_cm(soil: &Soil, weight_n: f64, width_cm: f64, length_cm: f64) -> f64 {
    virgin_sinkage_cm(soil, weight_n / (2.0 * width_cm * length_cm))
}

/// MODEL.md C2: Janosi–Hanamoto thrust of a track under uniform pressure,
/// pure slip `i`: `T3 = (BD·mc + mr·P)·[1 − (1 − e^(−a·i·D))/(a·i·D)]`, N.
pub fn uniform_thrust_n(
    set: &ShearSet,
    width_cm: f64,
    length_cm: f64,
    normal_force_n: f64,
    slip: f64,
) -> f64 {
    let aid = set.modulus_per_cm * slip * length_cm;
    (width_cm * length_cm * set.cohesion_n_per_cm2 + set.friction * normal_force_n)
        * (1.0 - (1.0 - (-aid).exp()) / aid)
}

/// MODEL.md C3: turning resistance of one track under uniform pressure, no
/// longitudinal slip, full mobilisation, pole offset `s` from mid-contact:
/// `M = mr_T·P·D/4·(1 + 4s²/D²)`, N·cm (Steeds).
pub fn uniform_turning_moment_ncm(
    friction_lat: f64,
    normal_force_n: f64,
    length_cm: f64,
    offset_cm: f64,
) -> f64 {
    friction_lat * normal_force_n * length_cm / 4.0
        * (1.0 + 4.0 * offset_cm * offset_cm / (length_cm * length_cm))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// The paper's Table 1 soil (MODEL.md §2), from the built-in preset.
    pub(crate) fn table1_soil() -> Soil {
        crate::preset::load_builtin("model_bulldozer")
            .unwrap()
            .params
            .soil
    }

    #[test]
    fn c4_static_sinkage_and_compaction() {
        let soil = table1_soil();
        let s = uniform_static_sinkage_cm(&soil, 582.0, 10.0, 33.0);
        // p = 582/(2·10·33) = 0.8818 N/cm²; s = (p/k1)^(1/n1)
        let p = 582.0 / 660.0;
        assert!((soil.k1 * s.powf(soil.n1) - p).abs() < 1e-12);
        assert!((s - 1.5426).abs() < 1e-3, "s = {s}");
        // R4 is the work of pressing a plate of width B to depth s: ∫0^s B k1 z^n1 dz.
        let t2 = compaction_resistance_n(&soil, 10.0, s);
        let steps = 20000;
        let h = s / steps as f64;
        let numeric: f64 = (0..steps)
            .map(|k| 10.0 * soil.k1 * ((k as f64 + 0.5) * h).powf(soil.n1) * h)
            .sum();
        assert!((t2 - numeric).abs() < 1e-6 * t2);
    }

    #[test]
    fn unloading_curve_is_continuous_and_monotone() {
        let soil = table1_soil();
        let h = LoadHistory::<f64>::loaded_to(&soil, 1.5);
        let p_max = soil.k1 * 1.5f64.powf(soil.n1);
        assert!((h.p_max_n_per_cm2 - p_max).abs() < 1e-14);
        // Continuous at s_max and at s_e.
        assert!((pressure_and_slope(&soil, &h, 1.5 - 1e-12).0 - p_max).abs() < 1e-9);
        assert_eq!(pressure_and_slope(&soil, &h, h.s_e_cm).0, 0.0);
        // s_e = s_max − (p_max/k2)^(1/n2) > 0 for this soil
        assert!((h.s_e_cm - (1.5 - (p_max / soil.k2).powf(1.0 / soil.n2))).abs() < 1e-14);
        // Increasing in z, and on unloading s = s_e + (p/k2)^(1/n2).
        let mut last = -1.0;
        for k in 0..=100 {
            let z = h.s_e_cm + (1.6 - h.s_e_cm) * k as f64 / 100.0;
            let p = pressure_and_slope(&soil, &h, z).0;
            assert!(p >= last);
            last = p;
            if z < 1.5 && p > 0.0 {
                assert!((h.s_e_cm + (p / soil.k2).powf(1.0 / soil.n2) - z).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn rebound_is_clamped_at_original_surface() {
        // Soft unloading (small k2) would rebound above the surface: s_e = 0.
        let mut soil = table1_soil();
        soil.k2 = 0.01;
        let h = LoadHistory::<f64>::loaded_to(&soil, 0.5);
        assert_eq!(h.s_e_cm, 0.0);
        let p = pressure_and_slope(&soil, &h, 0.25).0;
        assert!((p - h.p_max_n_per_cm2 * 0.5f64.powf(soil.n2)).abs() < 1e-15);
    }

    #[test]
    fn c2_thrust_limits() {
        let set = ShearSet {
            cohesion_n_per_cm2: 0.1,
            friction: 0.7,
            modulus_per_cm: 0.14,
        };
        // Large slip: full mobilisation (BD·mc + mr·P)
        let t = uniform_thrust_n(&set, 10.0, 33.0, 291.0, 1e6);
        assert!((t - (33.0 + 0.7 * 291.0)).abs() < 1e-3);
        // Small slip: 1 − (1 − e^(−x))/x = x/2 − x²/6 + x³/24 − … with x = a·i·D.
        let x: f64 = 0.14 * 1e-3 * 33.0;
        let t = uniform_thrust_n(&set, 10.0, 33.0, 291.0, 1e-3);
        let series = (33.0 + 0.7 * 291.0) * (x / 2.0 - x * x / 6.0 + x.powi(3) / 24.0);
        assert!((t - series).abs() < 1e-6 * series, "{t} vs {series}");
    }
}
