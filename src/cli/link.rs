//! `link`: a link that opens the case in the browser build.

use std::process::ExitCode;

use anyhow::Result;

use super::case::point_case;
use super::emit;
use crate::LinkArgs;

/// Print `BASE_URL#p=…`, the case (preset, library parts, overrides) as a
/// share-link fragment.
pub(crate) fn cmd_link(args: &LinkArgs) -> Result<ExitCode> {
    let preset = point_case(&args.common, &args.point)?;
    let fragment = trackturn::share::encode(&preset.to_raw());
    emit(&format!("{}#{fragment}\n", args.base_url))?;
    Ok(ExitCode::SUCCESS)
}
