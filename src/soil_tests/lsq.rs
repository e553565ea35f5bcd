//! A small least-squares fit of a model `y(θ; reading)` with its gradient
//! to the readings' observed values, by the `levenberg-marquardt` crate (as
//! the turning fit), and the estimates' standard errors and correlations
//! from `(JᵀJ)⁻¹·SSR/(m − n)` at the optimum (the readings carry no σ of
//! their own: their scatter stands for it).

use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra_lm::{DMatrix, DVector, Dyn, Owned};

/// A model value and its gradient in the parameters.
pub(super) type Model<'a, R> = &'a dyn Fn(&[f64], &R) -> (f64, Vec<f64>);

/// The result of a fit.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Estimates {
    pub(super) values: Vec<f64>,
    /// Infinite where the readings cannot fix a parameter.
    pub(super) std_errors: Vec<f64>,
    pub(super) correlation: Vec<Vec<f64>>,
    /// Root-mean-square residual, in the observed unit.
    pub(super) rmsd: f64,
    pub(super) converged: bool,
}

struct Problem<'a, R> {
    readings: &'a [R],
    observed: &'a dyn Fn(&R) -> f64,
    model: Model<'a, R>,
    params: DVector<f64>,
}

impl<R> Problem<'_, R> {
    fn residual_vec(&self, p: &[f64]) -> Vec<f64> {
        self.readings
            .iter()
            .map(|r| (self.model)(p, r).0 - (self.observed)(r))
            .collect()
    }

    fn jacobian_rows(&self, p: &[f64]) -> Vec<Vec<f64>> {
        self.readings.iter().map(|r| (self.model)(p, r).1).collect()
    }
}

impl<R> LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_, R> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, p: &DVector<f64>) {
        self.params.copy_from(p);
    }

    fn params(&self) -> DVector<f64> {
        self.params.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        let r = self.residual_vec(self.params.as_slice());
        r.iter()
            .all(|v| v.is_finite())
            .then(|| DVector::from_vec(r))
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let rows = self.jacobian_rows(self.params.as_slice());
        let n = self.params.len();
        let ok = rows
            .iter()
            .all(|g| g.len() == n && g.iter().all(|v| v.is_finite()));
        ok.then(|| DMatrix::from_fn(rows.len(), n, |i, j| rows[i][j]))
    }
}

/// Fit `model` from `start` to the `observed` values of `readings`.
pub(super) fn fit<R>(
    readings: &[R],
    start: &[f64],
    model: Model<'_, R>,
    observed: &dyn Fn(&R) -> f64,
) -> Estimates {
    let problem = Problem {
        readings,
        observed,
        model,
        params: DVector::from_column_slice(start),
    };
    let (problem, report) = LevenbergMarquardt::new().minimize(problem);
    let p: Vec<f64> = problem.params.iter().copied().collect();
    let r = problem.residual_vec(&p);
    let m = r.len();
    let n = p.len();
    let ssr: f64 = r.iter().map(|v| v * v).sum();
    let (std_errors, correlation) = uncertainty(&problem.jacobian_rows(&p), ssr, m, n);
    Estimates {
        values: p,
        std_errors,
        correlation,
        rmsd: (ssr / m.max(1) as f64).sqrt(),
        converged: report.termination.was_successful(),
    }
}

/// Standard errors and correlations from the Jacobian rows at the optimum
/// and the sum of squares (module doc); infinite errors where `JᵀJ` is
/// singular or there is no degree of freedom.
fn uncertainty(rows: &[Vec<f64>], ssr: f64, m: usize, n: usize) -> (Vec<f64>, Vec<Vec<f64>>) {
    let j = nalgebra::DMatrix::from_fn(m, n, |i, k| rows[i][k]);
    let jtj = j.transpose() * &j;
    let inf = (vec![f64::INFINITY; n], vec![vec![f64::NAN; n]; n]);
    if m <= n {
        return inf;
    }
    let Some(inv) = jtj.try_inverse() else {
        return inf;
    };
    let cov = inv * (ssr / (m - n) as f64);
    let std: Vec<f64> = (0..n).map(|i| cov[(i, i)].max(0.0).sqrt()).collect();
    let corr = (0..n)
        .map(|a| (0..n).map(|b| cov[(a, b)] / (std[a] * std[b])).collect())
        .collect();
    (std, corr)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A straight line through exact points comes back exactly, with zero
    /// standard errors; with scatter, the textbook standard errors of a
    /// line fit.
    #[test]
    fn a_line_fit_gives_the_textbook_errors() {
        let xs: Vec<(f64, f64)> = (0..5).map(|i| (i as f64, 1.0 + 2.0 * i as f64)).collect();
        let line = |p: &[f64], r: &(f64, f64)| (p[0] + p[1] * r.0, vec![1.0, r.0]);
        let e = fit(&xs, &[0.0, 0.0], &line, &|r| r.1);
        assert!((e.values[0] - 1.0).abs() < 1e-9 && (e.values[1] - 2.0).abs() < 1e-9);
        assert!(e.std_errors.iter().all(|s| *s < 1e-6));
        // y = 1 + 2x + (+1, −1, 0, −1, +1): the slope's σ is s/√Sxx with
        // s² = SSR/(m − 2).
        let noise = [1.0, -1.0, 0.0, -1.0, 1.0];
        let ys: Vec<(f64, f64)> = xs.iter().zip(noise).map(|(r, e)| (r.0, r.1 + e)).collect();
        let e = fit(&ys, &[0.0, 0.0], &line, &|r| r.1);
        let ssr: f64 = ys
            .iter()
            .map(|r| (e.values[0] + e.values[1] * r.0 - r.1).powi(2))
            .sum();
        let s2 = ssr / 3.0;
        // Sxx of 0..4 about its mean 2 is 10.
        assert!((e.std_errors[1] - (s2 / 10.0).sqrt()).abs() < 1e-9);
        assert!(e.converged);
    }
}
