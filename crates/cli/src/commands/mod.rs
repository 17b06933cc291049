//! One module per command.

pub mod check;
pub mod crease;
pub mod inspect;
pub mod run;
pub mod sheet;

use std::path::Path;

use shell_core::script::{build, parse_script, Script};
use shell_core::Simulation;

use crate::CliError;

/// Reads, checks and builds a script: its display name, the script and the flat sheet.
pub(crate) fn load_script(path: &Path) -> Result<(String, Script, Simulation), CliError> {
    let name = path.display().to_string();
    let text =
        std::fs::read_to_string(path).map_err(|e| CliError::bad_input(format!("{name}: {e}")))?;
    let script = parse_script(&text, &name).map_err(|e| CliError::bad_input(e.to_string()))?;
    let sim = build(&script).map_err(|e| CliError::bad_input(format!("{name}: {e}")))?;
    Ok((name, script, sim))
}
