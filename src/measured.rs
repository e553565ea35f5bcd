//! Measured data: a CSV of measurements read into [`Measurements`], and the
//! model compared with it ([`compare`]: RMSD, R² and mean relative error
//! per quantity).
//!
//! The columns are the sweep CSV's own names (`output::csv_columns`), so a
//! `trackturn sweep` CSV is itself valid input:
//!
//! - `steering_ratio` (required), `K` in [1, 20];
//! - the given quantity: `outer_slip` or `drawbar_pull_n`. With both
//!   present, the one equal to the `given` column (as a sweep writes it) is
//!   given and the other is a measured output; without a `given` column,
//!   `outer_slip` is given. A given outer slip is in (−1, 1); a given
//!   drawbar pull within `|T4| ≤ 10·W` at the largest weight the table
//!   allows (the case's own `10·W` is checked where the rows meet a case:
//!   [`Measurements::check_conditions`]);
//! - optionally `traction_angle_deg`, the traction angle of each row
//!   (else the preset's), `|α| < 90°`;
//! - any outputs (`inner_slip`, `turning_radius_cm`,
//!   `outer_sinkage_front_cm`, …), each optionally with `sigma_<name>`, its
//!   standard uncertainty in the same unit (else 1);
//! - the sweep's solver columns (`converged`, `reason`, `iterations`, …)
//!   are read past.
//!
//! Each row's inputs (its steering ratio, given quantity and traction
//! angle) are checked as they are read, by the bounds the preset validator
//! puts on `operation.steering_ratio`, `operation.mode.*` and
//! `operation.traction_angle_deg` ([`crate::limits`], in its words), so a
//! row out of them is refused there, not by a fit that finds no turn.
//!
//! An empty cell is a quantity not measured on that row. A bad file is an
//! error naming the line and column ([`DataError`]), never a partial read.
//! Pure: the text comes from the caller (a file, an upload).

pub mod compare;
pub mod curves;

pub use compare::{Agreement, Comparing, Comparison, agreement, compare};

use crate::inputs;
use crate::limits;
use crate::output::{self, Output};
use crate::params::{Mode, Params};
use crate::preset::{self, PresetError, RawPreset};

/// Why a measurement file could not be read; `line` and `column` are
/// 1-based, as an editor shows them.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DataError {
    #[error("line {line}, column {column} ({name}): {message}")]
    Cell {
        line: usize,
        column: usize,
        name: String,
        message: String,
    },
    #[error("line 1, column {column}: {message}")]
    Header { column: usize, message: String },
    /// A row that reads but does not suit the case it is used with (its
    /// drawbar pull over the vehicle's 10·W): the row's line and the
    /// column's name.
    #[error("line {line} ({name}): {message}")]
    Row {
        line: usize,
        name: String,
        message: String,
    },
    #[error("{0}")]
    File(String),
}

/// Which quantity the rows give (the operating mode of their solves).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum GivenKind {
    OuterSlip,
    DrawbarPull,
}

impl GivenKind {
    /// Its CSV column.
    pub fn column(self) -> &'static str {
        match self {
            GivenKind::OuterSlip => "outer_slip",
            GivenKind::DrawbarPull => "drawbar_pull_n",
        }
    }

    /// The operating mode with this quantity at `value`.
    pub fn mode(self, value: f64) -> Mode {
        match self {
            GivenKind::OuterSlip => Mode::OuterSlip(value),
            GivenKind::DrawbarPull => Mode::DrawbarPull(value),
        }
    }
}

/// One measured value and its standard uncertainty.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Measured {
    pub value: f64,
    /// σ, in the quantity's unit; `None`: not given (weight 1).
    pub sigma: Option<f64>,
}

/// One row of measurements: the conditions and what was measured.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Row {
    /// The row's line in the file (1-based; the header is line 1).
    pub line: usize,
    pub steering_ratio: f64,
    /// The given quantity's value (outer slip, or drawbar pull in N).
    pub given: f64,
    /// The traction angle, degrees, if the file gives it.
    pub traction_angle_deg: Option<f64>,
    /// One entry per [`Measurements::quantities`], `None` where not measured.
    pub values: Vec<Option<Measured>>,
}

/// A measurement file, read.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Measurements {
    pub given: GivenKind,
    /// The measured outputs, in the file's column order.
    pub quantities: Vec<Output>,
    pub rows: Vec<Row>,
}

/// Split one CSV line into cells (RFC 4180 quotes: `"a, b"`, `""` inside).
pub(crate) fn split_line(line: &str) -> Vec<String> {
    let mut cells = vec![String::new()];
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                chars.next();
                if let Some(s) = cells.last_mut() {
                    s.push('"');
                }
            }
            ('"', _) => quoted = !quoted,
            (',', false) => cells.push(String::new()),
            (c, _) => {
                if let Some(s) = cells.last_mut() {
                    s.push(c);
                }
            }
        }
    }
    cells
}

/// What one header column is.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Column {
    SteeringRatio,
    Given,
    OuterSlip,
    DrawbarPull,
    TractionAngle,
    /// A measured output: its index in `quantities`.
    Value(usize),
    /// The σ of the measured output with this index.
    Sigma(usize),
    /// The σ of `outer_slip` / `drawbar_pull_n` (used where it is measured).
    SigmaOuterSlip,
    SigmaDrawbarPull,
    Ignored,
}

struct Header {
    columns: Vec<Column>,
    quantities: Vec<Output>,
}

fn header(cells: &[String]) -> Result<Header, DataError> {
    let names: Vec<&str> = cells.iter().map(|c| c.trim()).collect();
    let mut quantities: Vec<Output> = Vec::new();
    let mut columns = Vec::with_capacity(names.len());
    let err = |column: usize, message: String| DataError::Header { column, message };
    for (i, name) in names.iter().enumerate() {
        if names[..i].contains(name) {
            return Err(err(i + 1, format!("`{name}` appears twice")));
        }
        let column = match *name {
            "steering_ratio" => Column::SteeringRatio,
            "given" => Column::Given,
            "outer_slip" => Column::OuterSlip,
            "drawbar_pull_n" => Column::DrawbarPull,
            "traction_angle_deg" => Column::TractionAngle,
            // The sweep CSV's other record columns (its solver account):
            // read past.
            n if output::csv::is_record_column(n) => Column::Ignored,
            n if n.starts_with("sigma_") => Column::Ignored, // resolved below
            n => match output::quantity(n).filter(|q| q.csv_column().as_deref() == Some(n)) {
                Some(q) => {
                    quantities.push(q);
                    Column::Value(quantities.len() - 1)
                }
                None => {
                    return Err(err(
                        i + 1,
                        format!(
                            "`{n}` is not a column of trackturn's sweep CSV (steering_ratio, outer_slip or drawbar_pull_n, an output such as turning_radius_cm, or sigma_<output>)"
                        ),
                    ));
                }
            },
        };
        columns.push(column);
    }
    for (i, name) in names.iter().enumerate() {
        if let Some(of) = name.strip_prefix("sigma_") {
            if of == "outer_slip" || of == "drawbar_pull_n" {
                let has = names.contains(&of);
                if !has {
                    return Err(err(
                        i + 1,
                        format!("`{name}` has no column `{of}` to go with"),
                    ));
                }
                columns[i] = if of == "outer_slip" {
                    Column::SigmaOuterSlip
                } else {
                    Column::SigmaDrawbarPull
                };
                continue;
            }
            let index = quantities
                .iter()
                .position(|q| q.csv_column().as_deref() == Some(of))
                .ok_or_else(|| err(i + 1, format!("`{name}` has no column `{of}` to go with")))?;
            columns[i] = Column::Sigma(index);
        }
    }
    if !columns.contains(&Column::SteeringRatio) {
        return Err(err(1, "no `steering_ratio` column".into()));
    }
    if !columns.contains(&Column::OuterSlip) && !columns.contains(&Column::DrawbarPull) {
        return Err(err(
            1,
            "no given quantity: an `outer_slip` or a `drawbar_pull_n` column".into(),
        ));
    }
    Ok(Header {
        columns,
        quantities,
    })
}

/// A cell as a number; empty is `None`.
pub(crate) fn number(
    cell: &str,
    line: usize,
    column: usize,
    name: &str,
) -> Result<Option<f64>, DataError> {
    let cell = cell.trim();
    if cell.is_empty() {
        return Ok(None);
    }
    match cell.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(Some(v)),
        _ => Err(DataError::Cell {
            line,
            column,
            name: name.to_string(),
            message: format!("`{cell}` is not a number"),
        }),
    }
}

/// The cells of one data row, by role.
#[derive(Default)]
struct Cells {
    steering_ratio: Option<f64>,
    given: Option<f64>,
    outer_slip: Option<f64>,
    drawbar_pull: Option<f64>,
    traction_angle_deg: Option<f64>,
    values: Vec<Option<f64>>,
    sigmas: Vec<Option<f64>>,
    sigma_outer_slip: Option<f64>,
    sigma_drawbar_pull: Option<f64>,
}

/// A data line of `cells` cells under a header of `columns`: the error
/// naming the first missing or extra cell where they differ.
pub(crate) fn row_width(line: usize, cells: usize, columns: usize) -> Result<(), DataError> {
    if cells == columns {
        return Ok(());
    }
    Err(DataError::Cell {
        line,
        column: cells.min(columns) + 1,
        name: String::new(),
        message: format!("{cells} cells, the header has {columns}"),
    })
}

/// The lines of a CSV text that hold a header or data, with their 1-based
/// numbers: blank lines and `#` comments skipped.
pub(crate) fn data_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim_end_matches('\r')))
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
}

fn cells(h: &Header, names: &[String], raw: &[String], line: usize) -> Result<Cells, DataError> {
    row_width(line, raw.len(), h.columns.len())?;
    let n = h.quantities.len();
    let mut c = Cells {
        values: vec![None; n],
        sigmas: vec![None; n],
        ..Cells::default()
    };
    for (i, (col, cell)) in h.columns.iter().zip(raw).enumerate() {
        if *col == Column::Ignored {
            continue;
        }
        let v = number(cell, line, i + 1, names[i].trim())?;
        match *col {
            Column::SteeringRatio => c.steering_ratio = v,
            Column::Given => c.given = v,
            Column::OuterSlip => c.outer_slip = v,
            Column::DrawbarPull => c.drawbar_pull = v,
            Column::TractionAngle => c.traction_angle_deg = v,
            Column::Value(q) => c.values[q] = v,
            Column::Sigma(_) | Column::SigmaOuterSlip | Column::SigmaDrawbarPull => {
                if let Some(s) = v.filter(|s| *s <= 0.0) {
                    return Err(DataError::Cell {
                        line,
                        column: i + 1,
                        name: names[i].trim().to_string(),
                        message: format!("σ = {s} must be positive"),
                    });
                }
                match *col {
                    Column::Sigma(q) => c.sigmas[q] = v,
                    Column::SigmaOuterSlip => c.sigma_outer_slip = v,
                    _ => c.sigma_drawbar_pull = v,
                }
            }
            Column::Ignored => {}
        }
    }
    Ok(c)
}

/// Which column is given: the one equal to `given` where both are there.
fn given_kind(h: &Header, first: &Cells) -> GivenKind {
    let has = |c: Column| h.columns.contains(&c);
    match (has(Column::OuterSlip), has(Column::DrawbarPull)) {
        (true, true) => match (first.given, first.drawbar_pull, first.outer_slip) {
            (Some(g), Some(t), o) if g == t && o != Some(g) => GivenKind::DrawbarPull,
            _ => GivenKind::OuterSlip,
        },
        (false, true) => GivenKind::DrawbarPull,
        _ => GivenKind::OuterSlip,
    }
}

/// Read a measurement CSV (see the module doc). Blank lines and lines
/// starting with `#` are skipped; rows that measure nothing are dropped.
pub fn parse_csv(text: &str) -> Result<Measurements, DataError> {
    let mut lines = data_lines(text);
    let (_, head) = lines
        .next()
        .ok_or_else(|| DataError::File("the file is empty".into()))?;
    let names = split_line(head);
    let mut h = header(&names)?;
    let mut parsed = Vec::new();
    for (line, l) in lines {
        parsed.push((line, cells(&h, &names, &split_line(l), line)?));
    }
    let Some((_, first)) = parsed.first() else {
        return Err(DataError::File("no data rows under the header".into()));
    };
    let given = given_kind(&h, first);
    let other_measured = other_quantity(&mut h, given)?;
    let mut rows = Vec::new();
    for (line, c) in parsed {
        if let Some(row) = row_of(line, c, &names, h.quantities.len(), given, other_measured)? {
            rows.push(row);
        }
    }
    if rows.is_empty() {
        return Err(DataError::File("no row measures any output".into()));
    }
    Ok(Measurements {
        given,
        quantities: h.quantities,
        rows,
    })
}

/// The other of outer slip / drawbar pull than `given`, when its column is
/// there, is a measured output (first in the header's list): whether it is.
fn other_quantity(h: &mut Header, given: GivenKind) -> Result<bool, DataError> {
    let (other_column, other) = match given {
        GivenKind::OuterSlip => (Column::DrawbarPull, "drawbar_pull_n"),
        GivenKind::DrawbarPull => (Column::OuterSlip, "outer_slip"),
    };
    let other_measured = h.columns.contains(&other_column);
    if other_measured {
        let q = output::quantity(other)
            .ok_or_else(|| DataError::File(format!("`{other}` is not in the output table")))?;
        h.quantities.insert(0, q);
    }
    Ok(other_measured)
}

/// The row of the cells `c` read on `line`, its measured values in the
/// order of the header's `quantities` (the other given quantity first
/// where `other_measured`); `None` where it measures nothing, an error
/// where a cell every row needs is empty.
fn row_of(
    line: usize,
    c: Cells,
    names: &[String],
    quantities: usize,
    given: GivenKind,
    other_measured: bool,
) -> Result<Option<Row>, DataError> {
    let need = |v: Option<f64>, name: &str| {
        v.ok_or_else(|| DataError::Cell {
            line,
            column: column_of(names, name),
            name: name.to_string(),
            message: "empty: every row needs it".into(),
        })
    };
    let steering_ratio = need(c.steering_ratio, "steering_ratio")?;
    let (given_value, other_value, other_sigma) = match given {
        GivenKind::OuterSlip => (
            need(c.outer_slip, "outer_slip")?,
            c.drawbar_pull,
            c.sigma_drawbar_pull,
        ),
        GivenKind::DrawbarPull => (
            need(c.drawbar_pull, "drawbar_pull_n")?,
            c.outer_slip,
            c.sigma_outer_slip,
        ),
    };
    let input = |condition: Condition, v: f64| {
        let name = condition.column();
        condition.check(v).map_err(|message| DataError::Cell {
            line,
            column: column_of(names, name),
            name: name.to_string(),
            message,
        })
    };
    input(Condition::SteeringRatio, steering_ratio)?;
    input(Condition::Given(given), given_value)?;
    if let Some(alpha) = c.traction_angle_deg {
        input(Condition::TractionAngle, alpha)?;
    }
    let mut values: Vec<Option<Measured>> = Vec::with_capacity(quantities);
    if other_measured {
        values.push(other_value.map(|value| Measured {
            value,
            sigma: other_sigma,
        }));
    }
    for (v, s) in c.values.iter().zip(&c.sigmas) {
        values.push(v.map(|value| Measured { value, sigma: *s }));
    }
    if values.iter().all(Option::is_none) {
        return Ok(None);
    }
    Ok(Some(Row {
        line,
        steering_ratio,
        given: given_value,
        traction_angle_deg: c.traction_angle_deg,
        values,
    }))
}

/// The 1-based column of the header's `name` (1 where it has none).
fn column_of(names: &[String], name: &str) -> usize {
    names
        .iter()
        .position(|n| n.trim() == name)
        .map_or(1, |i| i + 1)
}

/// An input of a row (its operating conditions), checked as it is read
/// against the bound the preset validator puts on the same input
/// ([`crate::limits`], in the validator's words).
#[derive(Debug, Clone, Copy)]
enum Condition {
    /// `operation.steering_ratio`: `K` in [1, 20].
    SteeringRatio,
    /// The given quantity: `operation.mode.OuterSlip` (`i_o` in (−1, 1))
    /// or `operation.mode.DrawbarPull` (`|T4| ≤ 10·W`; see
    /// [`Condition::check`]).
    Given(GivenKind),
    /// `operation.traction_angle_deg`: `|α| < 90°`.
    TractionAngle,
}

impl Condition {
    /// Its CSV column.
    fn column(self) -> &'static str {
        match self {
            Condition::SteeringRatio => "steering_ratio",
            Condition::Given(kind) => kind.column(),
            Condition::TractionAngle => "traction_angle_deg",
        }
    }

    /// The unit of its row of the input table, as a range message shows it.
    fn unit(self) -> &'static str {
        let path = match self {
            Condition::SteeringRatio => "operation.steering_ratio",
            Condition::Given(GivenKind::OuterSlip) => "operation.mode.OuterSlip",
            Condition::Given(GivenKind::DrawbarPull) => "operation.mode.DrawbarPull",
            Condition::TractionAngle => "operation.traction_angle_deg",
        };
        inputs::find(path).map_or("", |(input, _)| input.shown_unit())
    }

    /// `Ok` where `v` (finite: [`number`] read it) is allowed, else what is
    /// wrong: the value with its unit and the allowed range.
    ///
    /// The drawbar pull's bound is `|T4| ≤ 10·W`, and the reader knows no
    /// vehicle: here it is held to 10 × the largest weight the table
    /// allows ([`limits::WEIGHT`]), which no case can exceed; the
    /// vehicle's own bound is checked where the rows meet a case
    /// ([`Measurements::check_conditions`]), naming the row's line too.
    fn check(self, v: f64) -> Result<(), String> {
        let (ok, allowed) = match self {
            Condition::SteeringRatio => {
                let range = limits::STEERING_RATIO;
                let rule = range.rule(self.unit());
                (range.contains(v), format!("steering ratio K {rule}"))
            }
            Condition::Given(GivenKind::OuterSlip) => {
                (v.abs() < limits::OUTER_SLIP_ABS, preset::outer_slip_rule())
            }
            Condition::Given(GivenKind::DrawbarPull) => {
                let w = limits::WEIGHT.hi;
                let limit = limits::DRAWBAR_PULL_PER_WEIGHT * w;
                let rule = preset::drawbar_pull_rule(limit);
                let allowed = format!("{rule} at the largest weight allowed, W = {w} N");
                (v.abs() <= limit, allowed)
            }
            Condition::TractionAngle => {
                let rule = preset::traction_angle_rule();
                let ok = v.abs() < limits::TRACTION_ANGLE_ABS_DEG;
                (ok, format!("traction angle {rule}"))
            }
        };
        if ok {
            return Ok(());
        }
        Err(format!("{} is out of range: {allowed}", self.with_unit(v)))
    }

    /// `v` with its unit, as the messages show it (`95°`, `2e8 N`, `1.5`).
    fn with_unit(self, v: f64) -> String {
        let v = preset::show_value(v);
        match self.unit() {
            "" => v,
            "°" => format!("{v}°"),
            u => format!("{v} {u}"),
        }
    }
}

impl Measurements {
    /// Every row's conditions checked with the case `base` (a raw preset:
    /// its vehicle and its operating point but for the row's inputs), by
    /// the preset validator: what reading could not check, the drawbar
    /// pull's `|T4| ≤ 10·W` at the case's weight. The error names the
    /// row's line and the given quantity's column. Call it before solving
    /// the rows with `base` (a fit, a comparison).
    pub fn check_conditions(&self, base: &RawPreset) -> Result<(), DataError> {
        for row in &self.rows {
            let raw = row_raw(base, self.given, row);
            if let Err(e) = raw.operation.validate(raw.vehicle.weight_n) {
                let given = Condition::Given(self.given);
                let message = match e {
                    PresetError::Invalid { value, allowed, .. } => format!(
                        "{} is out of range for this vehicle: {allowed}",
                        given.with_unit(value)
                    ),
                    other => other.to_string(),
                };
                return Err(DataError::Row {
                    line: row.line,
                    name: self.given.column().to_string(),
                    message,
                });
            }
        }
        Ok(())
    }
}

/// A row's conditions: its steering ratio, the given quantity at its value,
/// and its traction angle in degrees if the file gives one (else the
/// case's). [`row_params`] and [`row_raw`] apply them.
fn conditions(given: GivenKind, row: &Row) -> (f64, Mode, Option<f64>) {
    (
        row.steering_ratio,
        given.mode(row.given),
        row.traction_angle_deg,
    )
}

/// `params` at one row's conditions.
pub fn row_params(params: &Params, given: GivenKind, row: &Row) -> Params {
    let (k, mode, alpha_deg) = conditions(given, row);
    let mut p = params.clone();
    p.operation.steering_ratio = k;
    p.operation.mode = mode;
    if let Some(a) = alpha_deg {
        p.operation.traction_angle_rad = a.to_radians();
    }
    p
}

/// The raw preset `raw` at one row's conditions (what the sensitivities
/// of that row take).
pub fn row_raw(raw: &RawPreset, given: GivenKind, row: &Row) -> RawPreset {
    let (k, mode, alpha_deg) = conditions(given, row);
    let mut r = raw.clone();
    r.operation.steering_ratio = k;
    r.operation.mode = mode;
    if let Some(a) = alpha_deg {
        r.operation.traction_angle_deg = a;
    }
    r
}
