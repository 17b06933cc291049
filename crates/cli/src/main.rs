//! The `shellfold` binary: a thin shell over [`shellfold_cli::run`].

use std::process::ExitCode;

fn main() -> ExitCode {
    // Mesa's device-select Vulkan layer probes for a Wayland display and prints an "error"
    // about XDG_RUNTIME_DIR on headless machines; wgpu chooses the adapter itself. Set
    // before any thread exists.
    if std::env::var_os("NODEVICE_SELECT").is_none() {
        std::env::set_var("NODEVICE_SELECT", "1");
    }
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
