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
pub mod view;

use std::path::Path;

use shell_core::script::{self, cut_all_folds, PatternRun, Script};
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

/// Reads, checks and builds a script, or a FOLD crease pattern folded as `pattern` says
/// (the default [`PatternRun`] when `None`).
pub(crate) fn load_input(path: &Path, pattern: Option<&PatternRun>) -> Result<Loaded, CliError> {
    let input = script::load_input(path, &pattern.cloned().unwrap_or_default())
        .map_err(CliError::bad_input)?;
    let view = if input.pattern {
        ViewSpec::default()
    } else {
        let json = input.name.to_ascii_lowercase().ends_with(".json");
        read_view(&input.script.view, &input.text, &input.name, json)
            .map_err(CliError::bad_input)?
    };
    Ok(Loaded {
        name: input.name,
        text: input.text,
        script: input.script,
        view,
        sim: input.sim,
    })
}
