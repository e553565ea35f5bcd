//! Reading a lab's test files: one row a reading, `#` comments, blank
//! lines skipped, an optional `test` column naming the reading's test, and
//! every quantity's unit in its column's name ([`super::units`]). A bad file
//! is an error naming the line and the column ([`DataError`]), never a
//! partial read.
//!
//! - Plates (a bevameter): `plate_width_<len>` (a rectangular plate's
//!   smaller side, Bekker's b) or `plate_diameter_<len>` (a circular plate;
//!   b is its radius); `sinkage_<len>`; and `pressure_<p>`, or `load_<f>`
//!   with the plate's area from `plate_area_<a>`, else from its size (a
//!   circular plate's; a rectangular one's with `plate_length_<len>`).
//! - Shear (a shear box or ring): `normal_stress_<p>`,
//!   `shear_displacement_<len>`, `shear_stress_<p>`.

use super::units::{self, Dimension};
use crate::measured::{DataError, data_lines, number, row_width, split_line};

/// A plate's shape.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlateShape {
    Rectangular,
    Circular,
}

/// One reading of a plate test.
#[derive(Debug, Clone, PartialEq)]
pub struct PlateReading {
    /// Its line in the file (1-based; the header is the first non-comment
    /// line).
    pub line: usize,
    pub test: Option<String>,
    pub shape: PlateShape,
    /// Bekker's b: a rectangular plate's smaller side, a circular plate's
    /// radius, cm.
    pub b_cm: f64,
    pub sinkage_cm: f64,
    pub pressure_kpa: f64,
}

/// One reading of a shear test.
#[derive(Debug, Clone, PartialEq)]
pub struct ShearReading {
    pub line: usize,
    pub test: Option<String>,
    pub normal_stress_kpa: f64,
    pub shear_displacement_cm: f64,
    pub shear_stress_kpa: f64,
}

/// A column a test file may have: its base name and what it measures
/// (`None`: the `test` label).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Spec {
    base: &'static str,
    dimension: Option<Dimension>,
}

const fn spec(base: &'static str, dimension: Dimension) -> Spec {
    Spec {
        base,
        dimension: Some(dimension),
    }
}

const TEST: Spec = Spec {
    base: "test",
    dimension: None,
};

const PLATE_COLUMNS: &[Spec] = &[
    spec("plate_width", Dimension::Length),
    spec("plate_diameter", Dimension::Length),
    spec("plate_length", Dimension::Length),
    spec("plate_area", Dimension::Area),
    spec("sinkage", Dimension::Length),
    spec("pressure", Dimension::Pressure),
    spec("load", Dimension::Force),
    TEST,
];

const SHEAR_COLUMNS: &[Spec] = &[
    spec("normal_stress", Dimension::Pressure),
    spec("shear_displacement", Dimension::Length),
    spec("shear_stress", Dimension::Pressure),
    TEST,
];

/// A header read against its columns: for each known base, its column
/// (0-based) and factor to the kept unit.
struct Header {
    names: Vec<String>,
    found: Vec<(Spec, usize, f64)>,
}

impl Header {
    fn column(&self, base: &str) -> Option<(usize, f64)> {
        self.found
            .iter()
            .find(|(s, ..)| s.base == base)
            .map(|&(_, c, f)| (c, f))
    }
}

fn header_error(column: usize, message: String) -> DataError {
    DataError::Header { column, message }
}

/// The column `name` (the `i`-th, 0-based) as one of `specs`, with its
/// factor; an error for an unknown name or a missing or unknown unit.
fn column_of(specs: &[Spec], name: &str, i: usize, kind: &str) -> Result<(Spec, f64), DataError> {
    for s in specs {
        let Some(d) = s.dimension else {
            if name == s.base {
                return Ok((*s, 1.0));
            }
            continue;
        };
        if name == s.base || name.starts_with(&format!("{}_", s.base)) {
            return units::factor_of(name, s.base, d)
                .map(|f| (*s, f))
                .ok_or_else(|| {
                    header_error(
                        i + 1,
                        format!(
                            "`{name}`: the unit of {} must be in the column's name, one of {} (as in {}{})",
                            s.base,
                            units::suffix_list(d),
                            s.base,
                            d.suffixes()[0].0
                        ),
                    )
                });
        }
    }
    let known: Vec<String> = specs
        .iter()
        .map(|s| match s.dimension {
            Some(_) => format!("{}_<unit>", s.base),
            None => s.base.to_string(),
        })
        .collect();
    Err(header_error(
        i + 1,
        format!(
            "`{name}` is not a column of a {kind} test ({})",
            known.join(", ")
        ),
    ))
}

/// The header line of a `kind` test against `specs`.
fn header(cells: &[String], specs: &[Spec], kind: &str) -> Result<Header, DataError> {
    let names: Vec<String> = cells.iter().map(|c| c.trim().to_lowercase()).collect();
    let mut found: Vec<(Spec, usize, f64)> = Vec::new();
    for (i, name) in names.iter().enumerate() {
        let (s, f) = column_of(specs, name, i, kind)?;
        if let Some(&(_, first, _)) = found.iter().find(|(t, ..)| t.base == s.base) {
            return Err(header_error(
                i + 1,
                format!(
                    "{} is given twice (columns {} and {})",
                    s.base,
                    first + 1,
                    i + 1
                ),
            ));
        }
        found.push((s, i, f));
    }
    Ok(Header { names, found })
}

/// The cells of one data line, as many as the header has.
fn row_cells(h: &Header, line: usize, l: &str) -> Result<Vec<String>, DataError> {
    let cells = split_line(l);
    row_width(line, cells.len(), h.names.len())?;
    Ok(cells)
}

/// A reading's value of column `base` in the kept unit, required and at
/// least `min` (`strict`: above it).
fn value(
    h: &Header,
    cells: &[String],
    line: usize,
    base: &str,
    (min, strict): (f64, bool),
) -> Result<f64, DataError> {
    let Some((c, factor)) = h.column(base) else {
        return Err(DataError::File(format!("no {base} column")));
    };
    let name = h.names[c].as_str();
    let cell_error = |message: String| DataError::Cell {
        line,
        column: c + 1,
        name: name.to_string(),
        message,
    };
    let v = number(&cells[c], line, c + 1, name)?
        .ok_or_else(|| cell_error("empty: every reading needs it".into()))?;
    let below = if strict { v <= min } else { v < min };
    if below {
        let bound = if strict { "above" } else { "at least" };
        return Err(cell_error(format!("{v} must be {bound} {min}")));
    }
    Ok(v * factor)
}

/// A reading's `test` label, if the file has the column and the cell is
/// not empty.
fn test_of(h: &Header, cells: &[String]) -> Option<String> {
    let (c, _) = h.column("test")?;
    let t = cells[c].trim();
    (!t.is_empty()).then(|| t.to_string())
}

/// Data lines with their 1-based numbers.
type Lines<'t> = Vec<(usize, &'t str)>;

/// The header and data lines of a `kind` test file.
fn parse<'t>(text: &'t str, specs: &[Spec], kind: &str) -> Result<(Header, Lines<'t>), DataError> {
    let mut ls = data_lines(text);
    let (_, head) = ls
        .next()
        .ok_or_else(|| DataError::File("the file is empty".into()))?;
    let h = header(&split_line(head), specs, kind)?;
    let rows: Lines<'t> = ls.collect();
    if rows.is_empty() {
        return Err(DataError::File("no readings under the header".into()));
    }
    Ok((h, rows))
}

/// Positive, non-negative: the bounds of [`value`].
const POSITIVE: (f64, bool) = (0.0, true);
const NON_NEGATIVE: (f64, bool) = (0.0, false);

/// Read a plate-sinkage test file (module doc).
pub fn read_plates(text: &str) -> Result<Vec<PlateReading>, DataError> {
    let (h, rows) = parse(text, PLATE_COLUMNS, "plate")?;
    let size = plate_size(&h)?;
    let force = force_columns(&h, size)?;
    let mut out = Vec::with_capacity(rows.len());
    for (line, l) in rows {
        let cells = row_cells(&h, line, l)?;
        let side = value(&h, &cells, line, size.base(), POSITIVE)?;
        let b_cm = match size {
            PlateShape::Rectangular => side,
            PlateShape::Circular => side / 2.0,
        };
        let sinkage_cm = value(&h, &cells, line, "sinkage", NON_NEGATIVE)?;
        let pressure_kpa = match force {
            Force::Pressure => value(&h, &cells, line, "pressure", NON_NEGATIVE)?,
            Force::Load(area) => {
                let load_n = value(&h, &cells, line, "load", NON_NEGATIVE)?;
                let area_cm2 = match area {
                    Area::Column => value(&h, &cells, line, "plate_area", POSITIVE)?,
                    Area::Circle => std::f64::consts::PI * b_cm * b_cm,
                    Area::Rectangle => side * plate_length(&h, &cells, line, side)?,
                };
                // 1 N/cm² = 10 kPa.
                10.0 * load_n / area_cm2
            }
        };
        out.push(PlateReading {
            line,
            test: test_of(&h, &cells),
            shape: size,
            b_cm,
            sinkage_cm,
            pressure_kpa,
        });
    }
    Ok(out)
}

impl PlateShape {
    /// The base name of the column giving this shape's size.
    fn base(self) -> &'static str {
        match self {
            PlateShape::Rectangular => "plate_width",
            PlateShape::Circular => "plate_diameter",
        }
    }
}

/// The plate's shape, from which size column the header has (one of them).
fn plate_size(h: &Header) -> Result<PlateShape, DataError> {
    match (h.column("plate_width"), h.column("plate_diameter")) {
        (Some(_), None) => Ok(PlateShape::Rectangular),
        (None, Some(_)) => Ok(PlateShape::Circular),
        (Some(_), Some((c, _))) => Err(header_error(
            c + 1,
            "a file gives plate_width or plate_diameter, not both (one plate shape a file)".into(),
        )),
        (None, None) => Err(header_error(
            1,
            "no plate size: a plate_width_<unit> (rectangular plate, its smaller side) or plate_diameter_<unit> (circular plate) column".into(),
        )),
    }
}

/// How a reading's pressure is had.
#[derive(Debug, Clone, Copy)]
enum Force {
    Pressure,
    Load(Area),
}

/// Where a load's area comes from.
#[derive(Debug, Clone, Copy)]
enum Area {
    Column,
    Circle,
    Rectangle,
}

/// The pressure or load columns of the header (one of them), and a load's
/// area.
fn force_columns(h: &Header, shape: PlateShape) -> Result<Force, DataError> {
    if h.column("sinkage").is_none() {
        return Err(header_error(1, "no sinkage_<unit> column".into()));
    }
    match (h.column("pressure"), h.column("load")) {
        (Some(_), None) => Ok(Force::Pressure),
        (Some(_), Some((c, _))) => Err(header_error(
            c + 1,
            "give the pressure or the load, not both".into(),
        )),
        (None, None) => Err(header_error(
            1,
            "no pressure_<unit> or load_<unit> column".into(),
        )),
        (None, Some((c, _))) => match (h.column("plate_area"), shape, h.column("plate_length")) {
            (Some(_), ..) => Ok(Force::Load(Area::Column)),
            (None, PlateShape::Circular, _) => Ok(Force::Load(Area::Circle)),
            (None, PlateShape::Rectangular, Some(_)) => Ok(Force::Load(Area::Rectangle)),
            (None, PlateShape::Rectangular, None) => Err(header_error(
                c + 1,
                "a load on a rectangular plate needs its area: a plate_area_<unit> or a plate_length_<unit> column".into(),
            )),
        },
    }
}

/// A rectangular plate's length on a reading, at least its width `side`
/// (the width is the smaller side, Bekker's b).
fn plate_length(h: &Header, cells: &[String], line: usize, side: f64) -> Result<f64, DataError> {
    let length = value(h, cells, line, "plate_length", POSITIVE)?;
    if length < side {
        let (c, _) = h.column("plate_length").unwrap_or((0, 1.0));
        return Err(DataError::Cell {
            line,
            column: c + 1,
            name: h.names[c].clone(),
            message: format!(
                "the length ({length} cm) is shorter than the width ({side} cm): plate_width is the smaller side (Bekker's b)"
            ),
        });
    }
    Ok(length)
}

/// Read a shear test file (module doc).
pub fn read_shear(text: &str) -> Result<Vec<ShearReading>, DataError> {
    let (h, rows) = parse(text, SHEAR_COLUMNS, "shear")?;
    for base in ["normal_stress", "shear_displacement", "shear_stress"] {
        if h.column(base).is_none() {
            return Err(header_error(1, format!("no {base}_<unit> column")));
        }
    }
    let mut out = Vec::with_capacity(rows.len());
    for (line, l) in rows {
        let cells = row_cells(&h, line, l)?;
        out.push(ShearReading {
            line,
            test: test_of(&h, &cells),
            normal_stress_kpa: value(&h, &cells, line, "normal_stress", NON_NEGATIVE)?,
            shear_displacement_cm: value(&h, &cells, line, "shear_displacement", NON_NEGATIVE)?,
            shear_stress_kpa: value(&h, &cells, line, "shear_stress", NON_NEGATIVE)?,
        });
    }
    Ok(out)
}
