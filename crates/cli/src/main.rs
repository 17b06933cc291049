//! The `shellfold` binary: a thin shell over [`shellfold_cli::run`].

use std::process::ExitCode;

fn main() -> ExitCode {
    if let Err(e) = shellfold_cli::interrupt::install_handler() {
        eprintln!("warning: {e}");
    }
    let code = shellfold_cli::run(
        std::env::args_os(),
        &mut std::io::stdout(),
        &mut std::io::stderr(),
    );
    ExitCode::from(code)
}
