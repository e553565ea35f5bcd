//! `trackturn`: the command-line front end of the steady-turning model.
//!
//! ```text
//! trackturn solve   [--preset FILE|NAME] [--steering-ratio K] [--outer-slip I | --drawbar-pull N] ...
//! trackturn sweep   [--preset FILE|NAME] [--steering-ratio LIST] (--outer-slip RANGE | --drawbar-pull RANGE) ...
//! trackturn sweep   ... --speed RANGE --steering-ratio K (--outer-slip I | --drawbar-pull N)
//! trackturn limit-speed [same options as solve] [--format text|json]
//! trackturn sensitivity [same options as solve] [--format json|csv]
//! trackturn soil-fit [--plates FILE] [--shear FILE] [--vehicle ID | --track-width-cm B] [--format text|json] [--write-soil OUT.ron]
//! trackturn presets
//! trackturn link    [--preset FILE|NAME] [--steering-ratio K] ... [--base-url URL]
//! trackturn [gui]       # the interactive app (feature `gui`, the default);
//!                        # `gui --preset ID|FILE --vehicle ID --soil ID …` opens it on that case
//! ```
//!
//! Errors are one line, `trackturn: <message>`, on stderr. Exit codes: 0
//! success (a sweep succeeds even if some points failed: they are printed
//! with `converged=false` and the reason); 1 a `solve` that did not converge
//! or a `limit-speed` that located no limit (the record is still printed);
//! 2 bad input (unknown preset, preset parse
//! error, value out of range, malformed range, bad usage).
//!
//! This file holds only the clap definitions and the dispatch
//! (`main` → `run` → `ExitCode`); what each command does is in [`cli`].

mod cli;

use std::process::ExitCode;

use anyhow::{Result, bail};
use clap::{ArgGroup, Args, Parser, Subcommand, ValueEnum};

use trackturn::Closure;

use cli::values::{Values, parse_values};

fn main() -> ExitCode {
    match run() {
        Ok(code) => code,
        Err(err) => {
            // `{:#}` prints the whole context chain on one line.
            let msg = format!("{err:#}").replace(['\n', '\r'], " ");
            eprintln!("trackturn: {msg}");
            ExitCode::from(2)
        }
    }
}

/// Steady turning of a rigid-suspension tracked vehicle on soft soil
/// (after Thai & Muro 1999).
#[derive(Debug, Parser)]
#[command(name = "trackturn", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Solve one operating point and print it (JSON or a table).
    Solve(SolveArgs),
    /// Sweep outer slip or drawbar pull for one or more steering ratios, or
    /// the speed (a range of --speed) at one K and one given value.
    Sweep(SweepArgs),
    /// The largest speed with a sane steady turn at the case's K and slip
    /// (or drawbar pull), why the turn ends there, and the point at the limit.
    LimitSpeed(LimitArgs),
    /// Derivatives and elasticities of the main outputs in every input at
    /// the solved operating point (JSON or CSV).
    Sensitivity(SensitivityArgs),
    /// Fit model constants to measured data (a CSV with the sweep CSV's columns)
    Fit(FitArgs),
    /// Soil constants from a lab's plate-sinkage and shear tests (CSV), as the model's soil for the vehicle
    SoilFit(SoilFitArgs),
    /// List the built-in presets.
    Presets,
    /// Open the interactive app (also what `trackturn` alone does), on the
    /// last session's case or on the case of the options.
    Gui(GuiArgs),
    /// Print a link that opens this case in the browser build.
    Link(LinkArgs),
    /// Time the reference curve (model bulldozer, K = 1.6, 45 points), ms:
    /// the native side of the browser/native solver ratio. With `--link`,
    /// the figure set of that case instead, on one thread.
    #[command(hide = true)]
    BenchCurve {
        /// The case of a share link (`#p=…`): time its figure set (the
        /// operating point, then the curve of its K and of each `--set` K)
        #[arg(long, value_name = "FRAGMENT")]
        link: Option<String>,
        /// The figure set's steering ratios besides the case's own
        #[arg(long, value_delimiter = ',', default_values_t = [1.6, 2.2, 3.2])]
        set: Vec<f64>,
    },
    /// Time the reference fit of model-made rows (three soil constants
    /// from the true values), ms: the native side of the browser/native
    /// fit ratio.
    #[command(hide = true)]
    BenchFit {
        /// Rows of model-made data
        #[arg(long, default_value_t = 1000)]
        rows: usize,
        /// Write the model-made rows to this CSV instead of fitting them
        /// (the browser test's measurements)
        #[arg(long, value_name = "FILE.csv")]
        write_data: Option<String>,
    },
}

/// The operating point of a one-point command (`solve`, `sensitivity`,
/// `link`); each overrides the preset's value.
#[derive(Debug, Args)]
struct PointArgs {
    /// Steering ratio K = V_to/V_ti, 1 to 20 (1 = straight running)
    #[arg(long, value_name = "K", allow_negative_numbers = true)]
    steering_ratio: Option<f64>,
    /// Given outer-track slip i_o in (-1, 1); the drawbar pull is solved for
    #[arg(
        long,
        value_name = "I",
        allow_negative_numbers = true,
        conflicts_with = "drawbar_pull"
    )]
    outer_slip: Option<f64>,
    /// Given drawbar pull T4 in N (|T4| at most 10 W); the outer slip is solved for
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    drawbar_pull: Option<f64>,
}

/// Options of `limit-speed`.
#[derive(Debug, Args)]
struct LimitArgs {
    #[command(flatten)]
    common: Common,
    #[command(flatten)]
    point: PointArgs,
    /// Output format
    #[arg(long, value_enum, default_value_t = SolveFormat::Text)]
    format: SolveFormat,
    /// Units of the text: si (kN, m) or paper (N, cm, the file units); default: paper below 10 kN of vehicle weight, else si. JSON keeps the file units
    #[arg(long, value_name = "si|paper")]
    units: Option<trackturn::units::UnitSystem>,
}

/// Options of `gui`: a case to open the app on (as `solve` takes one);
/// none, the last session's.
#[derive(Debug, Args)]
struct GuiArgs {
    #[command(flatten)]
    common: Common,
    #[command(flatten)]
    point: PointArgs,
}

/// Options of `link`.
#[derive(Debug, Args)]
struct LinkArgs {
    #[command(flatten)]
    common: Common,
    #[command(flatten)]
    point: PointArgs,
    /// Address of the served web build; the link is printed as URL#p=…
    #[arg(long, value_name = "URL", default_value = "")]
    base_url: String,
}

/// Options shared by `solve` and `sweep`; each overrides the preset's value.
#[derive(Debug, Args)]
struct Common {
    /// Built-in preset id or path to a .ron preset file [default: the default preset]
    #[arg(long, value_name = "FILE|NAME")]
    preset: Option<String>,
    /// A vehicle of the library (`trackturn presets`): replaces the preset's vehicle
    #[arg(long, value_name = "ID")]
    vehicle: Option<String>,
    /// A soil of the library (`trackturn presets`), converted for the vehicle: replaces the preset's soil
    #[arg(long, value_name = "ID")]
    soil: Option<String>,
    /// Sixth equation: full rigid-body pitch balance, or the paper's pole closure
    #[arg(long, value_enum, value_name = "full|paper")]
    closure: Option<ClosureArg>,
    /// Sections per track, 10 to 4000
    #[arg(long, value_name = "N")]
    sections: Option<usize>,
    /// Traction (drawbar) angle α in degrees, positive toward the turn centre, |α| < 90
    #[arg(long, value_name = "A", allow_negative_numbers = true)]
    traction_angle_deg: Option<f64>,
    /// Speed of the outer track V_to, 0 to 3000 cm/s: cm/s, or with a unit (15km/h, 4m/s); 0 = the paper's slow turn.
    /// In `sweep`, a range (0:20:1km/h) sweeps the speed
    #[arg(long, value_name = "V", value_parser = cli::values::parse_speeds)]
    speed: Option<Values>,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum ClosureArg {
    Full,
    Paper,
}

impl From<ClosureArg> for Closure {
    fn from(c: ClosureArg) -> Self {
        match c {
            ClosureArg::Full => Closure::Full,
            ClosureArg::Paper => Closure::Paper,
        }
    }
}

#[derive(Debug, Args)]
struct SolveArgs {
    #[command(flatten)]
    common: Common,
    #[command(flatten)]
    point: PointArgs,
    /// Include per-node profiles of both tracks (JSON only)
    #[arg(long)]
    profiles: bool,
    /// ±1σ of the main outputs from the covariance in the JSON of `trackturn fit` or `trackturn soil-fit` (first order: σ² = gᵀΣg)
    #[arg(long, value_name = "FILE.json")]
    uncertainty: Option<String>,
    /// Output format
    #[arg(long, value_enum, default_value_t = SolveFormat::Text)]
    format: SolveFormat,
    /// Units of the text table: si (kN, m, kPa, km/h) or paper (N, cm, the file units); default: paper below 10 kN of vehicle weight, else si. JSON keeps the file units
    #[arg(long, value_name = "si|paper")]
    units: Option<trackturn::units::UnitSystem>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum SolveFormat {
    Json,
    Text,
}

#[derive(Debug, Args)]
struct SensitivityArgs {
    #[command(flatten)]
    common: Common,
    #[command(flatten)]
    point: PointArgs,
    /// Output format (CSV: one row per input and output)
    #[arg(long, value_enum, default_value_t = SensitivityFormat::Json)]
    format: SensitivityFormat,
}

/// Options of `fit`.
#[derive(Debug, Args)]
struct FitArgs {
    #[command(flatten)]
    common: Common,
    /// Measurements: a CSV with the sweep CSV's columns (steering_ratio, outer_slip or drawbar_pull_n, outputs, sigma_<output>)
    #[arg(long, value_name = "FILE")]
    data: String,
    /// The parameters to fit, comma separated dotted paths (soil.k1,soil.shear_lat.friction; see `trackturn sensitivity`)
    #[arg(long, value_name = "LIST", value_delimiter = ',', required = true)]
    free: Vec<String>,
    /// Write the preset with the fitted values to this RON file
    #[arg(long, value_name = "OUT.ron")]
    write_preset: Option<String>,
    /// Output format
    #[arg(long, value_enum, default_value_t = SolveFormat::Text)]
    format: SolveFormat,
    /// Units of the text table: si (kN, m, kPa, km/h) or paper (N, cm, the file units); default: paper below 10 kN of vehicle weight, else si. JSON keeps the file units
    #[arg(long, value_name = "si|paper")]
    units: Option<trackturn::units::UnitSystem>,
}

/// Options of `soil-fit`.
#[derive(Debug, Args)]
struct SoilFitArgs {
    #[command(flatten)]
    common: Common,
    /// Plate-sinkage readings: a CSV with plate_width_<unit> or plate_diameter_<unit>, sinkage_<unit>, pressure_<unit> (or load_<unit>), optionally test
    #[arg(long, value_name = "FILE")]
    plates: Option<String>,
    /// Shear readings: a CSV with normal_stress_<unit>, shear_displacement_<unit>, shear_stress_<unit>, optionally test
    #[arg(long, value_name = "FILE")]
    shear: Option<String>,
    /// The track width the soil is converted for (Bekker's b) [default: the case's vehicle's]
    #[arg(long, value_name = "B")]
    track_width_cm: Option<f64>,
    /// Write the model's soil (RON, the `soil` part of a preset) to this file
    #[arg(long, value_name = "OUT.ron")]
    write_soil: Option<String>,
    /// Output format
    #[arg(long, value_enum, default_value_t = SolveFormat::Text)]
    format: SolveFormat,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum SensitivityFormat {
    Json,
    Csv,
}

#[derive(Debug, Args)]
#[command(group(ArgGroup::new("given").args(["outer_slip", "drawbar_pull"]).required(true)))]
struct SweepArgs {
    #[command(flatten)]
    common: Common,
    /// Steering ratios, one curve each: a comma list and/or START:STOP:STEP ranges [default: the preset's]
    #[arg(long, value_name = "LIST", value_parser = parse_values, allow_hyphen_values = true)]
    steering_ratio: Option<Values>,
    /// Sweep the outer slip over START:STOP:STEP (stop included) or a comma list
    #[arg(long, value_name = "RANGE", value_parser = parse_values, allow_hyphen_values = true)]
    outer_slip: Option<Values>,
    /// Sweep the drawbar pull (N) over START:STOP:STEP (stop included) or a comma list
    #[arg(long, value_name = "RANGE", value_parser = parse_values, allow_hyphen_values = true)]
    drawbar_pull: Option<Values>,
    /// Output format
    #[arg(long, value_enum, default_value_t = SweepFormat::Csv)]
    format: SweepFormat,
    /// ±1σ of the main outputs at every point (`sigma_<column>` in CSV, `sigma` in JSON) from the JSON of `trackturn fit` or `trackturn soil-fit`
    #[arg(long, value_name = "FILE.json")]
    uncertainty: Option<String>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum SweepFormat {
    Csv,
    Json,
}

fn run() -> Result<ExitCode> {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(err) => {
            use clap::error::ErrorKind;
            if matches!(
                err.kind(),
                ErrorKind::DisplayHelp | ErrorKind::DisplayVersion
            ) {
                err.print()?;
                return Ok(ExitCode::SUCCESS);
            }
            // clap's message is several paragraphs (message, usage, tip);
            // keep the first, on one line.
            let text = err.to_string();
            let first: Vec<&str> = text
                .lines()
                .take_while(|l| !l.trim().is_empty())
                .map(str::trim)
                .collect();
            let first = first.join(" ");
            let first = first.strip_prefix("error: ").unwrap_or(&first);
            bail!("{first} (see 'trackturn --help')");
        }
    };
    match cli.command {
        Some(Command::Solve(args)) => cli::solve::cmd_solve(&args),
        Some(Command::Sweep(args)) => cli::sweep::cmd_sweep(&args),
        Some(Command::LimitSpeed(args)) => cli::limit::cmd_limit_speed(&args),
        Some(Command::Sensitivity(args)) => cli::sensitivity::cmd_sensitivity(&args),
        Some(Command::Fit(args)) => cli::fit::cmd_fit(&args),
        Some(Command::SoilFit(args)) => cli::soil_fit::cmd_soil_fit(&args),
        Some(Command::Presets) => cli::presets::cmd_presets(),
        Some(Command::Link(args)) => cli::link::cmd_link(&args),
        Some(Command::BenchCurve { link, set }) => match link {
            Some(link) => cli::bench::cmd_bench_figure_set(&link, &set),
            None => cli::bench::cmd_bench_curve(),
        },
        Some(Command::BenchFit { rows, write_data }) => {
            cli::bench::cmd_bench_fit(rows, write_data.as_deref())
        }
        Some(Command::Gui(args)) => cli::gui::open_gui(Some(&args)),
        None => cli::gui::open_gui(None),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cli_definition_is_consistent() {
        <Cli as clap::CommandFactory>::command().debug_assert();
    }
}
