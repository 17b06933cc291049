//! A script's `[view]` through the commands: a bad one is refused with its place before
//! anything is written, and the recorded one (TOML or JSON) is what `render` draws with.

use std::path::{Path, PathBuf};

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("shellfold-view-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(args: &[&str]) -> (u8, String, String) {
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let code = shellfold_cli::run(
        std::iter::once("shellfold").chain(args.iter().copied()),
        &mut out,
        &mut err,
    );
    (
        code,
        String::from_utf8(out).unwrap(),
        String::from_utf8(err).unwrap(),
    )
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

const PAPER: &str = "[paper]\nwidth = 0.1\nheight = 0.1\nmesh = \"minimal\"\n";

#[test]
fn a_bad_view_is_refused_by_every_command_naming_file_and_line_and_nothing_is_written() {
    let dir = temp("bad");
    let toml = dir.join("bad.toml");
    std::fs::write(&toml, format!("{PAPER}\n[view]\nsize = [8, 8]\n")).unwrap();
    let json = dir.join("bad.json");
    std::fs::write(
        &json,
        r##"{"paper": {"width": 0.1, "height": 0.1}, "view": {"front": "red"}}"##,
    )
    .unwrap();
    for (script, needle) in [
        (&toml, "bad.toml:6: view: size [8, 8]"),
        (&json, "bad.json: view: colour \"red\""),
    ] {
        let out = dir.join("out");
        let png = dir.join("cp.png");
        let fold = dir.join("cp.fold");
        for args in [
            vec!["check", s(script)],
            vec!["run", s(script), "--out", s(&out)],
            vec!["crease", s(script), "--out", s(&fold), "--png", s(&png)],
        ] {
            let (code, _, err) = run(&args);
            assert_eq!(code, shellfold_cli::EXIT_BAD_INPUT, "{args:?}: {err}");
            assert!(err.contains(needle), "{args:?}: {needle:?} not in {err:?}");
        }
        assert!(!out.exists() && !png.exists() && !fold.exists());
    }
}

#[test]
fn render_refuses_a_recording_whose_script_has_a_bad_view() {
    let dir = temp("recorded");
    let rec = dir.join("bad.mcap");
    let text = format!("{PAPER}\n[view]\nup = [0, 0, 0]\n");
    shellfold_cli::record::Recorder::create(&rec, &text)
        .unwrap()
        .finish()
        .unwrap();
    let png = dir.join("bad.png");
    let (code, _, err) = run(&["render", s(&rec), "--out", s(&png)]);
    assert_eq!(code, shellfold_cli::EXIT_BAD_INPUT, "{err}");
    assert!(
        err.contains("bad.mcap (recorded script):6: view: up [0.0, 0.0, 0.0]"),
        "{err}"
    );
    assert!(!png.exists());
}

fn png_size(path: &Path) -> (u32, u32) {
    image::image_dimensions(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn the_view_of_a_json_script_sizes_its_images_and_those_render_draws() {
    let dir = temp("json");
    let script = dir.join("half.json");
    std::fs::write(
        &script,
        r##"{
  "paper": {"width": 0.1, "height": 0.1, "mesh": "minimal"},
  "solver": {"integrator": "quasi-static", "dt": 0.5},
  "step": [{"op": "settle", "duration": 0.5, "until_rest": false}],
  "view": {"size": [64, 48], "front": "#2060c0"}
}"##,
    )
    .unwrap();
    let out = dir.join("out");
    let (code, _, err) = run(&["run", s(&script), "--out", s(&out), "-q"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(png_size(&out.join("half.png")), (64, 48));
    let again = dir.join("again.png");
    let (code, _, err) = run(&["render", s(&out.join("half.mcap")), "--out", s(&again)]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(
        std::fs::read(&again).unwrap(),
        std::fs::read(out.join("half.png")).unwrap()
    );
}
