//! An X server of a test's or benchmark's own (Xvfb, on a free display number), and
//! `shellfold view` run on it. Included with `#[path]` by the window tests and benchmark.

use std::path::Path;
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

/// How long a viewer run may take.
pub const VIEW_LIMIT: Duration = Duration::from_secs(300);

/// An X server of the test's own, stopped when dropped.
pub struct Xvfb {
    child: Child,
    /// Its display name, e.g. `:231`.
    pub display: String,
}

impl Xvfb {
    /// Starts one on the first free display from a number the process id picks.
    pub fn start() -> Xvfb {
        let base = 200 + (std::process::id() % 400) * 8;
        for n in base..base + 64 {
            if Path::new(&format!("/tmp/.X{n}-lock")).exists() {
                continue;
            }
            let mut child = Command::new("Xvfb")
                .args([
                    &format!(":{n}"),
                    "-screen",
                    "0",
                    "1280x1024x24",
                    "-nolisten",
                    "tcp",
                ])
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .spawn()
                .expect("Xvfb (apt-get install xvfb; scripts/test installs it)");
            let socket = format!("/tmp/.X11-unix/X{n}");
            let t0 = Instant::now();
            while t0.elapsed() < Duration::from_secs(20) {
                if Path::new(&socket).exists() {
                    return Xvfb {
                        child,
                        display: format!(":{n}"),
                    };
                }
                std::thread::sleep(Duration::from_millis(50));
            }
            let _ = child.kill();
            let _ = child.wait();
            panic!("Xvfb :{n} did not start");
        }
        panic!("no free X display");
    }

    /// Runs `shellfold view` with `args` on this display; it must not panic.
    /// A viewer still open after [`VIEW_LIMIT`] is killed and the call fails: a replay
    /// that never ends must not hang the suite.
    pub fn view(&self, args: &[&str]) -> Output {
        let mut child = Command::new(env!("CARGO_BIN_EXE_shellfold"))
            .arg("view")
            .args(args)
            .env("DISPLAY", &self.display)
            .env_remove("WAYLAND_DISPLAY")
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // Drained as they come, so a chatty driver cannot fill a pipe and stall the viewer.
        let drain = |mut r: Box<dyn std::io::Read + Send>| {
            std::thread::spawn(move || {
                let mut v = Vec::new();
                let _ = r.read_to_end(&mut v);
                v
            })
        };
        let stdout = drain(Box::new(child.stdout.take().unwrap()));
        let stderr = drain(Box::new(child.stderr.take().unwrap()));
        let t0 = Instant::now();
        while child.try_wait().unwrap().is_none() {
            if t0.elapsed() > VIEW_LIMIT {
                let _ = child.kill();
                let _ = child.wait();
                let err = stderr.join().unwrap_or_default();
                panic!(
                    "shellfold view {args:?} still open after {VIEW_LIMIT:?}: {}",
                    String::from_utf8_lossy(&err)
                );
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        let out = Output {
            status: child.wait().unwrap(),
            stdout: stdout.join().unwrap_or_default(),
            stderr: stderr.join().unwrap_or_default(),
        };
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!err.contains("panicked"), "the viewer panicked: {err}");
        out
    }
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}
