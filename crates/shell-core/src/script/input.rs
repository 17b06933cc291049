//! An input of `shellfold run`: a fold script (TOML, or JSON by extension) or a FOLD crease
//! pattern (`.fold`), read, checked and built into a flat sheet. The command line and the
//! Python package load inputs through this, so both fold the same sheet.

use std::path::Path;

use fold_mesh::fold_format::FoldError;
use serde_json::Value;

use super::{build, parse_script, pattern_script, PatternRun, Script};
use crate::Simulation;

/// An input read from a file, checked and built.
pub struct Input {
    /// The file's display name (as messages name it).
    pub name: String,
    /// Its text.
    pub text: String,
    /// True for a crease pattern, FOLD or SVG (its script is [`pattern_script`]'s).
    pub pattern: bool,
    /// The script (a pattern's: fold every crease together, then settle).
    pub script: Script,
    /// The flat sheet it describes.
    pub sim: Simulation,
}

/// True for a crease pattern: a `.fold` or `.svg` extension, in any case.
pub fn is_pattern(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("fold") || is_svg_ext(e))
}

fn is_svg_ext(e: &std::ffi::OsStr) -> bool {
    e.eq_ignore_ascii_case("svg")
}

/// The FOLD document of a crease pattern file's `text` (from `path`): the parsed JSON for
/// FOLD, the converted drawing for SVG ([`fold_mesh::svg`]).
///
/// # Errors
/// The JSON parser's or the SVG reader's message, naming the file (and the line).
pub fn pattern_document(path: &Path, text: &str) -> Result<Value, String> {
    let name = path.display();
    if path.extension().is_some_and(is_svg_ext) {
        return fold_mesh::svg::svg_to_fold(text, &fold_mesh::svg::SvgOptions::default())
            .map_err(|e| format!("{name}: {e}"));
    }
    let json = text.strip_prefix('\u{feff}').unwrap_or(text);
    serde_json::from_str(json).map_err(|e| format!("{name}: {}", FoldError::from(e)))
}

/// Reads `path`: a crease pattern (FOLD or SVG) folded as `pattern` says, or a fold
/// script.
///
/// # Errors
/// A message naming the file (and, from the parser, the line and step) when it cannot be
/// read, is malformed, or describes a sheet that cannot be built.
pub fn load_input(path: &Path, pattern: &PatternRun) -> Result<Input, String> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| format!("{name}: {e}"))?;
    let is_pattern = is_pattern(path);
    let (script, sim) = if is_pattern {
        let doc = pattern_document(path, &text)?;
        pattern_script(&doc, &name, pattern).map_err(|e| e.to_string())?
    } else {
        let script = parse_script(&text, &name).map_err(|e| e.to_string())?;
        let sim = build(&script).map_err(|e| format!("{name}: {e}"))?;
        (script, sim)
    };
    Ok(Input {
        name,
        text,
        pattern: is_pattern,
        script,
        sim,
    })
}
