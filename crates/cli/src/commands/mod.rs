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

/// A script read from a file, checked and built.
pub(crate) struct Loaded {
    /// The file's display name.
    pub name: String,
    /// Its text (recorded as metadata).
    pub text: String,
    /// The parsed script.
    pub script: Script,
    /// The flat sheet it describes.
    pub sim: Simulation,
}

/// Reads, checks and builds a script.
pub(crate) fn load_script(path: &Path) -> Result<Loaded, CliError> {
    let name = path.display().to_string();
    let text =
        std::fs::read_to_string(path).map_err(|e| CliError::bad_input(format!("{name}: {e}")))?;
    let script = parse_script(&text, &name).map_err(|e| CliError::bad_input(e.to_string()))?;
    let sim = build(&script).map_err(|e| CliError::bad_input(format!("{name}: {e}")))?;
    Ok(Loaded {
        name,
        text,
        script,
        sim,
    })
}
