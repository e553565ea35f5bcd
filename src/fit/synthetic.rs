//! Model-made measurements: the model's own points along its curves, with
//! Gaussian noise of known σ, for the fit's tests, its benchmarks and the
//! browser's timing of it (`trackturn bench-fit`, `bench_fit_ms`). The
//! noise is a fixed sequence (a seeded xorshift generator and Box–Muller),
//! so the same request gives the same data on every machine.

use crate::continuation::{self, SweepSpec, SweepVariable};
use crate::measured::{GivenKind, Measured, Measurements, Row};
use crate::output::{self, Output};
use crate::params::Params;
use crate::preset::{self, Preset, RawPreset};

use super::Fit;

/// What to make: `rows` rows spread evenly over the steering ratios, each
/// steering ratio's outer slips evenly over `slips` (inclusive), with the
/// turning radius (σ 0.5 cm), the inner slip (σ 0.004) and the drawbar
/// pull (σ 2 N) measured, as in `tests/data/bulldozer_measurements.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct Synthetic {
    pub steering_ratios: Vec<f64>,
    pub rows: usize,
    pub slips: (f64, f64),
    pub seed: u64,
}

/// The measured quantities and their σ, in the order a file of them reads
/// back in ([`crate::measured::parse_csv`] puts the other given quantity
/// first).
fn measured() -> [(Output, f64); 3] {
    [
        (Output::of(&output::DRAWBAR_PULL), 2.0),
        (Output::of(&output::TURNING_RADIUS), 0.5),
        (Output::of(&output::INNER_SLIP), 0.004),
    ]
}

/// A seeded xorshift64* generator with Box–Muller normal deviates.
struct Noise(u64);

impl Noise {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d);
        ((x >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }
}

/// The model's points of `base` as `spec` says, with noise; rows whose
/// point the sweep does not reach are left out (a sweep's gap).
pub fn model_made(base: &Params, spec: &Synthetic) -> Measurements {
    let per = (spec.rows / spec.steering_ratios.len().max(1)).max(2);
    let (lo, hi) = spec.slips;
    let values: Vec<f64> = (0..per)
        .map(|i| lo + (hi - lo) * i as f64 / (per - 1) as f64)
        .collect();
    let sweep = SweepSpec {
        variable: SweepVariable::OuterSlip,
        values,
        steering_ratios: spec.steering_ratios.clone(),
    };
    let mut noise = Noise(spec.seed.max(1));
    let mut rows = Vec::new();
    for curve in continuation::sweep(base, &sweep) {
        for p in &curve.points {
            let Some(pt) = p
                .solution
                .converged_point()
                .filter(|_| continuation::is_sane(&p.solution))
            else {
                continue;
            };
            if rows
                .iter()
                .any(|r: &Row| r.steering_ratio == curve.steering_ratio && r.given == p.given)
            {
                continue;
            }
            let values = measured()
                .iter()
                .map(|(q, sigma)| {
                    Some(Measured {
                        value: q.value(pt) + sigma * noise.normal(),
                        sigma: Some(*sigma),
                    })
                })
                .collect();
            rows.push(Row {
                line: rows.len() + 2,
                steering_ratio: curve.steering_ratio,
                given: p.given,
                traction_angle_deg: None,
                values,
            });
        }
    }
    Measurements {
        given: GivenKind::OuterSlip,
        quantities: measured().iter().map(|(q, _)| *q).collect(),
        rows,
    }
}

/// `data` as a measurement CSV (the sweep CSV's columns), for a file of
/// the same rows.
pub fn to_csv(data: &Measurements) -> String {
    let mut s = String::from("steering_ratio,outer_slip");
    for q in &data.quantities {
        let c = q.csv_column().unwrap_or_default();
        s += &format!(",{c},sigma_{c}");
    }
    s.push('\n');
    for r in &data.rows {
        s += &format!("{},{}", r.steering_ratio, r.given);
        for m in &r.values {
            match m {
                Some(m) => s += &format!(",{},{}", m.value, m.sigma.unwrap_or(1.0)),
                None => s += ",,",
            }
        }
        s.push('\n');
    }
    s
}

/// The free parameters of the reference fit ([`reference_fit`]).
pub const REFERENCE_FREE: [&str; 3] = [
    "soil.k1",
    "soil.shear_long.friction",
    "soil.shear_lat.friction",
];

/// The reference data of `rows` rows: the model bulldozer (its preset, at
/// its speed), K 1.6 and 2.2, outer slips 0.1 to 0.6, seed 1.
pub fn reference_data(rows: usize) -> Result<(RawPreset, Measurements), String> {
    let raw = preset::load_builtin_raw("model_bulldozer").map_err(|e| e.to_string())?;
    let params = Preset::try_from(raw.clone())
        .map_err(|e| e.to_string())?
        .params;
    let spec = Synthetic {
        steering_ratios: vec![1.6, 2.2],
        rows,
        slips: (0.1, 0.6),
        seed: 1,
    };
    Ok((raw, model_made(&params, &spec)))
}

/// The reference fit of `rows` rows: [`REFERENCE_FREE`] fitted to
/// [`reference_data`] from the true constants, as the benchmarks and
/// `trackturn bench-fit` (native) and `bench_fit_ms` (the browser) time
/// it.
pub fn reference_fit(rows: usize) -> Result<Fit, String> {
    let (raw, data) = reference_data(rows)?;
    super::fit(&raw, &data, &REFERENCE_FREE).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_noise_is_standard_normal() {
        let mut n = Noise(7);
        let xs: Vec<f64> = (0..20_000).map(|_| n.normal()).collect();
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / xs.len() as f64;
        assert!(mean.abs() < 0.03, "{mean}");
        assert!((var - 1.0).abs() < 0.03, "{var}");
    }
}
