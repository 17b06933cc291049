//! The window's frame time while the simulation runs, and the latency from confirming a
//! fold to the first frame that shows it cut, for a 1k- and a 10k-triangle sheet: `shellfold
//! view` under Xvfb (started here), driven by replay (two corner picks, angle 90 in the
//! dialog, play, 240 frames while the fold runs). Writes bench/results/window.json.
//!
//! It also records docs/window-fold.gif: a fold done by replay, from screenshots of the
//! window while it runs.
//!
//! `cargo bench -p shellfold-cli --bench window` (needs Xvfb and a Vulkan driver).

#[path = "../../../bench/machine.rs"]
mod machine;
#[path = "../tests/support/xvfb.rs"]
mod xvfb;

use shell_core::script::{build, parse_script};
use shellfold_cli::view::ViewSpec;
use shellfold_cli::window::trackball::Trackball;

const SIZE: [u32; 2] = [800, 600];

/// Where the sheet's corners `(0, 0)` and `(w, w)` of a `w`-wide square are drawn at the
/// start after the wheel turned `wheel` lines, just inside the sheet.
fn corner_pixels(p: &[[f64; 3]], w: f64, size: [u32; 2], wheel: f64) -> ([f64; 2], [f64; 2]) {
    let mut t = Trackball::around(ViewSpec::default().camera(), p, size);
    t.zoom((0.1 * wheel).exp());
    let pr = t.camera.projector().unwrap();
    let centre = pr.to_pixel([0.5 * w, 0.5 * w, 0.0]).unwrap().0;
    let inside = |q: [f64; 3]| {
        let a = pr.to_pixel(q).unwrap().0;
        let d = (centre[0] - a[0]).hypot(centre[1] - a[1]);
        [0, 1].map(|k| a[k] + 1.5 * (centre[k] - a[k]) / d)
    };
    (inside([0.0, 0.0, 0.0]), inside([w, w, 0.0]))
}

/// The replay events that pick two corners and fold along their line by `angle` degrees
/// over `duration` seconds (typed over the dialog's default of 1), then play.
fn fold_events(a: [f64; 2], b: [f64; 2], angle: f64, duration: u32) -> String {
    format!(
        "[[event]]\nkind = \"click\"\nat = {a:?}\n[[event]]\nkind = \"click\"\nat = {b:?}\n\
         [[event]]\nkind = \"text\"\ntext = \"{angle}\"\n[[event]]\nkind = \"key\"\nkey = \"tab\"\n\
         [[event]]\nkind = \"key\"\nkey = \"backspace\"\n[[event]]\nkind = \"text\"\ntext = \"{duration}\"\n\
         [[event]]\nkind = \"key\"\nkey = \"enter\"\n[[event]]\nkind = \"key\"\nkey = \"r\"\n"
    )
}

/// A square sheet script of this edge length, and its flat positions.
fn sheet(dir: &std::path::Path, edge: f64) -> (std::path::PathBuf, Vec<[f64; 3]>) {
    let text = format!("[paper]\nwidth = 0.15\nheight = 0.15\nmesh = {{ edge_length = {edge} }}\n");
    let path = dir.join(format!("sheet-{edge}.toml"));
    std::fs::write(&path, &text).unwrap();
    let sim = build(&parse_script(&text, "sheet").unwrap()).unwrap();
    (
        path,
        sim.state().x.iter().map(|q| [q.x, q.y, q.z]).collect(),
    )
}

/// docs/window-fold.gif: the window folding a sheet along its diagonal.
fn demo(x: &xvfb::Xvfb, dir: &std::path::Path) {
    let size = [480, 360];
    let (script_path, p) = sheet(dir, 0.0075);
    let wheel = -4.0;
    let (a, b) = corner_pixels(&p, 0.15, size, wheel);
    // Collapse the panel (its title bar's arrow) and zoom out, so the fold stays in view.
    let head = format!(
        "[[event]]\nkind = \"click\"\nbutton = \"left\"\nat = [16, 16]\n\
         [[event]]\nkind = \"scroll\"\nat = [240, 180]\nlines = {wheel:?}\n"
    );
    let mut events = format!(
        "size = [{}, {}]\n{head}{}",
        size[0],
        size[1],
        fold_events(a, b, 160.0, 3)
    );
    let shots = 30;
    for k in 0..shots {
        events.push_str(&format!(
            "[[event]]\nkind = \"move\"\nat = [470, {}]\n[[event]]\nkind = \"screenshot\"\npath = \"demo-{k:03}.png\"\n",
            340 + k % 2
        ));
    }
    events.push_str("[[event]]\nkind = \"quit\"\n");
    let events_path = dir.join("demo.toml");
    std::fs::write(&events_path, events).unwrap();
    let out = x.view(&[
        script_path.to_str().unwrap(),
        "--replay",
        events_path.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let frames: Vec<_> = (0..shots)
        .map(|k| {
            image::open(dir.join(format!("demo-{k:03}.png")))
                .unwrap()
                .to_rgba8()
        })
        .collect();
    let gif = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/window-fold.gif");
    shellfold_cli::render::write_animation(&frames, 80, &gif).unwrap();
    println!("wrote {}", gif.display());
}

fn case(x: &xvfb::Xvfb, dir: &std::path::Path, edge: f64) -> serde_json::Value {
    let (script_path, p) = sheet(dir, edge);
    let (a, b) = corner_pixels(&p, 0.15, SIZE, 0.0);
    let mut events = format!(
        "size = [{}, {}]\n{}",
        SIZE[0],
        SIZE[1],
        fold_events(a, b, 90.0, 1)
    );
    for k in 0..240 {
        let x = 700 + (k % 2) * 10;
        events.push_str(&format!("[[event]]\nkind = \"move\"\nat = [{x}, 550]\n"));
    }
    events.push_str("[[event]]\nkind = \"wait\"\n[[event]]\nkind = \"quit\"\n");
    let events_path = dir.join(format!("events-{edge}.toml"));
    std::fs::write(&events_path, events).unwrap();
    let stats = dir.join(format!("stats-{edge}.json"));
    let out = x.view(&[
        script_path.to_str().unwrap(),
        "--replay",
        events_path.to_str().unwrap(),
        "--stats",
        stats.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    eprint!("{}", String::from_utf8_lossy(&out.stderr));
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(stats).unwrap()).unwrap();
    v["edge_length"] = edge.into();
    v["vertices"] = p.len().into();
    v
}

fn main() {
    let dir = std::env::temp_dir().join(format!("shellfold-window-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let x = xvfb::Xvfb::start();
    let cases: Vec<_> = [0.0075, 0.0023]
        .into_iter()
        .map(|e| case(&x, &dir, e))
        .collect();
    demo(&x, &dir);
    let json = serde_json::json!({
        "bench": "window",
        "commit": machine::commit(),
        "uncommitted": machine::uncommitted(),
        "cpu": machine::cpu(),
        "cores": machine::cores(),
        "display": "Xvfb",
        "window": SIZE,
        "cases": cases,
    });
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../bench/results");
    std::fs::create_dir_all(&root).unwrap();
    let path = root.join("window.json");
    std::fs::write(&path, format!("{json:#}\n")).unwrap();
    println!("{json:#}");
    println!("wrote {}", path.display());
}
