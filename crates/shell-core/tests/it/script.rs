//! Fold scripts: parsing with errors that name the place, and running one end to end.

use shell_core::script::{apply, build, parse_script, ScriptEvent};

const HALF: &str = r#"
[paper]
width = 0.1
height = 0.1
material = "kami"
mesh = { edge_length = 0.01 }

[solver]
integrator = "quasi-static"
dt = 0.1

[[step]]
op = "pin"
region = { min = [0.0, 0.0], max = [0.1, 0.03] }

[[step]]
op = "fold"
from = "left-mid"
to = "right-mid"
angle = 150
duration = 1.0

[[step]]
op = "settle"
duration = 3.0
"#;

#[test]
fn a_script_folds_a_sheet_in_half() {
    let script = parse_script(HALF, "half.toml").unwrap();
    let mut sim = build(&script).unwrap();
    let mut steps = 0;
    let mut surgeries = 0;
    apply(&script, &mut sim, |_, e| match e {
        ScriptEvent::Stepped(_) => {
            steps += 1;
            std::ops::ControlFlow::Continue(())
        }
        ScriptEvent::Surgery => {
            surgeries += 1;
            std::ops::ControlFlow::Continue(())
        }
        ScriptEvent::Begin(_) => std::ops::ControlFlow::Continue(()),
    })
    .unwrap();
    assert_eq!(surgeries, 1);
    assert!(steps >= 10, "{steps} steps");
    let angles = sim.model().angles(&sim.state().x);
    let creases: Vec<f64> = sim
        .model()
        .hinges()
        .iter()
        .enumerate()
        .filter(|(_, h)| h.kind.is_crease())
        .map(|(i, _)| angles[i].to_degrees())
        .collect();
    assert!(!creases.is_empty());
    for a in creases {
        assert!((a - 150.0).abs() < 1.0, "crease at {a}°");
    }
    // Pinned region held.
    for v in sim.mesh().vertices() {
        let p = sim.mesh().uv(v);
        if p[1] <= 0.03 {
            assert_eq!(
                sim.state().x[v.idx()],
                shell_core::Vec3::new(p[0], p[1], 0.0)
            );
        }
    }
}

/// A `fold-creases` step reverses the script's first fold (fold id 0) to a mountain.
#[test]
fn a_fold_creases_step_refolds_a_scripts_crease_by_its_fold_id() {
    let text = HALF.replace(
        "[[step]]\nop = \"settle\"",
        "[[step]]\nop = \"fold-creases\"\nfolds = [0]\nangle = -120\nduration = 1.0\n\n[[step]]\nop = \"settle\"",
    );
    assert!(text.contains("fold-creases"));
    let script = parse_script(&text, "refold.toml").unwrap();
    let mut sim = build(&script).unwrap();
    apply(
        &script,
        &mut sim,
        |_, _| std::ops::ControlFlow::Continue(()),
    )
    .unwrap();
    let angles = sim.model().angles(&sim.state().x);
    let mut n = 0;
    for (i, h) in sim.model().hinges().iter().enumerate() {
        if h.kind.is_crease() {
            let a = angles[i].to_degrees();
            assert!((a + 120.0).abs() < 1.0, "crease at {a}°");
            n += 1;
        }
    }
    assert!(n > 0);
}

/// A `fold-through` step on a strip folded in half cuts one crease in each layer, at the
/// place of the fold line in 3D, with opposite signs, numbered after the first fold.
#[test]
fn a_fold_through_step_creases_both_layers_of_a_folded_strip() {
    let text = r#"
[paper]
width = 0.2
height = 0.04
material = "kami"
mesh = { edge_length = 0.005 }

[[step]]
op = "pin"
region = { min = [0.06, 0.0], max = [0.09, 0.04] }

[[step]]
op = "fold"
from = [0.1, 0.0]
to = [0.1, 0.04]
angle = 180

[[step]]
op = "settle"
duration = 0.5

[[step]]
op = "fold-through"
from = [0.15, 0.0]
to = [0.15, 0.04]
angle = 180
duration = 0.5

[[step]]
op = "settle"
duration = 0.2
"#;
    let script = parse_script(text, "through.toml").unwrap();
    let mut sim = build(&script).unwrap();
    let mut surgeries = 0;
    apply(&script, &mut sim, |_, e| {
        if let ScriptEvent::Surgery = e {
            surgeries += 1;
        }
        std::ops::ControlFlow::Continue(())
    })
    .unwrap();
    assert_eq!(surgeries, 2);
    // Fold ids 1 and 2 are the new creases: one on u = 0.15 (valley), one near u = 0.05
    // (mountain).
    let mesh = sim.mesh();
    let rest = sim.model().rest_angles();
    let mut found = std::collections::BTreeMap::new();
    for (i, h) in sim.model().hinges().iter().enumerate() {
        let Some(c) = h.kind.crease() else { continue };
        let [a, b] = [h.verts[0], h.verts[1]].map(|v| mesh.uv(v));
        let u = 0.5 * (a[0] + b[0]);
        let e = found.entry(c.fold.0).or_insert((u, u, rest[i]));
        e.0 = e.0.min(u);
        e.1 = e.1.max(u);
        assert_eq!(e.2, rest[i], "fold {} has two targets", c.fold.0);
    }
    let folds: Vec<u32> = found.keys().copied().collect();
    assert_eq!(folds, [0, 1, 2], "{found:?}");
    let pi = std::f64::consts::PI;
    let near = |k: u32, u: f64, target: f64| {
        let (lo, hi, r) = found[&k];
        (lo - u).abs() < 1e-3 && (hi - u).abs() < 1e-3 && r == target
    };
    assert!(near(0, 0.1, pi), "{found:?}");
    let (top, bottom) = if near(1, 0.15, pi) { (1, 2) } else { (2, 1) };
    assert!(near(top, 0.15, pi), "{found:?}");
    assert!(near(bottom, 0.05, -pi), "{found:?}");
}

#[test]
fn the_same_script_in_json_parses_alike() {
    let toml_script = parse_script(HALF, "half.toml").unwrap();
    let json = serde_json::to_string(&toml_script).unwrap();
    let back = parse_script(&json, "half.json").unwrap();
    assert_eq!(toml_script, back);
}

fn err(text: &str) -> String {
    parse_script(text, "s.toml").unwrap_err().to_string()
}

#[test]
fn script_errors_name_file_line_and_step() {
    let base = "[paper]\nwidth = 0.15\nheight = 0.15\n";
    // Syntax: line and column.
    let e = err("[paper]\nwidth = = 3\n");
    assert!(e.starts_with("s.toml:2:"), "{e}");
    // Unknown key.
    let e = err(&format!("{base}colour = \"red\"\n"));
    assert!(e.contains("colour") && e.starts_with("s.toml:"), "{e}");
    // Unknown op.
    let e = err(&format!("{base}\n[[step]]\nop = \"crumple\"\n"));
    assert!(e.contains("crumple"), "{e}");
    // Unknown preset names the known ones.
    let e = err("[paper]\nwidth = 0.15\nheight = 0.15\nmaterial = \"papyrus\"\n");
    assert!(
        e.contains("papyrus") && e.contains("kami") && e.starts_with("s.toml:1"),
        "{e}"
    );
    // A point off the paper: step number and line of its [[step]].
    let e = err(&format!("{base}\n[[step]]\nop = \"pin\"\nat = [[0.0, 0.0]]\n\n[[step]]\nop = \"fold\"\nfrom = [0.0, 0.0]\nto = [0.2, 0.1]\nangle = 90\n"));
    assert!(
        e.starts_with("s.toml:9: step 2:") && e.contains("(0.2, 0.1)") && e.contains("outside"),
        "{e}"
    );
    // Zero length, angle out of range, tan at 180, unknown named point.
    let fold = |body: &str| err(&format!("{base}\n[[step]]\nop = \"fold\"\n{body}\n"));
    assert!(fold("from = [0.05, 0.05]\nto = [0.05, 0.05]\nangle = 90").contains("zero length"));
    assert!(fold("from = \"bottom-left\"\nto = \"top-right\"\nangle = 200").contains("200"));
    assert!(
        fold("from = \"bottom-left\"\nto = \"top-right\"\nangle = 180\ntan = true").contains("tan")
    );
    assert!(
        fold("from = \"bottom-left\"\nto = \"upper-right\"\nangle = 90").contains("upper-right")
    );
    assert!(fold("from = \"bottom-left\"\nangle = 90").contains("needs from, to and angle"));
    // Solver.
    let e = err(&format!("{base}\n[solver]\nintegrator = \"leapfrog\"\n"));
    assert!(
        e.contains("leapfrog") && e.contains("backward-euler"),
        "{e}"
    );
    // JSON errors carry line and column too.
    let e = parse_script(
        "{\n  \"paper\": { \"width\": 0.1, \"height\": }\n}",
        "s.json",
    )
    .unwrap_err()
    .to_string();
    assert!(e.starts_with("s.json:2:"), "{e}");
}

#[test]
fn the_view_section_is_kept_as_written_in_toml_and_json() {
    let toml_text = "[paper]\nwidth = 0.1\nheight = 0.1\nmesh = \"minimal\"\n\n[view]\nfront = \"#2060c0\"\nsize = [200, 120]\nwhatever = true\n";
    let script = parse_script(toml_text, "v.toml").unwrap();
    assert_eq!(script.view["front"], "#2060c0");
    assert_eq!(script.view["size"], serde_json::json!([200, 120]));
    assert_eq!(script.view["whatever"], true);
    let json = serde_json::to_string(&script).unwrap();
    assert!(json.contains("\"view\""), "{json}");
    assert_eq!(parse_script(&json, "v.json").unwrap(), script);
    // No [view]: an empty table, left out when written.
    let bare = parse_script(
        "[paper]\nwidth = 0.1\nheight = 0.1\nmesh = \"minimal\"\n",
        "b.toml",
    )
    .unwrap();
    assert!(bare.view.is_empty());
    assert!(!serde_json::to_string(&bare).unwrap().contains("view"));
    // A view that is not a table is a syntax error of the script.
    let e = parse_script(
        "{\"paper\": {\"width\": 0.1, \"height\": 0.1}, \"view\": 3}",
        "n.json",
    )
    .unwrap_err()
    .to_string();
    assert!(e.starts_with("n.json:1:"), "{e}");
}
