//! Reading a lab's plate-sinkage and shear test files (issue 23, item 1):
//! units in the column names, the plate's b and pressure from its size and
//! load, and an error naming the line and the column for each bad input.

use trackturn::measured::DataError;
use trackturn::soil_tests::{PlateShape, read_plates, read_shear};

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * b.abs().max(1e-12)
}

#[test]
fn a_plate_file_in_mm_and_kpa_reads_in_cm_and_kpa() {
    let text = "# two plates, 5 and 10 cm wide\n\
                test,plate_width_mm,sinkage_mm,pressure_kpa\n\
                small,50,12.5,30\n\
                \n\
                large,100,20,41.5\n";
    let r = read_plates(text).unwrap();
    assert_eq!(r.len(), 2);
    assert_eq!(r[0].line, 3);
    assert_eq!(r[1].line, 5);
    assert_eq!(r[0].test.as_deref(), Some("small"));
    assert_eq!(r[0].shape, PlateShape::Rectangular);
    assert!(
        close(r[0].b_cm, 5.0) && close(r[0].sinkage_cm, 1.25) && close(r[0].pressure_kpa, 30.0)
    );
    assert!(close(r[1].b_cm, 10.0) && close(r[1].sinkage_cm, 2.0));
}

/// A circular plate's b is its radius, and a load on it a pressure over
/// its area: 100 N on a 10 cm plate is 100/(π·25) N/cm² = 12.732 kPa.
#[test]
fn a_load_on_a_circular_plate_is_a_pressure_on_its_area() {
    let r = read_plates("plate_diameter_cm,sinkage_in,load_n\n10,1,100\n").unwrap();
    assert_eq!(r[0].shape, PlateShape::Circular);
    assert!(close(r[0].b_cm, 5.0));
    assert!(close(r[0].sinkage_cm, 2.54));
    assert!(close(
        r[0].pressure_kpa,
        10.0 * 100.0 / (std::f64::consts::PI * 25.0)
    ));
}

/// A rectangular plate's area from its width and length, or a column;
/// US units: 1 lbf on 1 in² is 1 psi = 6.8947573 kPa.
#[test]
fn a_load_on_a_rectangular_plate_takes_its_area_from_its_sides_or_a_column() {
    let sides =
        read_plates("plate_width_in,plate_length_in,sinkage_mil,load_lbf\n1,2,500,2\n").unwrap();
    assert!(close(sides[0].b_cm, 2.54));
    assert!(close(sides[0].sinkage_cm, 1.27));
    assert!((sides[0].pressure_kpa - 6.894_757_3).abs() < 1e-6);
    let area =
        read_plates("plate_width_cm,plate_area_in2,sinkage_cm,load_kn\n5,10,1,0.1\n").unwrap();
    assert!(close(area[0].pressure_kpa, 10.0 * 100.0 / 64.516));
    let psf = read_plates("plate_width_cm,sinkage_cm,pressure_psf\n5,1,1000\n").unwrap();
    assert!((psf[0].pressure_kpa - 47.880_26).abs() < 1e-4);
}

#[test]
fn a_shear_file_reads_in_kpa_and_cm() {
    let text = "test,normal_stress_psi,shear_displacement_in,shear_stress_n_per_cm2\n\
                a,10,0.5,1.5\n";
    let r = read_shear(text).unwrap();
    assert_eq!(r[0].line, 2);
    assert_eq!(r[0].test.as_deref(), Some("a"));
    assert!((r[0].normal_stress_kpa - 68.947_573).abs() < 1e-5);
    assert!(close(r[0].shear_displacement_cm, 1.27));
    assert!(close(r[0].shear_stress_kpa, 15.0));
}

/// The header error's column and the words it must say.
fn header_err(e: DataError, column: usize, words: &str) {
    match e {
        DataError::Header { column: c, message } => {
            assert_eq!(c, column, "{message}");
            assert!(message.contains(words), "{message}");
        }
        other => panic!("{other:?}"),
    }
}

/// The cell error's line and column and the words it must say.
fn cell_err(e: DataError, line: usize, column: usize, words: &str) {
    match e {
        DataError::Cell {
            line: l,
            column: c,
            message,
            ..
        } => {
            assert_eq!((l, c), (line, column), "{message}");
            assert!(message.contains(words), "{message}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn bad_headers_name_the_column() {
    let e = |t: &str| read_plates(t).unwrap_err();
    header_err(
        e("plate_width_cm,depth_cm,pressure_kpa\n5,1,1\n"),
        2,
        "not a column of a plate test",
    );
    header_err(
        e("plate_width_cm,sinkage,pressure_kpa\n5,1,1\n"),
        2,
        "_mm, _cm, _m, _in, _mil",
    );
    header_err(
        e("plate_width_cm,sinkage_ft,pressure_kpa\n5,1,1\n"),
        2,
        "unit of sinkage",
    );
    header_err(
        e("plate_width_cm,plate_diameter_cm,sinkage_cm,pressure_kpa\n5,5,1,1\n"),
        2,
        "not both",
    );
    header_err(e("plate_width_cm,sinkage_cm\n5,1\n"), 1, "no pressure");
    header_err(
        e("plate_width_cm,sinkage_cm,load_n\n5,1,1\n"),
        3,
        "needs its area",
    );
    header_err(
        e("plate_width_cm,sinkage_cm,sinkage_mm,pressure_kpa\n5,1,1,1\n"),
        3,
        "given twice",
    );
    header_err(e("sinkage_cm,pressure_kpa\n1,1\n"), 1, "no plate size");
    header_err(
        read_shear("normal_stress_kpa,shear_stress_kpa\n1,1\n").unwrap_err(),
        1,
        "no shear_displacement",
    );
}

#[test]
fn bad_cells_name_the_line_and_the_column() {
    let e = |t: &str| read_plates(t).unwrap_err();
    cell_err(
        e("plate_width_cm,sinkage_cm,pressure_kpa\n5,1,1\n5,-1,2\n"),
        3,
        2,
        "at least 0",
    );
    cell_err(
        e("plate_width_cm,sinkage_cm,pressure_kpa\n0,1,1\n"),
        2,
        1,
        "above 0",
    );
    cell_err(
        e("plate_width_cm,sinkage_cm,pressure_kpa\n5,,1\n"),
        2,
        2,
        "empty",
    );
    cell_err(
        e("plate_width_cm,sinkage_cm,pressure_kpa\n5,x,1\n"),
        2,
        2,
        "not a number",
    );
    cell_err(
        e("plate_width_cm,sinkage_cm,pressure_kpa\n5,1\n"),
        2,
        3,
        "the header has 3",
    );
    cell_err(
        e("plate_width_cm,plate_length_cm,sinkage_cm,load_n\n5,4,1,10\n"),
        2,
        2,
        "smaller side",
    );
    cell_err(
        read_shear("normal_stress_kpa,shear_displacement_cm,shear_stress_kpa\n10,0.5,-2\n")
            .unwrap_err(),
        2,
        3,
        "at least 0",
    );
}

#[test]
fn an_empty_file_or_one_without_readings_is_refused() {
    assert!(matches!(
        read_plates("# nothing\n\n"),
        Err(DataError::File(_))
    ));
    assert!(matches!(
        read_plates("plate_width_cm,sinkage_cm,pressure_kpa\n# no readings\n"),
        Err(DataError::File(_))
    ));
}
