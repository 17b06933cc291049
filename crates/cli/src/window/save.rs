//! Writing the session's script: TOML in the fold-script format (docs/script-format.md),
//! whole or not at all, and with every number as it was (TOML floats round-trip), so that
//! `shellfold run` on it takes exactly the session's steps.

use std::io::Write as _;
use std::path::Path;

use shell_core::script::Script;

/// The script as TOML text.
///
/// # Errors
/// The serializer's message (a value TOML cannot hold).
pub fn script_text(script: &Script) -> Result<String, String> {
    let body = toml::to_string(script).map_err(|e| format!("cannot write the script: {e}"))?;
    Ok(format!(
        "# Written by `shellfold view`: `shellfold run` on this file repeats the session.\n{body}"
    ))
}

/// Writes `script` to `path` as TOML.
///
/// # Errors
/// A message naming `path`.
pub fn write_script(script: &Script, path: &Path) -> Result<(), String> {
    let text = script_text(script)?;
    crate::files::write_whole(path, |out| out.write_all(text.as_bytes())).map_err(|e| e.to_string())
}
