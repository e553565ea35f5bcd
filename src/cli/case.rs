//! The case of a command: `--preset` (a built-in id or a RON file), the
//! library's `--vehicle` and `--soil`, and the options that override the
//! operating point, re-validated by the preset's own rules.

use std::path::Path;

use anyhow::{Context, Result, anyhow, bail};

use trackturn::preset::{self, PresetError, RawOperation};
use trackturn::{Mode, Params};

use crate::{Common, PointArgs};

/// Load `--preset`: a built-in id, else a path to a RON file; the default
/// preset when absent.
fn load_preset(arg: Option<&str>) -> Result<preset::Preset> {
    let id = arg.unwrap_or(preset::DEFAULT_PRESET);
    if preset::builtin().iter().any(|b| b.id == id) {
        return preset::load_builtin(id).map_err(|e| anyhow!("built-in preset `{id}`: {e}"));
    }
    let path = Path::new(id);
    if path.is_file() {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read preset file `{id}`"))?;
        return preset::parse_preset(&text).map_err(|e| anyhow!("{id}: {e}"));
    }
    let ids: Vec<&str> = preset::builtin().iter().map(|b| b.id).collect();
    if id.ends_with(".ron") || id.contains(['/', '\\']) {
        bail!("preset file `{id}` not found");
    }
    bail!(
        "unknown preset `{id}` (built-in presets: {}; or give a path to a .ron file)",
        ids.join(", ")
    )
}

/// Load the case of the shared options: `--preset`, then `--vehicle` and
/// `--soil` from the libraries, each replacing that part (the vehicle
/// first, so a library soil is converted for the vehicle it ends up under).
pub(crate) fn load_case(c: &Common) -> Result<preset::Preset> {
    let base = load_preset(c.preset.as_deref())?;
    if c.vehicle.is_none() && c.soil.is_none() {
        return Ok(base);
    }
    let raw = trackturn::library::compose(&base.to_raw(), c.vehicle.as_deref(), c.soil.as_deref())?;
    preset::Preset::try_from(raw).map_err(|e| anyhow!("{e}"))
}

/// The command-line option that overrides a preset field, for messages.
fn option_for(field: &str) -> Option<&'static str> {
    Some(match field {
        "operation.steering_ratio" => "--steering-ratio",
        "operation.traction_angle_deg" => "--traction-angle-deg",
        "operation.mode.OuterSlip" => "--outer-slip",
        "operation.mode.DrawbarPull" => "--drawbar-pull",
        "operation.sections" => "--sections",
        "operation.outer_track_speed_cm_s" => "--speed",
        _ => return None,
    })
}

/// Validate an overridden operating point with the preset's own rules
/// ([`RawOperation::validate`]), so an option and a preset field get the
/// same bounds and message; the message names the option.
pub(crate) fn validate_operation(
    params: &Params,
    raw: &RawOperation,
) -> Result<trackturn::Operation> {
    raw.validate(params.vehicle.weight_n).map_err(|e| match &e {
        PresetError::Invalid {
            field,
            value,
            allowed,
        } => match option_for(field) {
            Some(option) => anyhow!("{option} {value} is out of range: {allowed}"),
            None => anyhow!("{e}"),
        },
        _ => anyhow!("{e}"),
    })
}

/// Apply the options shared by `solve` and `sweep` to the raw operating
/// point (checked later, together, by [`validate_operation`]). `--speed`
/// is one value here (`sweep` takes a range of it first).
pub(crate) fn apply_common(raw: &mut RawOperation, c: &Common) -> Result<()> {
    match c.speed.as_ref().map(|v| v.0.as_slice()) {
        None => {}
        Some([v]) => raw.outer_track_speed_cm_s = *v,
        Some(_) => bail!("--speed takes one speed here (a range only in `sweep`)"),
    }
    apply_common_but_speed(raw, c);
    Ok(())
}

/// [`apply_common`] but for `--speed` (a speed sweep takes its range).
pub(crate) fn apply_common_but_speed(raw: &mut RawOperation, c: &Common) {
    if let Some(closure) = c.closure {
        raw.closure = closure.into();
    }
    if let Some(n) = c.sections {
        raw.sections = n;
    }
    if let Some(a) = c.traction_angle_deg {
        raw.traction_angle_deg = a;
    }
}

/// [`load_case`] with the shared options applied and re-validated (the
/// commands without an operating point of their own: `fit`).
pub(crate) fn common_case(c: &Common) -> Result<preset::Preset> {
    let mut preset = load_case(c)?;
    let mut raw = RawOperation::from(&preset.params.operation);
    apply_common(&mut raw, c)?;
    preset.params.operation = validate_operation(&preset.params, &raw)?;
    Ok(preset)
}

/// The preset's operating point with the common options, then K and the
/// given quantity, applied and re-validated by the preset's rules.
pub(crate) fn operation_with(
    params: &Params,
    common: &Common,
    k: Option<f64>,
    outer_slip: Option<f64>,
    drawbar_pull: Option<f64>,
) -> Result<trackturn::Operation> {
    let mut raw = RawOperation::from(&params.operation);
    apply_common(&mut raw, common)?;
    if let Some(k) = k {
        raw.steering_ratio = k;
    }
    if let Some(i) = outer_slip {
        raw.mode = Mode::OuterSlip(i);
    }
    if let Some(t) = drawbar_pull {
        raw.mode = Mode::DrawbarPull(t);
    }
    validate_operation(params, &raw)
}

/// The case of a one-point command (`solve`, `sensitivity`, `link`):
/// [`load_case`], then its operating point with the options, K and the
/// given quantity ([`operation_with`]).
pub(crate) fn point_case(common: &Common, point: &PointArgs) -> Result<preset::Preset> {
    let mut preset = load_case(common)?;
    preset.params.operation = operation_with(
        &preset.params,
        common,
        point.steering_ratio,
        point.outer_slip,
        point.drawbar_pull,
    )?;
    Ok(preset)
}
