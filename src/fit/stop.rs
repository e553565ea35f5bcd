//! When a fit has converged in the statistical sense: rules on top of the
//! optimiser's own tolerances, in units of the estimates' standard errors
//! (see the module doc of [`crate::fit`] and [`super::DECREMENT_TOLERANCE`]).
//!
//! The model's sum of squares is smooth plus small steps: rows next to a
//! switch of the model (a span root's branch, MODEL.md G4; a node's
//! lift-off) move between neighbouring roots as the constants change.
//! MINPACK's relative tolerances then are never met, and the optimiser
//! creeps toward the edge of a step by ever shorter steps. These rules end
//! it where going on cannot move the estimates by a meaningful amount.

use std::cell::Cell;

use nalgebra_lm::{DMatrix, DVector};

/// Why the fit stopped by one of these rules.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Converged {
    /// The Gauss–Newton decrement is below [`super::DECREMENT_TOLERANCE`].
    Decrement,
    /// Two accepted steps in a row lowered the sum of squares by less than
    /// [`super::NEGLIGIBLE_FALL`].
    NoFall,
    /// Two trials in a row within [`super::TINY_STEP`] standard errors of
    /// the best values gained less than [`super::NEGLIGIBLE_FALL`].
    TinySteps,
    /// The decrement is within the model's noise floor measured in this
    /// run ([`Stopping::noise`]).
    Noise,
}

impl Converged {
    /// The reason in words.
    pub(super) fn words(self) -> &'static str {
        match self {
            Converged::Decrement => {
                "converged: the estimates are within a tenth of a standard error of the optimum"
            }
            Converged::NoFall => {
                "converged: the misfit no longer falls (by a thousandth of its unit a step)"
            }
            Converged::TinySteps => {
                "converged: steps of a tenth of a standard error no longer lower the misfit"
            }
            Converged::Noise => {
                "converged: what the misfit could still fall is within the model's numerical noise"
            }
        }
    }
}

/// The state of the rules over a run of the optimiser.
pub(super) struct Stopping {
    /// Whether the tolerances are scaled by the residuals' variance
    /// `SSR/(m − n)` (some σ not given).
    scaled: bool,
    pub(super) converged: Cell<Option<Converged>>,
    last_ssr: Cell<f64>,
    small_falls: Cell<usize>,
    tiny_tries: usize,
    /// `|actual − predicted|` sum of squares of the trials within
    /// [`super::PROBE_STEP`] standard errors of the best values: the
    /// model's noise floor as this fit meets it ([`Stopping::noise`]).
    probes: Vec<f64>,
}

impl Stopping {
    pub(super) fn new(scaled: bool) -> Stopping {
        Stopping {
            scaled,
            converged: Cell::new(None),
            last_ssr: Cell::new(f64::INFINITY),
            small_falls: Cell::new(0),
            tiny_tries: 0,
            probes: Vec::new(),
        }
    }

    /// The noise floor of the sum of squares measured so far: the largest
    /// prediction error of a probe (`None` before one). Over a step of
    /// half a standard error the linearised model's own error is a small
    /// part of a unit, and most probes meet their prediction to a few
    /// hundredths; those that miss by more are rows that moved to a
    /// neighbouring root, and the size of such a jump is what the
    /// optimiser cannot see through (measured on 1,000 model-made rows:
    /// probes off by 0.01–0.05, and by 0.43–0.86 where rows jumped).
    pub(super) fn noise(&self) -> Option<f64> {
        self.probes.iter().copied().reduce(f64::max)
    }

    /// The unit of the sum of squares: 1 with every σ given, else the
    /// residuals' variance.
    fn unit(&self, ssr: f64, m: usize, n: usize) -> f64 {
        if self.scaled && m > n {
            ssr / (m - n) as f64
        } else {
            1.0
        }
    }

    /// At the Jacobian `j` of an accepted point with residuals `r` and `n`
    /// parameters: whether the fit has converged (then remembered).
    pub(super) fn at_jacobian(&self, j: &DMatrix<f64>, r: &[f64], n: usize) -> bool {
        let ssr: f64 = r.iter().map(|v| v * v).sum();
        let unit = self.unit(ssr, r.len(), n);
        let fall = self.last_ssr.replace(ssr) - ssr;
        let small = if fall < super::NEGLIGIBLE_FALL * unit {
            self.small_falls.get() + 1
        } else {
            0
        };
        self.small_falls.set(small);
        let d = decrement(j, r);
        let noise = self.noise().map(|e| e.min(super::NOISE_CAP * unit));
        let why = if d.is_some_and(|d| d <= super::DECREMENT_TOLERANCE * unit) {
            Some(Converged::Decrement)
        } else if d.is_some_and(|d| noise.is_some_and(|e| d <= e)) {
            Some(Converged::Noise)
        } else if small >= 2 {
            Some(Converged::NoFall)
        } else {
            None
        };
        self.converged.set(why);
        why.is_some()
    }

    /// At a trial whose step from the best values has the length `step`
    /// in standard errors (`‖J·Δx‖`, `None` where unknown) and whose sum of
    /// squares is `ssr` (`None`: some row did not solve), the best being
    /// `best_ssr`, of `m` entries and `n` parameters: whether the fit has
    /// converged (then remembered).
    pub(super) fn at_trial(&mut self, trial: Trial, best_ssr: f64, m: usize, n: usize) -> bool {
        let Trial {
            step,
            ssr,
            predicted,
        } = trial;
        let unit = self.unit(best_ssr, m, n);
        if let (Some(s), Some(actual), Some(p)) = (step, ssr, predicted)
            && s <= super::PROBE_STEP
        {
            self.probes.push((actual - p).abs());
        }
        let tiny = step.is_some_and(|s| s * s <= super::TINY_STEP.powi(2) * unit);
        let gained = ssr.map_or(0.0, |s| best_ssr - s);
        self.tiny_tries = if tiny && gained < super::NEGLIGIBLE_FALL * unit {
            self.tiny_tries + 1
        } else {
            0
        };
        if self.tiny_tries >= 2 {
            self.converged.set(Some(Converged::TinySteps));
            return true;
        }
        false
    }
}

/// What a trial tells the rules: its step from the best values in
/// standard errors (`‖J·Δx‖`), its sum of squares (`None`: some row did
/// not solve) and the one the best values' linearisation predicted
/// (`‖r + J·Δx‖²`); `None` where the best has no Jacobian yet.
#[derive(Debug, Clone, Copy)]
pub(super) struct Trial {
    pub(super) step: Option<f64>,
    pub(super) ssr: Option<f64>,
    pub(super) predicted: Option<f64>,
}

/// The Gauss–Newton decrement `rᵀJ(JᵀJ)⁺Jᵀr` of residuals `r` and their
/// Jacobian `j`: how much the sum of squares of the linearised problem can
/// still fall, the same in any parametrisation (θ or x). `None` where it
/// cannot be computed.
pub(super) fn decrement(j: &DMatrix<f64>, r: &[f64]) -> Option<f64> {
    let r = DVector::from_column_slice(r);
    let g = j.transpose() * &r;
    let jtj = j.transpose() * j;
    let step = jtj.svd(true, true).solve(&g, 1e-12).ok()?;
    let d = g.dot(&step);
    d.is_finite().then_some(d.max(0.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_decrement_is_the_fall_of_a_linear_problem() {
        // r(x) = J x − y: from x = 0 the least-squares fall is ‖P y‖².
        let j = DMatrix::from_row_slice(3, 1, &[1.0, 1.0, 1.0]);
        let r = [-1.0, -2.0, -3.0];
        // The best x is 2, leaving residuals (1, 0, −1): SSR 14 → 2.
        let d = decrement(&j, &r).unwrap();
        assert!((d - 12.0).abs() < 1e-12, "{d}");
    }

    #[test]
    fn tiny_steps_that_gain_nothing_stop_after_two() {
        let mut s = Stopping::new(false);
        let t = |step: f64, ssr: Option<f64>| Trial {
            step: Some(step),
            ssr,
            predicted: None,
        };
        assert!(!s.at_trial(t(0.05, Some(10.0)), 10.0, 100, 2));
        // A tiny step that gains: the count starts again.
        assert!(!s.at_trial(t(0.05, Some(9.0)), 10.0, 100, 2));
        assert!(!s.at_trial(t(0.05, None), 9.0, 100, 2));
        // A long step does not count.
        assert!(!s.at_trial(t(1.0, Some(9.5)), 9.0, 100, 2));
        assert!(!s.at_trial(t(0.01, Some(9.0)), 9.0, 100, 2));
        assert!(s.at_trial(t(0.01, Some(9.001)), 9.0, 100, 2));
        assert_eq!(s.converged.get(), Some(Converged::TinySteps));
    }

    #[test]
    fn a_decrement_within_the_measured_noise_stops() {
        let mut s = Stopping::new(false);
        let j = DMatrix::from_row_slice(2, 1, &[1.0, 1.0]);
        // Decrement (0.3 + 0.3)²/2 = 0.18: above the tolerance of 0.01.
        let r = [0.3, 0.3];
        assert!(!s.at_jacobian(&j, &r, 1));
        assert_eq!(s.noise(), None);
        // A probe half a standard error long missed its prediction by 0.4,
        // one a whole standard error long (no probe) by 5.
        let probe = Trial {
            step: Some(0.4),
            ssr: Some(1.0),
            predicted: Some(0.6),
        };
        let far = Trial {
            step: Some(1.0),
            ssr: Some(6.0),
            predicted: Some(1.0),
        };
        assert!(!s.at_trial(far, 0.18, 2, 1));
        assert!(!s.at_trial(probe, 0.18, 2, 1));
        assert!((s.noise().unwrap() - 0.4).abs() < 1e-12);
        let r2 = [0.3, 0.2999];
        assert!(s.at_jacobian(&j, &r2, 1));
        assert_eq!(s.converged.get(), Some(Converged::Noise));
    }

    #[test]
    fn falls_below_a_thousandth_twice_stop() {
        let s = Stopping::new(false);
        // A Jacobian with a large decrement, so only the falls can stop.
        let j = DMatrix::from_row_slice(2, 1, &[1.0, 1.0]);
        let r = [5.0, 5.0];
        assert!(!s.at_jacobian(&j, &r, 1));
        let r2 = [5.0, 4.9999];
        assert!(!s.at_jacobian(&j, &r2, 1));
        let r3 = [5.0, 4.9998];
        assert!(s.at_jacobian(&j, &r3, 1));
        assert_eq!(s.converged.get(), Some(Converged::NoFall));
    }
}
