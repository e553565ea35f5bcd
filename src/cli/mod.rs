//! The binary's logic behind the clap definitions and the dispatch in
//! `main.rs`: loading a case, parsing value lists, one module per command,
//! and writing to stdout. File I/O and threads live here, never in the
//! library's core.
//!
//! - `case`: `--preset` (built-in id or RON file), `--vehicle`/`--soil`,
//!   and the options applied onto the operating point and re-validated;
//! - `values`: comma lists and `START:STOP:STEP` ranges;
//! - `solve`, `sweep` (its curves on threads), `limit` (`limit-speed`),
//!   `sensitivity`, `fit`, `soil_fit` (`soil-fit`), `link`, `presets`, `gui`, `bench`: the commands, each returning the process's exit code;
//! - `progress`: the bar or spinner of a long job on stderr (a terminal
//!   only) and its Ctrl-C.

pub(crate) mod bench;
pub(crate) mod case;
pub(crate) mod fit;
pub(crate) mod gui;
pub(crate) mod limit;
pub(crate) mod link;
pub(crate) mod presets;
pub(crate) mod progress;
pub(crate) mod sensitivity;
pub(crate) mod soil_fit;
pub(crate) mod solve;
pub(crate) mod sweep;
pub(crate) mod uncertainty;
pub(crate) mod values;

use std::io::Write;

use anyhow::{Context, Result};

/// Write to stdout; a closed pipe (`| head`) ends quietly.
pub(crate) fn emit(text: &str) -> Result<()> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        r => r.context("cannot write to stdout"),
    }
}
