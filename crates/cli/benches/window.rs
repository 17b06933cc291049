//! The window's frame time while the simulation runs, and the latency from confirming a
//! fold to the first frame that shows it cut, for a 1k- and a 10k-triangle sheet: `shellfold
//! view` under Xvfb (started here), driven by replay (two corner picks, angle 90 in the
//! dialog, play, 240 frames while the fold runs). Writes bench/results/window.json.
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

fn case(x: &xvfb::Xvfb, dir: &std::path::Path, edge: f64) -> serde_json::Value {
    let text = format!("[paper]\nwidth = 0.15\nheight = 0.15\nmesh = {{ edge_length = {edge} }}\n");
    let script_path = dir.join(format!("sheet-{edge}.toml"));
    std::fs::write(&script_path, &text).unwrap();
    let sim = build(&parse_script(&text, "sheet").unwrap()).unwrap();
    let p: Vec<[f64; 3]> = sim.state().x.iter().map(|q| [q.x, q.y, q.z]).collect();
    let t = Trackball::around(ViewSpec::default().camera(), &p, SIZE);
    let pr = t.camera.projector().unwrap();
    let centre = pr.to_pixel([0.075, 0.075, 0.0]).unwrap().0;
    let inside = |q: [f64; 3]| {
        let a = pr.to_pixel(q).unwrap().0;
        let d = (centre[0] - a[0]).hypot(centre[1] - a[1]);
        [0, 1].map(|k| a[k] + 1.5 * (centre[k] - a[k]) / d)
    };
    let (a, b) = (inside([0.0, 0.0, 0.0]), inside([0.15, 0.15, 0.0]));
    let mut events = format!(
        "size = [{}, {}]\n[[event]]\nkind = \"click\"\nat = {a:?}\n[[event]]\nkind = \"click\"\nat = {b:?}\n\
         [[event]]\nkind = \"text\"\ntext = \"90\"\n[[event]]\nkind = \"key\"\nkey = \"enter\"\n\
         [[event]]\nkind = \"key\"\nkey = \"r\"\n",
        SIZE[0], SIZE[1]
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
