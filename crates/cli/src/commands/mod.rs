//! One module per command.

mod batch;
pub mod check;
pub mod crease;
mod images;
pub mod inspect;
mod job;
pub mod render;
pub mod run;
pub mod sheet;

use std::path::Path;

use shell_core::script::{build, cut_all_folds, parse_script, pattern_script, PatternRun, Script};
use shell_core::Simulation;

use crate::view::{read_view, ViewSpec};
use crate::CliError;

/// A script read from a file, checked and built.
pub(crate) struct Loaded {
    /// The file's display name.
    pub name: String,
    /// Its text (recorded as metadata).
    pub text: String,
    /// The parsed script.
    pub script: Script,
    /// Its `[view]`, read and checked.
    pub view: ViewSpec,
    /// The flat sheet it describes.
    pub sim: Simulation,
}

/// Reads, checks and builds a script.
pub(crate) fn load_script(path: &Path) -> Result<Loaded, CliError> {
    load_input(path, None)
}

/// Reads, checks and builds a script and cuts the creases of every fold step without
/// simulating (`check`, `crease`); returns it with the number of crease lines.
pub(crate) fn load_and_cut(path: &Path) -> Result<(Loaded, usize), CliError> {
    let mut l = load_script(path)?;
    let n = cut_all_folds(&l.script, &mut l.sim)
        .map_err(|(k, e)| CliError::bad_input(format!("{}: step {}: {e}", l.name, k + 1)))?;
    Ok((l, n))
}

/// True for a FOLD crease pattern (by extension).
pub(crate) fn is_pattern(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("fold"))
}

/// Reads, checks and builds a script, or a FOLD crease pattern folded as `pattern` says
/// (the default [`PatternRun`] when `None`).
pub(crate) fn load_input(path: &Path, pattern: Option<&PatternRun>) -> Result<Loaded, CliError> {
    let name = path.display().to_string();
    let text =
        std::fs::read_to_string(path).map_err(|e| CliError::bad_input(format!("{name}: {e}")))?;
    if is_pattern(path) {
        let run = pattern.cloned().unwrap_or_default();
        let (script, sim) =
            pattern_script(&text, &name, &run).map_err(|e| CliError::bad_input(e.to_string()))?;
        return Ok(Loaded {
            name,
            text,
            script,
            view: ViewSpec::default(),
            sim,
        });
    }
    let script = parse_script(&text, &name).map_err(|e| CliError::bad_input(e.to_string()))?;
    let json = name.to_ascii_lowercase().ends_with(".json");
    let view = read_view(&script.view, &text, &name, json).map_err(CliError::bad_input)?;
    let sim = build(&script).map_err(|e| CliError::bad_input(format!("{name}: {e}")))?;
    Ok(Loaded {
        name,
        text,
        script,
        view,
        sim,
    })
}
