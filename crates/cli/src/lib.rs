//! The `shellfold` command line as a library: [`run`] parses arguments and executes a
//! command, so tests (and the Python package) call exactly what the binary does.
//!
//! Commands: `run` (fold a script: MCAP recording, OBJ and FOLD of the result, PNG images),
//! `render` (a recorded frame as PNG), `check` (parse a script and cut its creases),
//! `crease` (a script's flat crease pattern as FOLD and as a diagram), `inspect` (read a
//! FOLD crease pattern and report it), `sheet` (a triangulated sheet as FOLD) and `view` (the
//! interactive window, [`window`]).
//!
//! Modules: [`render`] draws folded sheets and crease diagrams with wgpu, into images or a
//! window's texture; [`picture`] turns a simulation or a recording into what it draws;
//! [`view`] reads a script's `[view]`; [`record`] writes the MCAP recording; [`export`]
//! writes OBJ and FOLD; [`files`] makes every output file whole or absent; [`interrupt`]
//! handles Ctrl-C.

#![warn(missing_docs)]

mod commands;
pub mod export;
pub mod files;
pub mod interrupt;
pub mod picture;
pub mod record;
pub mod render;
pub mod view;
pub mod window;

use std::ffi::OsString;
use std::io::Write;

use clap::{Parser, Subcommand};

/// Exit status for bad input (a file that cannot be read or is malformed, bad arguments).
pub const EXIT_BAD_INPUT: u8 = 2;
/// Exit status when a simulation fails.
pub const EXIT_FAILED: u8 = 1;
/// Exit status after Ctrl-C (128 + SIGINT, as shells report it).
pub const EXIT_INTERRUPTED: u8 = 130;
/// Exit status of a run that wrote everything but its images (no graphics adapter: install
/// `mesa-vulkan-drivers` for software rendering).
pub const EXIT_NO_IMAGES: u8 = 3;

/// Folds origami in a thin-shell simulation.
#[derive(Parser, Debug)]
#[command(name = "shellfold", version, about)]
pub struct Cli {
    /// The command.
    #[command(subcommand)]
    pub command: Command,
}

/// A `shellfold` command.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Parse a fold script and cut its creases without simulating; report any problem.
    Check(commands::check::Args),
    /// Write a script's flat crease pattern as FOLD (nothing simulated).
    Crease(commands::crease::Args),
    /// Read a FOLD crease pattern and report its mesh and creases.
    Inspect(commands::inspect::Args),
    /// Draw a frame of a recording as a PNG image.
    Render(commands::render::Args),
    /// Fold scripts or FOLD patterns: MCAP recording, final state as OBJ, FOLD and PNG.
    Run(commands::run::Args),
    /// Write a triangulated rectangular sheet as a FOLD file.
    Sheet(commands::sheet::Args),
    /// Fold interactively in a window (a script, a crease pattern, a recording to play
    /// back, or a blank sheet); what is done is saved as a fold script.
    View(commands::view::Args),
}

/// A failure with the exit status it maps to.
#[derive(Debug, thiserror::Error)]
#[error("{message}")]
pub struct CliError {
    /// What went wrong, naming the file or argument.
    pub message: String,
    /// The process exit status.
    pub status: u8,
}

impl CliError {
    pub(crate) fn bad_input(message: impl Into<String>) -> CliError {
        CliError {
            message: message.into(),
            status: EXIT_BAD_INPUT,
        }
    }
}

/// Parses `args` (the first is the program name) and runs the command, writing its report
/// to `out`. Returns the exit status: 0 on success, [`EXIT_BAD_INPUT`] for bad input or
/// arguments (the message goes to `err`).
pub fn run<I, T>(args: I, out: &mut dyn Write, err: &mut dyn Write) -> u8
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            let _ = write!(err, "{e}");
            return if e.use_stderr() { EXIT_BAD_INPUT } else { 0 };
        }
    };
    let res: Result<u8, CliError> = match &cli.command {
        Command::Check(a) => commands::check::run(a, out).map(|()| 0),
        Command::Crease(a) => commands::crease::run(a, out).map(|()| 0),
        Command::Inspect(a) => commands::inspect::run(a, out).map(|()| 0),
        Command::Render(a) => commands::render::run(a, out).map(|()| 0),
        Command::Run(a) => commands::run::run(a, out, err),
        Command::Sheet(a) => commands::sheet::run(a, out).map(|()| 0),
        Command::View(a) => commands::view::run(a, out),
    };
    match res {
        Ok(code) => code,
        Err(e) => {
            let _ = writeln!(err, "error: {e}");
            e.status
        }
    }
}
