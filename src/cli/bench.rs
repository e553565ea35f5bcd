//! `bench-curve` (hidden): the native side of the browser/native solver ratio.

use std::process::ExitCode;

use anyhow::{Context, Result};

use super::emit;

/// Time the reference curve (model bulldozer, K = 1.6, 45 points) and print
/// the milliseconds and the number of points.
pub(crate) fn cmd_bench_curve() -> Result<ExitCode> {
    let t = std::time::Instant::now();
    let n = trackturn::continuation::reference_curve_points();
    emit(&format!(
        "{:.1} ms ({n} points)\n",
        t.elapsed().as_secs_f64() * 1e3
    ))?;
    Ok(ExitCode::SUCCESS)
}

/// Time the figure set of the case in a share link on one thread
/// (`trackturn::driver::figure_set_points`) and print the milliseconds and
/// points: the native side of the browser test's figure set (on Web
/// Workers, and on the page's thread by `bench_figure_set_ms`).
pub(crate) fn cmd_bench_figure_set(link: &str, set: &[f64]) -> Result<ExitCode> {
    let params = trackturn::share::decode(link)
        .map_err(|e| anyhow::anyhow!("--link: {e}"))?
        .params;
    let t = std::time::Instant::now();
    let points = trackturn::driver::figure_set_points(&params, set);
    emit(&format!(
        "{:.1} ms ({points} points)\n",
        t.elapsed().as_secs_f64() * 1e3
    ))?;
    Ok(ExitCode::SUCCESS)
}

/// Time the reference fit of `rows` model-made rows (three soil constants
/// from the true values, `trackturn::fit::synthetic::reference_fit`) and
/// print the milliseconds, rows and evaluations: the native side of the
/// browser/native fit ratio. With `write_data`, write the rows to that CSV
/// instead (no fit).
pub(crate) fn cmd_bench_fit(rows: usize, write_data: Option<&str>) -> Result<ExitCode> {
    use trackturn::fit::synthetic;
    if let Some(path) = write_data {
        let (_, data) = synthetic::reference_data(rows).map_err(anyhow::Error::msg)?;
        std::fs::write(path, synthetic::to_csv(&data))
            .with_context(|| format!("cannot write {path}"))?;
        return Ok(ExitCode::SUCCESS);
    }
    let t = std::time::Instant::now();
    let fit = synthetic::reference_fit(rows).map_err(anyhow::Error::msg)?;
    emit(&format!(
        "{:.1} ms ({rows} rows, {} evaluations, {})\n",
        t.elapsed().as_secs_f64() * 1e3,
        fit.iterations,
        fit.reason
    ))?;
    Ok(ExitCode::SUCCESS)
}
