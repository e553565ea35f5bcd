//! The optimiser's boundary: each free parameter's change of variable,
//! MINUIT's `x = a + (b − a)(sin θ + 1)/2`, in `ln x` for a positive range
//! of three decades or more (see the module doc of [`crate::fit`]).

use crate::limits::{self, Limit};

/// One free parameter and its change of variable.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Free {
    pub(super) name: String,
    pub(super) initial: f64,
    /// The range the variable keeps to, in `ln x` where `log`.
    range: Option<(f64, f64)>,
    log: bool,
}

impl Free {
    /// The variable of `name` starting at `initial`, with the range of
    /// its limit ([`limits::of_path`]), in `ln x` for three decades or more.
    pub(super) fn new(name: &str, initial: f64) -> Free {
        let limit: Option<Limit> = limits::of_path(name);
        let log = limit.is_some_and(|l| l.lo > 0.0 && l.hi / l.lo >= 1e3) && initial > 0.0;
        let range = limit.map(|l| {
            if log {
                (l.lo.ln(), l.hi.ln())
            } else {
                (l.lo, l.hi)
            }
        });
        Free {
            name: name.to_string(),
            initial,
            range,
            log,
        }
    }

    /// The optimiser's variable θ of a value.
    pub(super) fn theta(&self, x: f64) -> f64 {
        let s = if self.log { x.ln() } else { x };
        match self.range {
            Some((a, b)) => (2.0 * (s - a) / (b - a) - 1.0).clamp(-1.0, 1.0).asin(),
            None => s,
        }
    }

    /// The value of θ, and dx/dθ.
    pub(super) fn value(&self, theta: f64) -> (f64, f64) {
        let (s, ds) = match self.range {
            Some((a, b)) => (
                a + (b - a) * (theta.sin() + 1.0) / 2.0,
                (b - a) / 2.0 * theta.cos(),
            ),
            None => (theta, 1.0),
        };
        if self.log {
            let x = s.exp();
            (x, x * ds)
        } else {
            (s, ds)
        }
    }
}
