//! Measured data (`trackturn::measured`): reading a measurement CSV (a
//! sweep CSV of the CLI included), errors that name the line and column,
//! and the model's agreement with the data.

use trackturn::measured::{self, DataError, GivenKind};
use trackturn::preset;

fn bulldozer() -> trackturn::Params {
    preset::load_builtin("model_bulldozer").unwrap().params
}

#[test]
fn a_minimal_file_reads_with_sigmas() {
    let text = "steering_ratio,outer_slip,turning_radius_cm,sigma_turning_radius_cm,inner_slip\n\
                1.6,0.2,65.0,1.5,0.1\n\
                # a comment\n\
                \n\
                2.2,0.3,,,0.13\n";
    let m = measured::parse_csv(text).unwrap();
    assert_eq!(m.given, GivenKind::OuterSlip);
    let cols: Vec<_> = m
        .quantities
        .iter()
        .map(|q| q.csv_column().unwrap())
        .collect();
    assert_eq!(cols, ["turning_radius_cm", "inner_slip"]);
    assert_eq!(m.rows.len(), 2);
    assert_eq!(m.rows[0].line, 2);
    assert_eq!(m.rows[1].line, 5);
    let r = m.rows[0].values[0].unwrap();
    assert_eq!((r.value, r.sigma), (65.0, Some(1.5)));
    assert_eq!(m.rows[1].values[0], None, "an empty cell is not measured");
    assert_eq!(m.rows[1].values[1].unwrap().value, 0.13);
    assert_eq!(m.rows[1].steering_ratio, 2.2);
    assert_eq!(m.rows[1].given, 0.3);
}

/// Bad files: the message names the line, the column and what is wrong.
#[test]
fn bad_files_name_the_line_and_column() {
    let cases: &[(&str, &str)] = &[
        (
            "steering_ratio,outer_slip,turning_radius_cm\n1.6,0.2,abc\n",
            "line 2, column 3 (turning_radius_cm): `abc` is not a number",
        ),
        (
            "steering_ratio,outer_slip,radius\n1.6,0.2,60\n",
            "line 1, column 3: `radius` is not a column",
        ),
        (
            "outer_slip,turning_radius_cm\n0.2,60\n",
            "no `steering_ratio` column",
        ),
        (
            "steering_ratio,turning_radius_cm\n1.6,60\n",
            "no given quantity",
        ),
        (
            "steering_ratio,outer_slip,turning_radius_cm\n1.6,0.2\n",
            "line 2, column 3",
        ),
        (
            "steering_ratio,outer_slip,turning_radius_cm\n1.6,,60\n",
            "line 2, column 2 (outer_slip): empty",
        ),
        (
            "steering_ratio,outer_slip,turning_radius_cm,sigma_turning_radius_cm\n1.6,0.2,60,0\n",
            "line 2, column 4 (sigma_turning_radius_cm): σ = 0 must be positive",
        ),
        (
            "steering_ratio,outer_slip,sigma_turning_radius_cm\n1.6,0.2,1\n",
            "line 1, column 3: `sigma_turning_radius_cm` has no column",
        ),
        ("steering_ratio,outer_slip,outer_slip\n", "appears twice"),
        ("", "empty"),
        (
            "steering_ratio,outer_slip,turning_radius_cm\n",
            "no data rows",
        ),
    ];
    for (text, want) in cases {
        let e: DataError = measured::parse_csv(text).unwrap_err();
        assert!(e.to_string().contains(want), "{text:?}: {e}");
    }
}

/// A sweep CSV of the CLI is itself valid input: the solver columns are
/// read past, outer slip is given (it equals `given`), and the model
/// compared with its own sweep agrees exactly (RMSD 0, R² 1).
#[test]
fn a_sweep_csv_reads_back_and_matches_the_model() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_trackturn"))
        .args([
            "sweep",
            "--steering-ratio",
            "1.6,2.2",
            "--outer-slip",
            "0.1:0.5:0.1",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let m = measured::parse_csv(&text).unwrap();
    assert_eq!(m.given, GivenKind::OuterSlip);
    assert!(m.rows.len() >= 9, "{} rows", m.rows.len());
    let names: Vec<_> = m
        .quantities
        .iter()
        .map(|q| q.csv_column().unwrap())
        .collect();
    assert_eq!(
        names[0], "drawbar_pull_n",
        "the other of slip / pull is measured"
    );
    assert!(names.contains(&"turning_radius_cm".to_string()));
    assert!(names.contains(&"inner_sinkage_rear_cm".to_string()));
    let c = measured::compare(&bulldozer(), &m);
    assert!(c.failed_lines.is_empty());
    for (q, a) in m.quantities.iter().zip(&c.agreement) {
        assert_eq!(a.n, m.rows.len(), "{}", q.json_path());
        let scale = m
            .rows
            .iter()
            .map(|r| {
                r.values[m.quantities.iter().position(|x| x == q).unwrap()]
                    .unwrap()
                    .value
                    .abs()
            })
            .fold(0.0, f64::max);
        assert!(
            a.rmsd <= 1e-8 * scale.max(1.0),
            "{}: rmsd {}",
            q.json_path(),
            a.rmsd
        );
        if let Some(r2) = a.r2 {
            assert!(r2 > 1.0 - 1e-9, "{}: R² {r2}", q.json_path());
        }
    }
}

/// A pull sweep: the drawbar pull is given, the outer slip measured.
#[test]
fn a_pull_sweep_gives_the_drawbar_pull() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_trackturn"))
        .args(["sweep", "--drawbar-pull", "20:100:40"])
        .output()
        .unwrap();
    let m = measured::parse_csv(&String::from_utf8(out.stdout).unwrap()).unwrap();
    assert_eq!(m.given, GivenKind::DrawbarPull);
    assert_eq!(m.quantities[0].csv_column().unwrap(), "outer_slip");
    assert_eq!(m.rows[0].given, 20.0);
}

/// The statistics, worked by hand: model 1, 2, 3 against measured 1, 2, 4:
/// RMSD = √(1/3) = 0.5774, R² = 1 − 1/(14/3 − ... ) = 1 − 1/4.6667 = 0.7857,
/// mean relative error = (0 + 0 + 0.25)/3 = 0.0833.
#[test]
fn agreement_statistics_are_as_defined() {
    let a = measured::agreement(&[(1.0, 1.0), (2.0, 2.0), (3.0, 4.0)]);
    assert_eq!(a.n, 3);
    assert!((a.rmsd - (1.0f64 / 3.0).sqrt()).abs() < 1e-12);
    // mean 7/3; SS_tot = (16 + 1 + 25)/9 = 42/9 = 4.6667.
    assert!((a.r2.unwrap() - (1.0 - 1.0 / (42.0 / 9.0))).abs() < 1e-12);
    assert!((a.mean_relative_error.unwrap() - 0.25 / 3.0).abs() < 1e-12);
    let one = measured::agreement(&[(1.0, 2.0)]);
    assert_eq!(one.r2, None, "no R² from one entry");
    let zero = measured::agreement(&[(1.0, 0.0), (2.0, 0.0)]);
    assert_eq!(zero.mean_relative_error, None, "no relative error of zeros");
    assert_eq!(zero.r2, None, "no spread");
}

/// Data off the model by a known amount give that RMSD; a row the model
/// cannot solve is reported by its line and left out of the statistics.
#[test]
fn data_off_the_model_give_their_deviation() {
    let p = bulldozer();
    let mut text = String::from("steering_ratio,outer_slip,turning_radius_cm\n");
    let mut truth = vec![];
    for io in [0.1, 0.2, 0.3] {
        let mut q = p.clone();
        q.operation.mode = trackturn::Mode::OuterSlip(io);
        let r = trackturn::solve(&q).point.unwrap().turning_radius_cm;
        truth.push(r);
        text += &format!("1.6,{io},{}\n", r + 2.0);
    }
    text += "20,-0.9,50\n"; // no steady turn there
    let m = measured::parse_csv(&text).unwrap();
    let c = measured::compare(&p, &m);
    assert_eq!(c.failed_lines, [5]);
    assert_eq!(c.agreement[0].n, 3);
    assert!(
        (c.agreement[0].rmsd - 2.0).abs() < 1e-9,
        "{}",
        c.agreement[0].rmsd
    );
}

/// The error of reading `text`, which must be a bad cell: its line, column
/// and message.
fn bad_cell(text: &str) -> (usize, usize, String, String) {
    match measured::parse_csv(text) {
        Err(DataError::Cell {
            line,
            column,
            name,
            message,
        }) => (line, column, name, message),
        other => panic!("{text:?}: not a bad cell: {other:?}"),
    }
}

/// A file of three rows, the third `row` (line 4 of the file), under a
/// header with the steering ratio in column 1.
fn with_row(header: &str, row: &str) -> String {
    let good = header
        .split(',')
        .map(|c| match c {
            "steering_ratio" => "1.6",
            "outer_slip" => "0.2",
            "drawbar_pull_n" => "50",
            "traction_angle_deg" => "0",
            _ => "60",
        })
        .collect::<Vec<_>>()
        .join(",");
    format!("{header}\n{good}\n{good}\n{row}\n")
}

const SLIP: &str = "steering_ratio,outer_slip,turning_radius_cm";

/// A steering ratio of 1e308 is refused at reading (not later, by the fit,
/// as no steady turn): line and column, the value and the range [1, 20].
#[test]
fn a_huge_steering_ratio_is_refused_at_reading() {
    let (line, column, name, message) = bad_cell(&with_row(SLIP, "1e308,0.2,60"));
    assert_eq!((line, column, name.as_str()), (4, 1, "steering_ratio"));
    assert!(message.contains("1e308"), "{message}");
    assert!(message.contains("[1, 20]"), "{message}");
}

/// A negative steering ratio is refused at reading.
#[test]
fn a_negative_steering_ratio_is_refused_at_reading() {
    let (line, column, _, message) = bad_cell(&with_row(SLIP, "-5,0.2,60"));
    assert_eq!((line, column), (4, 1));
    assert!(message.contains("-5 is out of range"), "{message}");
    assert!(message.contains("[1, 20]"), "{message}");
}

/// A steering ratio below 1 (the inner track faster) is refused.
#[test]
fn a_steering_ratio_below_one_is_refused_at_reading() {
    let (line, column, _, message) = bad_cell(&with_row(SLIP, "0.5,0.2,60"));
    assert_eq!((line, column), (4, 1));
    assert!(message.contains("0.5 is out of range"), "{message}");
    assert!(message.contains("[1, 20]"), "{message}");
}

/// Text that is no number stays "not a number", also in the steering
/// ratio's column.
#[test]
fn a_steering_ratio_that_is_no_number_is_not_a_number() {
    for cell in ["NaN", "inf", "abc"] {
        let (line, column, _, message) = bad_cell(&with_row(SLIP, &format!("{cell},0.2,60")));
        assert_eq!((line, column), (4, 1), "{cell}");
        assert_eq!(message, format!("`{cell}` is not a number"));
    }
}

/// An outer slip of 1 or more is refused at reading: the range is open.
#[test]
fn an_outer_slip_of_one_or_more_is_refused_at_reading() {
    for cell in ["1", "1.5"] {
        let (line, column, name, message) = bad_cell(&with_row(SLIP, &format!("1.6,{cell},60")));
        assert_eq!((line, column, name.as_str()), (4, 2, "outer_slip"));
        assert!(
            message.contains(&format!("{cell} is out of range")),
            "{message}"
        );
        assert!(message.contains("(−1, 1)"), "{message}");
    }
}

/// An outer slip of −1 or less is refused at reading.
#[test]
fn an_outer_slip_of_minus_one_or_less_is_refused_at_reading() {
    for cell in ["-1", "-3"] {
        let (line, column, _, message) = bad_cell(&with_row(SLIP, &format!("1.6,{cell},60")));
        assert_eq!((line, column), (4, 2));
        assert!(
            message.contains(&format!("{cell} is out of range")),
            "{message}"
        );
        assert!(message.contains("(−1, 1)"), "{message}");
    }
}

/// A drawbar pull beyond 10·W of the heaviest vehicle the table allows
/// is refused at reading, with its unit; a column given in the other
/// column's place (a measured outer slip) is not held to the slip's range.
#[test]
fn a_drawbar_pull_beyond_any_vehicle_is_refused_at_reading() {
    let header = "steering_ratio,drawbar_pull_n,turning_radius_cm";
    let w = trackturn::limits::WEIGHT.hi;
    let over = 10.0 * w * 1.5;
    for cell in [over, -over] {
        let row = format!("1.6,{cell},60");
        let (line, column, name, message) = bad_cell(&with_row(header, &row));
        assert_eq!((line, column, name.as_str()), (4, 2, "drawbar_pull_n"));
        assert!(
            message.contains(&format!("{cell} N is out of range")),
            "{message}"
        );
        assert!(
            message.contains(&format!("|T4| ≤ 10·W = {} N", 10.0 * w)),
            "{message}"
        );
    }
}

/// A traction angle of 90° or more either way is refused at reading.
#[test]
fn a_traction_angle_of_ninety_degrees_is_refused_at_reading() {
    let header = "steering_ratio,outer_slip,traction_angle_deg,turning_radius_cm";
    for cell in ["90", "-120"] {
        let row = format!("1.6,0.2,{cell},60");
        let (line, column, name, message) = bad_cell(&with_row(header, &row));
        assert_eq!((line, column, name.as_str()), (4, 3, "traction_angle_deg"));
        assert!(
            message.contains(&format!("{cell}° is out of range")),
            "{message}"
        );
        assert!(message.contains("|α| < 90°"), "{message}");
    }
}

/// A row that measures nothing is still read for its inputs: a bad one is
/// refused, not dropped.
#[test]
fn a_row_measuring_nothing_is_still_checked() {
    let (line, column, _, _) = bad_cell(&with_row(SLIP, "25,0.2,"));
    assert_eq!((line, column), (4, 1));
}

/// Values at the edges inside the ranges read: K = 1 and 20, the slip
/// next to ±1, |α| just under 90°, and the drawbar pull at 10 × the
/// largest weight (given, as a sweep's `given` column says, in a file
/// that also measures the outer slip: an output there, not held to the
/// slip's range).
#[test]
fn edge_values_inside_the_ranges_read() {
    let text = "steering_ratio,outer_slip,traction_angle_deg,turning_radius_cm\n\
                1,0.999999,89.999,60\n\
                20,-0.999999,-89.999,60\n\
                1.0,0,0,60\n";
    let m = measured::parse_csv(text).unwrap();
    assert_eq!(m.rows.len(), 3);
    assert_eq!(m.rows[0].steering_ratio, 1.0);
    assert_eq!(m.rows[1].steering_ratio, 20.0);
    assert_eq!(m.rows[1].given, -0.999999);
    assert_eq!(m.rows[1].traction_angle_deg, Some(-89.999));
    let top = 10.0 * trackturn::limits::WEIGHT.hi;
    let text = format!(
        "given,steering_ratio,drawbar_pull_n,outer_slip\n{top},1.6,{top},5\n{},1.6,{},-5\n",
        -top, -top
    );
    let m = measured::parse_csv(&text).unwrap();
    assert_eq!(m.given, GivenKind::DrawbarPull);
    assert_eq!(m.rows[0].given, top);
    assert_eq!(m.rows[1].given, -top);
    assert_eq!(m.rows[0].values[0].unwrap().value, 5.0);
}

/// A drawbar pull that reads but is over this vehicle's 10·W is named by
/// its line when the rows meet the case (`check_conditions`, which the
/// fit's CLI and the app's fit call first); within it, the rows pass.
#[test]
fn a_drawbar_pull_over_the_vehicles_bound_names_its_line() {
    let raw = preset::load_builtin_raw("model_bulldozer").unwrap();
    let limit = 10.0 * raw.vehicle.weight_n;
    let header = "steering_ratio,drawbar_pull_n,turning_radius_cm";
    let m = measured::parse_csv(&with_row(header, &format!("1.6,{limit},60"))).unwrap();
    assert_eq!(m.check_conditions(&raw), Ok(()));
    let over = limit + 1.0;
    let m = measured::parse_csv(&with_row(header, &format!("1.6,{over},60"))).unwrap();
    let e = m.check_conditions(&raw).unwrap_err();
    assert!(
        matches!(&e, DataError::Row { line: 4, name, .. } if name == "drawbar_pull_n"),
        "{e:?}"
    );
    let text = e.to_string();
    assert!(text.starts_with("line 4 (drawbar_pull_n): "), "{text}");
    assert!(
        text.contains(&format!("{over} N is out of range")),
        "{text}"
    );
    assert!(text.contains(&format!("10·W = {limit} N")), "{text}");
}
