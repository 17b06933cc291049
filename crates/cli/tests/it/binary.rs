//! The `shellfold` binary as a process: what only a real process shows — Ctrl-C and the
//! environment that picks the graphics backend.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("shellfold-bin-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Every message of a recording decodes, and the file is finished (footer and summary).
fn mcap_is_complete(path: &Path) -> usize {
    let bytes = std::fs::read(path).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap();
    assert!(summary.is_some(), "{}: no summary section", path.display());
    let mut n = 0;
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        m.unwrap();
        n += 1;
    }
    n
}

#[test]
fn ctrl_c_stops_the_run_and_finishes_the_recording() {
    let dir = temp("interrupt");
    let script = dir.join("long.toml");
    std::fs::write(
        &script,
        "[paper]\nwidth = 0.15\nheight = 0.15\nmesh = { edge_length = 0.006 }\n\n[solver]\ndt = 0.01\n\n[[step]]\nop = \"pin\"\nregion = { min = [0, 0], max = [0.15, 0.02] }\n\n[[step]]\nop = \"fold\"\nfrom = \"left-mid\"\nto = \"right-mid\"\nangle = 170\nduration = 60\n",
    )
    .unwrap();
    let out = dir.join("out");
    let child = Command::new(env!("CARGO_BIN_EXE_shellfold"))
        .args([
            "run",
            script.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--no-png",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait until it is simulating (the recording is being written), then a little more.
    let part = out.join("long.mcap.part");
    let t0 = Instant::now();
    while !part.exists() && t0.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(50));
    }
    std::thread::sleep(Duration::from_millis(1500));
    // Until it is finished, the recording has its part name only.
    assert!(part.is_file() && !out.join("long.mcap").exists());
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let output = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(130), "{err}");
    assert!(err.contains("step 2: interrupted"), "{err}");
    assert!(mcap_is_complete(&out.join("long.mcap")) >= 2);
    assert!(!part.exists());
    let obj = std::fs::read_to_string(out.join("long.obj")).unwrap();
    assert!(obj.contains("\nf ") && !obj.contains("NaN"));
    assert!(out.join("long.fold").is_file());
}

#[test]
fn without_a_graphics_adapter_a_run_writes_everything_else_and_exits_3() {
    let dir = temp("noadapter");
    let script = dir.join("half.toml");
    std::fs::write(
        &script,
        "[paper]\nwidth = 0.1\nheight = 0.1\nmesh = { edge_length = 0.02 }\n\n[solver]\nintegrator = \"quasi-static\"\ndt = 0.5\n\n[[step]]\nop = \"pin\"\nat = [\"bottom-left\", \"bottom-right\"]\n\n[[step]]\nop = \"fold\"\nfrom = \"left-mid\"\nto = \"right-mid\"\nangle = 90\nduration = 1\n",
    )
    .unwrap();
    let out = dir.join("out");
    // Metal does not exist on Linux: no adapter can be found.
    let output = Command::new(env!("CARGO_BIN_EXE_shellfold"))
        .args([
            "run",
            script.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--frames",
            "2",
        ])
        .env("WGPU_BACKEND", "metal")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(3), "{err}");
    assert!(
        err.contains("cannot render images") && err.contains("mesa-vulkan-drivers"),
        "{err}"
    );
    assert!(mcap_is_complete(&out.join("half.mcap")) >= 2);
    assert!(out.join("half.obj").is_file() && out.join("half.fold").is_file());
    assert!(!out.join("half.png").exists());
    // The same for a diagram and for rendering a recording.
    let recording = out.join("half.mcap");
    for args in [
        ["crease", script.to_str().unwrap(), "--png"],
        ["render", recording.to_str().unwrap(), "--out"],
    ] {
        let png = dir.join("x.png");
        let output = Command::new(env!("CARGO_BIN_EXE_shellfold"))
            .args(args)
            .arg(&png)
            .env("WGPU_BACKEND", "metal")
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(3), "{args:?}: {err}");
        assert!(err.contains("mesa-vulkan-drivers"), "{err}");
        assert!(!png.exists());
    }
}
