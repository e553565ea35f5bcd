//! The statistics at the optimum: standard errors, correlations and the
//! unidentified parameters from `JᵀJ` (see the module doc of
//! [`crate::fit`]).

use super::bounds::Free;

/// Standard errors, correlation matrix and the unidentified parameters at
/// the optimum (module doc).
pub(super) fn uncertainty(
    jacobian: &[f64],
    residuals: &[f64],
    vars: &[Free],
    all_sigma: bool,
) -> (Vec<f64>, Vec<Vec<f64>>, Vec<String>) {
    let n = vars.len();
    let m = residuals.len();
    let j = nalgebra::DMatrix::from_row_slice(m, n, jacobian);
    let jtj = j.transpose() * &j;
    let ssr: f64 = residuals.iter().map(|r| r * r).sum();
    let scale = if all_sigma || m <= n {
        1.0
    } else {
        ssr / (m - n) as f64
    };
    // A parameter is unidentified where JᵀJ has (numerically) no rank in
    // its direction: its SVD's small singular values.
    let svd = jtj.clone().svd(true, true);
    let smax = svd.singular_values.max();
    let tiny = smax * 1e-12;
    let mut unidentified = Vec::new();
    let (Some(u), Some(vt)) = (svd.u.as_ref(), svd.v_t.as_ref()) else {
        return (
            vec![f64::INFINITY; n],
            vec![vec![f64::NAN; n]; n],
            vars.iter().map(|v| v.name.clone()).collect(),
        );
    };
    let mut cov = nalgebra::DMatrix::<f64>::zeros(n, n);
    for (k, &s) in svd.singular_values.iter().enumerate() {
        if s > tiny {
            cov += (vt.row(k).transpose() * u.column(k).transpose()) / s;
        } else {
            for (i, v) in vars.iter().enumerate() {
                if vt[(k, i)].abs() > 1e-3 && !unidentified.contains(&v.name) {
                    unidentified.push(v.name.clone());
                }
            }
        }
    }
    cov *= scale;
    let std: Vec<f64> = (0..n)
        .map(|i| {
            if unidentified.contains(&vars[i].name) {
                f64::INFINITY
            } else {
                cov[(i, i)].max(0.0).sqrt()
            }
        })
        .collect();
    let corr = (0..n)
        .map(|a| {
            (0..n)
                .map(|b| {
                    if std[a].is_finite() && std[b].is_finite() && std[a] > 0.0 && std[b] > 0.0 {
                        cov[(a, b)] / (std[a] * std[b])
                    } else {
                        f64::NAN
                    }
                })
                .collect()
        })
        .collect();
    (std, corr, unidentified)
}
