//! Value lists of the command line: comma lists of numbers and
//! `START:STOP:STEP` ranges (`sweep`'s `--steering-ratio`, `--outer-slip`,
//! `--drawbar-pull`).

use trackturn::units::KM_H_PER_CM_S;

/// A list of values from the command line (`1.6,2.2` or `0:1:0.1`, or both).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Values(pub(crate) Vec<f64>);

/// Most values one option may expand to (a typo like `0:1:1e-9` should be
/// an error, not an allocation failure).
const MAX_VALUES: usize = 100_000;

fn parse_number(s: &str) -> Result<f64, String> {
    let x: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("`{}` is not a number", s.trim()))?;
    if !x.is_finite() {
        return Err(format!("`{}` is not a finite number", s.trim()));
    }
    Ok(x)
}

/// Parse a comma list whose items are numbers or `START:STOP:STEP` ranges
/// (STOP included when reached within STEP·1e-9).
pub(crate) fn parse_values(s: &str) -> Result<Values, String> {
    let mut out = Vec::new();
    for item in s.split(',') {
        let item = item.trim();
        if item.is_empty() {
            return Err("empty item in the list".into());
        }
        let parts: Vec<&str> = item.split(':').collect();
        match parts.as_slice() {
            [x] => out.push(parse_number(x)?),
            [a, b, c] => {
                let (start, stop, step) = (parse_number(a)?, parse_number(b)?, parse_number(c)?);
                if step <= 0.0 {
                    return Err(format!("range `{item}`: STEP must be positive"));
                }
                if stop < start {
                    return Err(format!("range `{item}`: STOP is below START"));
                }
                let n = ((stop - start) / step + 1e-9).floor();
                if n >= MAX_VALUES as f64 {
                    return Err(format!("range `{item}` has more than {MAX_VALUES} values"));
                }
                let n = n as usize;
                for k in 0..=n {
                    // Round off the representation error of `start + k·step`
                    // (0.12000000000000001 → 0.12), far below any step.
                    let x = start + k as f64 * step;
                    let x: f64 = format!("{x:.12e}").parse().unwrap_or(x);
                    // Snap the last value onto STOP when within tolerance.
                    out.push(if (stop - x).abs() <= step * 1e-9 {
                        stop
                    } else {
                        x
                    });
                }
            }
            _ => {
                return Err(format!(
                    "`{item}` is neither a number nor a START:STOP:STEP range"
                ));
            }
        }
        if out.len() > MAX_VALUES {
            return Err(format!("more than {MAX_VALUES} values"));
        }
    }
    Ok(Values(out))
}

/// The units a speed may be given in, with their factor to cm/s.
/// Longest first where one ends another (`cm/s` before `m/s`).
const SPEED_UNITS: &[(&str, f64)] = &[
    ("km/h", 1.0 / KM_H_PER_CM_S),
    ("kmh", 1.0 / KM_H_PER_CM_S),
    ("cm/s", 1.0),
    ("m/s", 100.0),
];

/// Parse speeds (`--speed`): a number, a comma list or a `START:STOP:STEP`
/// range as [`parse_values`], in cm/s, or with one unit for the whole
/// list at its end: `15km/h`, `0:20:2km/h`, `1.5m/s`, `320cm/s`.
pub(crate) fn parse_speeds(s: &str) -> Result<Values, String> {
    let t = s.trim();
    let lower = t.to_ascii_lowercase();
    let (body, factor) = SPEED_UNITS
        .iter()
        .find_map(|(u, f)| lower.strip_suffix(u).map(|b| (&t[..b.len()], *f)))
        .unwrap_or((t, 1.0));
    let Values(v) = parse_values(body).map_err(|e| {
        if body.chars().any(char::is_alphabetic) {
            format!("{e} (a speed is in cm/s, or ends in km/h or m/s: 15km/h, 4m/s, 320)")
        } else {
            e
        }
    })?;
    Ok(Values(v.into_iter().map(|x| x * factor).collect()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speeds_take_a_unit() {
        assert_eq!(parse_speeds("320").unwrap(), Values(vec![320.0]));
        assert_eq!(parse_speeds("320cm/s").unwrap(), Values(vec![320.0]));
        assert_eq!(parse_speeds("1.5 m/s").unwrap(), Values(vec![150.0]));
        let Values(v) = parse_speeds("36km/h").unwrap();
        assert!((v[0] - 1000.0).abs() < 1e-9);
        let Values(v) = parse_speeds("0:18:9KM/H").unwrap();
        assert_eq!(v.len(), 3);
        assert!((v[2] - 500.0).abs() < 1e-9);
        let e = parse_speeds("15mph").unwrap_err();
        assert!(e.contains("km/h"), "{e}");
    }

    #[test]
    fn ranges_include_stop() {
        assert_eq!(
            parse_values("0:1:0.25").unwrap().0,
            vec![0.0, 0.25, 0.5, 0.75, 1.0]
        );
        let v = parse_values("0.02:0.9:0.02").unwrap().0;
        assert_eq!(v.len(), 45);
        assert!(v.contains(&0.12) && v.contains(&0.3), "{v:?}");
        assert_eq!(*v.last().unwrap(), 0.9);
        assert_eq!(parse_values("0:200:10").unwrap().0.len(), 21);
        assert_eq!(parse_values("0:1:0.3").unwrap().0.len(), 4);
        assert_eq!(parse_values("1.6, 2.2,3.2").unwrap().0, vec![1.6, 2.2, 3.2]);
        assert_eq!(parse_values("-0.2:0:0.1,0.5").unwrap().0.len(), 4);
        assert_eq!(parse_values("3:3:1").unwrap().0, vec![3.0]);
    }

    #[test]
    fn malformed_ranges_are_rejected() {
        for bad in [
            "", "a", "1:2", "1:2:0", "1:2:-1", "2:1:0.5", "1,,2", "0:1:1e-9", "nan", "inf",
        ] {
            assert!(parse_values(bad).is_err(), "{bad:?} accepted");
        }
    }
}
