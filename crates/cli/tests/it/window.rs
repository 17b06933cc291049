//! `shellfold view`: the real window under Xvfb (started here on a display of its own; the
//! test script installs it) on lavapipe, driven by input replay; picking against known
//! cameras; what happens without a display.

use std::path::{Path, PathBuf};
use std::process::Command;

use image::RgbaImage;
use shell_core::script::{apply, build, parse_script, Script};
use shellfold_cli::render::{Camera, Framing, Projection};
use shellfold_cli::view::ViewSpec;
use shellfold_cli::window::pick::{Hit, Picker};
use shellfold_cli::window::trackball::Trackball;
use shellfold_cli::window::ui::PIN_COLOR;

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("shellfold-window-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[path = "../support/xvfb.rs"]
mod xvfb;
use xvfb::Xvfb;

const SIZE: [u32; 2] = [640, 480];
const BLANK: &str = "[paper]\nwidth = 0.15\nheight = 0.15\nmaterial = \"kami\"\n";

/// The trackball the window starts with on `script`'s flat sheet.
fn start_trackball(script: &Script) -> Trackball {
    let sim = build(script).unwrap();
    let x: Vec<[f64; 3]> = sim.state().x.iter().map(|p| [p.x, p.y, p.z]).collect();
    Trackball::around(ViewSpec::default().camera(), &x, SIZE)
}

/// Where `p` is drawn, moved `inward` pixels towards `towards` (so the ray hits the sheet).
fn pixel(t: &Trackball, p: [f64; 3], towards: [f64; 3], inward: f64) -> [f64; 2] {
    let pr = t.camera.projector().unwrap();
    let a = pr.to_pixel(p).unwrap().0;
    let b = pr.to_pixel(towards).unwrap().0;
    let d = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
    [
        a[0] + inward * (b[0] - a[0]) / d,
        a[1] + inward * (b[1] - a[1]) / d,
    ]
}

fn png(path: &Path) -> RgbaImage {
    image::open(path).unwrap().to_rgba8()
}

/// Pixels that differ by more than 24 in some channel.
fn differing(a: &RgbaImage, b: &RgbaImage) -> usize {
    a.pixels()
        .zip(b.pixels())
        .filter(|(p, q)| p.0.iter().zip(q.0).any(|(x, y)| x.abs_diff(y) > 24))
        .count()
}

/// Pixels within `r` of `at` of the pin colour.
fn pin_pixels(img: &RgbaImage, at: [f64; 2], r: f64) -> usize {
    let c = PIN_COLOR.to_array();
    img.enumerate_pixels()
        .filter(|(x, y, _)| (f64::from(*x) - at[0]).hypot(f64::from(*y) - at[1]) <= r)
        .filter(|(_, _, p)| (0..3).all(|k| p.0[k].abs_diff(c[k]) <= 12))
        .count()
}

fn folded_coords(path: &Path) -> Vec<u64> {
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    doc["file_frames"][0]["vertices_coords"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|p| {
            p.as_array()
                .unwrap()
                .iter()
                .map(|c| c.as_f64().unwrap().to_bits())
        })
        .collect()
}

fn drag_turn(t: &mut Trackball, from: [f64; 2], to: [f64; 2], steps: u32) {
    let mut last = from;
    for k in 1..=steps {
        let s = f64::from(k) / f64::from(steps);
        let p = [0, 1].map(|i| from[i] + s * (to[i] - from[i]));
        t.turn(p[0] - last[0], p[1] - last[1]);
        last = p;
    }
}

#[test]
fn a_replayed_session_folds_pins_and_saves_a_script_that_run_repeats_bit_for_bit() {
    let dir = temp("session");
    let blank = parse_script(BLANK, "blank").unwrap();
    let mut t = start_trackball(&blank);
    let (from, to) = ([320.0, 240.0], [380.0, 262.0]);
    drag_turn(&mut t, from, to, 8);
    let centre = [0.075, 0.075, 0.0];
    // Just inside the corners: the ray hits the sheet, and the corner is the nearest vertex.
    let a = pixel(&t, [0.0, 0.0, 0.0], centre, 1.5);
    let b = pixel(&t, [0.15, 0.15, 0.0], centre, 1.5);
    // What the window will pick there, on the flat sheet.
    let flat = build(&blank).unwrap();
    let picker = Picker::new(
        flat.state().x.iter().map(|p| [p.x, p.y, p.z]).collect(),
        flat.mesh()
            .triangles()
            .iter()
            .map(|t| t.map(|v| v.0))
            .collect(),
        flat.mesh().uvs().to_vec(),
    )
    .unwrap();
    let pr = t.camera.projector().unwrap();
    for (px, uv) in [(a, [0.0, 0.0]), (b, [0.15, 0.15])] {
        let p = picker.pick(&pr, px[0], px[1]).unwrap();
        assert!(
            matches!(p.hit, Hit::Vertex(_)) && p.material == uv,
            "{px:?}: {p:?}"
        );
    }

    let expected_text = format!(
        "{BLANK}\n[[step]]\nop = \"fold\"\nfrom = [0.0, 0.0]\nto = [0.15, 0.15]\nangle = 120.0\nduration = 1.0\n\n\
         [[step]]\nop = \"settle\"\nduration = 5.0\n\n[[step]]\nop = \"pin\"\nat = [[0.15, 0.0]]\n"
    );
    let expected = parse_script(&expected_text, "expected").unwrap();
    // Where the pinned corner is after the fold and settle: the script without its pin.
    let mut before_pin = expected.clone();
    before_pin.steps.pop();
    let mut sim = build(&before_pin).unwrap();
    apply(&before_pin, &mut sim, |_, _| {
        std::ops::ControlFlow::Continue(())
    })
    .unwrap();
    let uv = sim.mesh().uvs();
    let corner = (0..uv.len())
        .find(|&v| (uv[v][0] - 0.15).abs() < 1e-12 && uv[v][1].abs() < 1e-12)
        .unwrap();
    let q = sim.state().x[corner];
    // Towards the middle of a face at the corner, so the click lands on the paper.
    let faces = sim.mesh().triangles();
    let face = faces
        .iter()
        .find(|f| f.iter().any(|v| v.0 as usize == corner))
        .unwrap();
    let x = &sim.state().x;
    let mid = face.iter().fold([0.0; 3], |s, v| {
        let p = x[v.0 as usize];
        [s[0] + p.x / 3.0, s[1] + p.y / 3.0, s[2] + p.z / 3.0]
    });
    let pin_at = pixel(&t, [q.x, q.y, q.z], mid, 1.5);
    let pin_drawn = t
        .camera
        .projector()
        .unwrap()
        .to_pixel([q.x, q.y, q.z])
        .unwrap()
        .0;

    let events = format!(
        "size = [{w}, {h}]\n\
         [[event]]\nkind = \"screenshot\"\npath = \"start.png\"\n\
         [[event]]\nkind = \"drag\"\nfrom = {from:?}\nto = {to:?}\n\
         [[event]]\nkind = \"screenshot\"\npath = \"turned.png\"\n\
         [[event]]\nkind = \"click\"\nat = {a:?}\n\
         [[event]]\nkind = \"click\"\nat = {b:?}\n\
         [[event]]\nkind = \"text\"\ntext = \"120\"\n\
         [[event]]\nkind = \"key\"\nkey = \"enter\"\n\
         [[event]]\nkind = \"key\"\nkey = \"s\"\n\
         [[event]]\nkind = \"key\"\nkey = \"r\"\n\
         [[event]]\nkind = \"wait\"\n\
         [[event]]\nkind = \"screenshot\"\npath = \"folded.png\"\n\
         [[event]]\nkind = \"click\"\nat = {pin_at:?}\n\
         [[event]]\nkind = \"click\"\nat = {pin_at:?}\n\
         [[event]]\nkind = \"wait\"\n\
         [[event]]\nkind = \"screenshot\"\npath = \"pinned.png\"\n\
         [[event]]\nkind = \"quit\"\n",
        w = SIZE[0],
        h = SIZE[1],
    );
    std::fs::write(dir.join("events.toml"), events).unwrap();
    let x = Xvfb::start();
    let saved = dir.join("session.toml");
    let shown = dir.join("shown.fold");
    let recorded = dir.join("session.mcap");
    let out = x.view(&[
        "--replay",
        dir.join("events.toml").to_str().unwrap(),
        "--save",
        saved.to_str().unwrap(),
        "--export",
        shown.to_str().unwrap(),
        "--record",
        recorded.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "view failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );

    let text = std::fs::read_to_string(&saved).unwrap();
    assert_eq!(
        parse_script(&text, "saved").unwrap(),
        expected,
        "saved script:\n{text}"
    );

    let run_out = dir.join("run");
    let st = Command::new(env!("CARGO_BIN_EXE_shellfold"))
        .args([
            "run",
            saved.to_str().unwrap(),
            "--out",
            run_out.to_str().unwrap(),
            "--quiet",
            "--no-png",
        ])
        .status()
        .unwrap();
    assert!(st.success());
    let ran = folded_coords(&run_out.join("session.fold"));
    assert!(!ran.is_empty());
    assert_eq!(
        ran,
        folded_coords(&shown),
        "the run's final positions differ from the window's"
    );

    let [start, turned, folded, pinned] =
        ["start", "turned", "folded", "pinned"].map(|s| png(&dir.join(format!("{s}.png"))));
    let total = (SIZE[0] * SIZE[1]) as usize;
    assert!(
        differing(&start, &turned) > total / 100,
        "turning did not change the view"
    );
    assert!(
        differing(&turned, &folded) > total / 100,
        "the fold is not visible"
    );
    assert!(
        pin_pixels(&folded, pin_drawn, 8.0) < 3,
        "a pin mark before pinning"
    );
    assert!(
        pin_pixels(&pinned, pin_drawn, 8.0) >= 12,
        "the pinned vertex is not drawn in its colour"
    );
}

/// A picker on a unit square of two triangles, (0, 1, 2) and (0, 2, 3), in the plane z = 0.
fn square() -> Picker {
    let p = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
    ];
    let uv = p.iter().map(|q| [q[0], q[1]]).collect();
    Picker::new(p, vec![[0, 1, 2], [0, 2, 3]], uv).unwrap()
}

fn top_camera(projection: Projection) -> Camera {
    Camera {
        direction: [0.0, 0.0, 1.0],
        up: [0.0, 1.0, 0.0],
        projection,
        width: 400,
        height: 400,
        margin: 0.0,
        framing: Some(Framing {
            center: [0.5, 0.5, 0.0],
            radius: 0.5_f64.sqrt(),
        }),
    }
}

#[test]
fn picking_finds_the_face_edge_and_vertex_under_known_pixels() {
    for projection in [
        Projection::Orthographic,
        Projection::Perspective { fov_y_deg: 30.0 },
    ] {
        let cam = top_camera(projection);
        let pr = cam.projector().unwrap();
        let picker = square();
        let at = |q: [f64; 3]| pr.to_pixel(q).unwrap().0;
        // Centroid of face 1 (0, 2, 3).
        let c = at([1.0 / 3.0, 2.0 / 3.0, 0.0]);
        let pick = picker.pick(&pr, c[0], c[1]).unwrap();
        assert_eq!(pick.hit, Hit::Face(1), "{projection:?}");
        assert!(
            (pick.material[0] - 1.0 / 3.0).abs() < 1e-3
                && (pick.material[1] - 2.0 / 3.0).abs() < 1e-3
        );
        // A point of the diagonal 0–2 a quarter along, 2 pixels off it.
        let d = at([0.25, 0.25, 0.0]);
        let pick = picker.pick(&pr, d[0] + 1.5, d[1] + 1.5).unwrap();
        match pick.hit {
            Hit::Edge { a, b, t } => {
                let (a, b, t) = if a == 0 { (a, b, t) } else { (b, a, 1.0 - t) };
                assert_eq!((a, b), (0, 2));
                assert!((t - 0.25).abs() < 0.02, "t = {t}");
            }
            h => panic!("{projection:?}: expected the diagonal, got {h:?}"),
        }
        // Near corner 2, inside the sheet by 4 pixels each way.
        let v = at([1.0, 1.0, 0.0]);
        let pick = picker.pick(&pr, v[0] - 4.0, v[1] + 4.0).unwrap();
        assert_eq!(pick.hit, Hit::Vertex(2));
        assert_eq!(pick.material, [1.0, 1.0]);
        // Off the sheet: nothing.
        let off = at([1.3, 0.5, 0.0]);
        assert!(picker.pick(&pr, off[0], off[1]).is_none());
        // Rays through pixels project back to those pixels.
        let r = pr.ray(123.5, 77.25);
        let q = [0, 1, 2].map(|k| r.origin[k] + 0.7 * r.dir[k]);
        let back = pr.to_pixel(q).unwrap().0;
        assert!((back[0] - 123.5).abs() < 1e-9 && (back[1] - 77.25).abs() < 1e-9);
    }
}

#[test]
fn without_a_display_the_viewer_says_so_and_exits_3() {
    let out = Command::new(env!("CARGO_BIN_EXE_shellfold"))
        .arg("view")
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(3), "{err}");
    assert!(err.contains("no display"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn without_a_graphics_adapter_the_viewer_says_so_and_exits_3() {
    let x = Xvfb::start();
    // Metal does not exist here: no adapter can draw into the window.
    let out = Command::new(env!("CARGO_BIN_EXE_shellfold"))
        .arg("view")
        .env("DISPLAY", &x.display)
        .env("WGPU_BACKEND", "metal")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(3), "{err}");
    assert!(
        err.contains("mesa-vulkan-drivers") || err.contains("cannot draw into the window"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn resizing_and_closing_mid_step_end_cleanly_and_keep_the_script() {
    let dir = temp("midstep");
    let script = dir.join("long.toml");
    std::fs::write(
        &script,
        "[paper]\nwidth = 0.15\nheight = 0.15\nmesh = { edge_length = 0.005 }\n\n\
         [[step]]\nop = \"fold\"\nfrom = \"left-mid\"\nto = \"right-mid\"\nangle = 150\nduration = 30\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("events.toml"),
        "size = [400, 300]\n[[event]]\nkind = \"key\"\nkey = \"r\"\n\
         [[event]]\nkind = \"resize\"\nsize = [500, 420]\n\
         [[event]]\nkind = \"move\"\nat = [10, 10]\n\
         [[event]]\nkind = \"quit\"\n",
    )
    .unwrap();
    let x = Xvfb::start();
    let saved = dir.join("saved.toml");
    let out = x.view(&[
        script.to_str().unwrap(),
        "--replay",
        dir.join("events.toml").to_str().unwrap(),
        "--save",
        saved.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let saved = parse_script(&std::fs::read_to_string(saved).unwrap(), "saved").unwrap();
    let given = parse_script(&std::fs::read_to_string(script).unwrap(), "given").unwrap();
    assert_eq!(saved.steps, given.steps);
}

#[test]
fn the_viewer_opens_every_asset_a_pattern_and_a_recording() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let dir = temp("assets");
    std::fs::write(
        dir.join("events.toml"),
        "size = [320, 240]\n[[event]]\nkind = \"wait\"\n[[event]]\nkind = \"screenshot\"\npath = \"shot.png\"\n[[event]]\nkind = \"quit\"\n",
    )
    .unwrap();
    let rec_dir = dir.join("run");
    let st = Command::new(env!("CARGO_BIN_EXE_shellfold"))
        .args(["run", root.join("assets").to_str().unwrap()])
        .args(["--out", rec_dir.to_str().unwrap(), "--quiet", "--no-png"])
        .status()
        .unwrap();
    assert!(st.success());
    let mut inputs: Vec<PathBuf> = std::fs::read_dir(root.join("assets"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    let scripts = inputs.len();
    inputs.sort();
    inputs.push(root.join("assets/patterns/origami-simulator/bird-base.fold"));
    let mut recordings: Vec<PathBuf> = std::fs::read_dir(&rec_dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "mcap"))
        .collect();
    recordings.sort();
    assert_eq!(recordings.len(), scripts, "one recording per asset");
    inputs.extend(recordings);
    let x = Xvfb::start();
    for input in &inputs {
        let shot = dir.join("shot.png");
        let _ = std::fs::remove_file(&shot);
        let out = x.view(&[
            input.to_str().unwrap(),
            "--replay",
            dir.join("events.toml").to_str().unwrap(),
        ]);
        assert!(
            out.status.success(),
            "{}: {}",
            input.display(),
            String::from_utf8_lossy(&out.stderr)
        );
        let img = png(&shot);
        let background = *img.get_pixel(img.width() - 1, img.height() - 1);
        let drawn = img.pixels().filter(|p| **p != background).count();
        assert!(
            drawn > 2000,
            "{}: the sheet is not drawn ({drawn} pixels)",
            input.display()
        );
    }
}

#[test]
fn a_session_records_free_running_exactly_and_undo_goes_back_to_before_the_last_fold() {
    use shellfold_cli::window::session::Session;
    let script = parse_script(
        "[paper]\nwidth = 0.1\nheight = 0.1\nmesh = { edge_length = 0.01 }\n",
        "sheet",
    )
    .unwrap();
    let base = script.clone();
    let mut s = Session::new(script, Box::new(move || build(&base))).unwrap();
    let fold = |angle: f64| {
        parse_script(
            &format!(
                "[paper]\nwidth = 0.1\nheight = 0.1\n[[step]]\nop = \"fold\"\nfrom = \"left-mid\"\nto = \"right-mid\"\nangle = {angle}\nduration = 0.2\n"
            ),
            "fold",
        )
        .unwrap()
        .steps
        .remove(0)
    };
    for _ in 0..3 {
        s.advance().unwrap();
    }
    s.push(fold(90.0)).unwrap();
    while s.queued() > 0 {
        s.advance().unwrap();
    }
    s.advance().unwrap();
    let after_first: Vec<[f64; 3]> = s.sim().state().x.iter().map(|p| [p.x, p.y, p.z]).collect();
    let recorded = s.script();
    s.push(fold(-60.0)).unwrap();
    s.advance().unwrap();
    assert!(s.can_undo());
    assert!(s.undo_fold().unwrap());
    // The second fold is gone; the state just before it is back (the free step after the
    // first fold stays: it came before the fold undone).
    assert_eq!(s.script(), recorded);
    let back: Vec<[f64; 3]> = s.sim().state().x.iter().map(|p| [p.x, p.y, p.z]).collect();
    assert_eq!(back, after_first);
    // Running the recorded script gives the same bits.
    let mut sim = build(&recorded).unwrap();
    apply(&recorded, &mut sim, |_, _| {
        std::ops::ControlFlow::Continue(())
    })
    .unwrap();
    let ran: Vec<[f64; 3]> = sim.state().x.iter().map(|p| [p.x, p.y, p.z]).collect();
    assert_eq!(ran, after_first);
    let text = shellfold_cli::window::save::script_text(&recorded).unwrap();
    assert!(
        text.contains("steps = 3") && text.contains("steps = 1"),
        "{text}"
    );
    assert_eq!(parse_script(&text, "saved").unwrap(), recorded);
}

#[test]
fn a_recording_plays_back_to_its_last_frame_with_the_topology_it_had() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let dir = temp("playback");
    let st = Command::new(env!("CARGO_BIN_EXE_shellfold"))
        .args([
            "run",
            root.join("assets/valley-fold-in-half.toml")
                .to_str()
                .unwrap(),
        ])
        .args(["--out", dir.to_str().unwrap(), "--quiet", "--no-png"])
        .status()
        .unwrap();
    assert!(st.success());
    std::fs::write(
        dir.join("events.toml"),
        "size = [400, 300]\n[[event]]\nkind = \"screenshot\"\npath = \"first.png\"\n\
         [[event]]\nkind = \"key\"\nkey = \"space\"\n[[event]]\nkind = \"wait\"\n\
         [[event]]\nkind = \"screenshot\"\npath = \"last.png\"\n[[event]]\nkind = \"quit\"\n",
    )
    .unwrap();
    let rec = dir.join("valley-fold-in-half.mcap");
    let recorded = shellfold_cli::record::Recorded::read(&rec).unwrap();
    assert!(
        recorded.topologies.len() >= 2,
        "the recording must change topology (its fold's cut)"
    );
    let x = Xvfb::start();
    let out = x.view(&[
        rec.to_str().unwrap(),
        "--replay",
        dir.join("events.toml").to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (first, last) = (png(&dir.join("first.png")), png(&dir.join("last.png")));
    assert!(
        differing(&first, &last) > 400 * 300 / 100,
        "playback did not reach the folded frames"
    );
    // Paper of either side is warm (its red above its blue: the orange front, the cream back
    // also where shaded); the background and the panels are grey or bluish.
    assert!(
        last.pixels()
            .filter(|p| u16::from(p.0[0]) >= u16::from(p.0[2]) + 8)
            .count()
            > 200,
        "no paper in the last frame"
    );
}
