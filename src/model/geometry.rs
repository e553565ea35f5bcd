//! Rigid-suspension sinkage geometry (MODEL.md §4, G1–G4) and the node grid
//! along a track (MODEL.md §6).

use crate::dual::Scalar;
use crate::params::Vehicle;

/// One span between adjacent supports (idler, road rollers, sprocket).
#[derive(Debug, Clone, PartialEq)]
pub struct Span {
    /// Index of the front support node.
    pub first: usize,
    /// Index of the rear support node (inclusive).
    pub last: usize,
    /// `l_j`, cm.
    pub length_cm: f64,
    /// `B·l_j²/(8·H0)`, cm per (N/cm²): taut-string deflection per unit
    /// mean pressure (MODEL.md G4).
    pub compliance_cm_per_n_per_cm2: f64,
}

/// Nodes along one track, front (`x_f = +D/2`) to rear (`x_r = −D/2`).
///
/// Every support is a node; span `j` is cut into `⌈n·l_j/D⌉` equal sections
/// (MODEL.md §6), so no section is longer than `D/n`.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Node positions `x_m`, cm, strictly decreasing.
    pub x_cm: Vec<f64>,
    /// `x_f − x_m`, cm (contact distance travelled since entry).
    pub travel_cm: Vec<f64>,
    /// `4ξ(1−ξ)` of the node within its span (0 at supports), G4.
    pub bow: Vec<f64>,
    /// Trapezoidal weights `∫f dx ≈ Σ w_m f_m`.
    pub weight_cm: Vec<f64>,
    pub spans: Vec<Span>,
}

impl Grid {
    /// Build the grid for `n` sections (MODEL.md §6).
    pub fn new(vehicle: &Vehicle, sections: usize) -> Grid {
        let d = vehicle.contact_length_cm;
        let mut supports = vec![0.5 * d];
        supports.extend(vehicle.road_roller_x_cm.iter().copied());
        supports.push(-0.5 * d);
        let mut x_cm = vec![0.5 * d];
        let mut bow = vec![0.0];
        let mut spans = Vec::with_capacity(supports.len() - 1);
        for w in supports.windows(2) {
            let (front, rear) = (w[0], w[1]);
            let l = front - rear;
            let k = ((sections as f64 * l / d).ceil() as usize).max(1);
            let first = x_cm.len() - 1;
            for s in 1..=k {
                let xi = s as f64 / k as f64;
                x_cm.push(if s == k { rear } else { front - l * xi });
                bow.push(if s == k { 0.0 } else { 4.0 * xi * (1.0 - xi) });
            }
            spans.push(Span {
                first,
                last: x_cm.len() - 1,
                length_cm: l,
                compliance_cm_per_n_per_cm2: vehicle.track_width_cm * l * l
                    / (8.0 * vehicle.track_tension_n),
            });
        }
        let n = x_cm.len();
        let mut weight_cm = vec![0.0; n];
        for m in 0..n - 1 {
            let h = x_cm[m] - x_cm[m + 1];
            weight_cm[m] += 0.5 * h;
            weight_cm[m + 1] += 0.5 * h;
        }
        let travel_cm = x_cm.iter().map(|x| 0.5 * d - x).collect();
        Grid {
            x_cm,
            travel_cm,
            bow,
            weight_cm,
            spans,
        }
    }

    pub fn len(&self) -> usize {
        self.x_cm.len()
    }

    pub fn is_empty(&self) -> bool {
        self.x_cm.is_empty()
    }
}

/// MODEL.md G1: pitch `θt = atan((S_ri − S_fi)/D)`, returned as
/// `(sin θt, cos θt)`.
#[inline]
pub fn pitch_sin_cos<T: Scalar>(front_cm: T, rear_cm: T, length_cm: f64) -> (T, T) {
    let t = (rear_cm - front_cm) / length_cm;
    let inv = (t * t + 1.0).sqrt();
    (t / inv, T::cst(1.0) / inv)
}

/// MODEL.md G2: outer-track sinkages from the inner ones and the roll,
/// `S_o = S_i + C·sin θlat`.
#[inline]
pub fn outer_sinkage<T: Scalar>(inner_cm: T, sin_roll: T, gauge_cm: f64) -> T {
    inner_cm + sin_roll * gauge_cm
}

/// MODEL.md G3: straight line through idler and sprocket bottoms,
/// `S_line(x) = S_f + (S_r − S_f)·(x_f − x)/D`, at contact distance `x_f − x`.
#[inline]
pub fn line_sinkage<T: Scalar>(front_cm: T, rear_cm: T, travel_cm: f64, length_cm: f64) -> T {
    front_cm + (rear_cm - front_cm) * (travel_cm / length_cm)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's Table 1 vehicle (MODEL.md §2), from the built-in preset.
    pub(crate) fn table1_vehicle() -> Vehicle {
        crate::preset::load_builtin("model_bulldozer")
            .unwrap()
            .params
            .vehicle
    }

    #[test]
    fn grid_has_supports_as_nodes_and_short_sections() {
        let v = table1_vehicle();
        for n in [10, 33, 100, 400] {
            let g = Grid::new(&v, n);
            assert_eq!(g.spans.len(), 4);
            assert!(g.len() > n);
            for (s, want) in g.spans.iter().zip([16.5, 6.0, 0.0, -6.0]) {
                assert_eq!(g.x_cm[s.first], want);
            }
            assert_eq!(*g.x_cm.last().unwrap(), -16.5);
            for w in g.x_cm.windows(2) {
                assert!(w[0] > w[1] && w[0] - w[1] <= 33.0 / n as f64 + 1e-12);
            }
            let total: f64 = g.weight_cm.iter().sum();
            assert!((total - 33.0).abs() < 1e-12);
            for s in &g.spans {
                assert_eq!(g.bow[s.first], 0.0);
                assert_eq!(g.bow[s.last], 0.0);
            }
        }
    }

    #[test]
    fn pitch_from_sinkages() {
        let (s, c) = pitch_sin_cos(1.0, 2.0, 33.0);
        let th = (1.0f64 / 33.0).atan();
        assert!((s - th.sin()).abs() < 1e-15 && (c - th.cos()).abs() < 1e-15);
    }
}
