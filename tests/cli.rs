//! The `shellfold` command line end to end, through the same `run` the binary calls.

use std::path::PathBuf;

use crate::common;

/// Origami Simulator's crease patterns, kept in the repository.
fn patterns() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../assets/patterns/origami-simulator")
}

fn run(args: &[&str]) -> (u8, String, String) {
    let mut out = Vec::new();
    let mut err = Vec::new();
    let mut all = vec!["shellfold"];
    all.extend_from_slice(args);
    let code = shellfold_cli::run(all, &mut out, &mut err);
    (
        code,
        String::from_utf8(out).unwrap(),
        String::from_utf8(err).unwrap(),
    )
}

#[test]
fn inspect_reads_the_real_crane_pattern() {
    let crane = patterns().join("traditional-crane.fold");
    let (code, out, err) = run(&["inspect", crane.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("vertices 60, edges 163"), "{out}");
    assert!(out.contains("64 mountain, 47 valley, 10 flat"), "{out}");
    assert!(out.contains("14 boundary"), "{out}");
    assert!(out.contains("mesh valid: yes"), "{out}");
}

#[test]
fn inspect_errors_name_the_file_and_exit_2() {
    let dir = std::env::temp_dir().join(format!("shellfold-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.fold");
    std::fs::write(
        &bad,
        "{\n  \"file_spec\": 1.1,\n  \"vertices_coords\": [[0, 0], [1, 0]\n}\n",
    )
    .unwrap();
    let (code, _, err) = run(&["inspect", bad.to_str().unwrap()]);
    assert_eq!(code, shellfold_cli::EXIT_BAD_INPUT);
    assert!(err.contains("bad.fold") && err.contains("line"), "{err}");
    let missing = dir.join("missing.fold");
    let (code, _, err) = run(&["inspect", missing.to_str().unwrap()]);
    assert_eq!(code, shellfold_cli::EXIT_BAD_INPUT);
    assert!(err.contains("missing.fold"), "{err}");
    let (code, _, err) = run(&["frobnicate"]);
    assert_eq!(code, shellfold_cli::EXIT_BAD_INPUT);
    assert!(err.contains("frobnicate"), "{err}");
}

#[test]
fn sheet_writes_a_fold_file_that_inspect_reads_back() {
    let dir = std::env::temp_dir().join(format!("shellfold-sheet-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("sheet.fold");
    let (code, out, err) = run(&[
        "sheet",
        "--width",
        "0.15",
        "--height",
        "0.1",
        "--edge-length",
        "0.01",
        "--out",
        f.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("wrote"));
    let (code, out, err) = run(&["inspect", f.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("mesh valid: yes"), "{out}");
    assert!(out.contains("sheet area 0.015000"), "{out}");
    let (code, _, err) = run(&[
        "sheet",
        "--width",
        "-1",
        "--height",
        "0.1",
        "--out",
        f.to_str().unwrap(),
    ]);
    assert_eq!(code, shellfold_cli::EXIT_BAD_INPUT);
    assert!(err.contains("-1"), "{err}");
}

#[test]
fn check_cuts_the_creases_of_an_asset_script() {
    let script =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/valley-fold-in-half.toml");
    let (code, out, err) = run(&["check", script.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("1 creases in 1 fold steps"), "{out}");
    assert!(out.contains("valid: yes"), "{out}");
}

#[test]
fn check_reports_script_errors_with_file_line_and_step() {
    let dir = std::env::temp_dir().join(format!("shellfold-check-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "[paper]\nwidth = 0.15\nheight = 0.15\n\n[[step]]\nop = \"fold\"\nfrom = [0, 0]\nto = [0.3, 0.15]\nangle = 90\n").unwrap();
    let (code, _, err) = run(&["check", bad.to_str().unwrap()]);
    assert_eq!(code, shellfold_cli::EXIT_BAD_INPUT);
    assert!(
        err.contains("bad.toml:5: step 1:") && err.contains("(0.3, 0.15)"),
        "{err}"
    );
}

#[test]
fn run_folds_an_asset_and_writes_obj_and_fold() {
    let script =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/valley-fold-in-half.toml");
    let dir = std::env::temp_dir().join(format!("shellfold-run-{}", std::process::id()));
    let (code, out, err) = run(&[
        "run",
        script.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("wrote"), "{out}");
    let obj = std::fs::read_to_string(dir.join("valley-fold-in-half.obj")).unwrap();
    assert!(obj.lines().filter(|l| l.starts_with("f ")).count() > 100);
    assert!(!obj.contains("NaN"));
    // The folded frame: every crease short of its 180° target by less than 3° (FOLD edge i
    // is mesh edge i): contact stops it where the layers touch (`tests/assets.rs`).
    let fold =
        fold_mesh::fold_format::read_fold_file(dir.join("valley-fold-in-half.fold")).unwrap();
    fold.mesh.validate().unwrap();
    let (_, edges) = common::read_result(&dir.join("valley-fold-in-half.fold"));
    let mut n = 0;
    for e in common::creases(&edges) {
        assert_eq!(e.kind, "V");
        assert!(
            e.target == 180.0 && (0.0..3.0).contains(&(e.target - e.measured)),
            "{}° vs {}°",
            e.measured,
            e.target
        );
        n += 1;
    }
    assert!(n >= 10);
}

#[test]
fn a_diverging_run_exits_1_and_keeps_the_last_good_state() {
    let dir = std::env::temp_dir().join(format!("shellfold-diverge-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let script = dir.join("explicit.toml");
    std::fs::write(
        &script,
        "[paper]\nwidth = 0.1\nheight = 0.1\nmesh = { edge_length = 0.01 }\n\n[solver]\nintegrator = \"explicit-euler\"\ndt = 0.0166667\n\n[[step]]\nop = \"fold\"\nfrom = \"left-mid\"\nto = \"right-mid\"\nangle = 90\nduration = 0.5\n",
    )
    .unwrap();
    let (code, _, err) = run(&[
        "run",
        script.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(code, shellfold_cli::EXIT_FAILED, "{err}");
    assert!(err.contains("step 1") && err.contains("diverged"), "{err}");
    let obj = std::fs::read_to_string(dir.join("explicit.obj")).unwrap();
    assert!(!obj.contains("NaN") && !obj.contains("inf"));
    // The recording so far is a finished, readable MCAP.
    let bytes = std::fs::read(dir.join("explicit.mcap")).unwrap();
    let mut n = 0;
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        m.unwrap();
        n += 1;
    }
    assert!(n >= 2, "{n} messages");
}

#[test]
fn run_records_a_valid_mcap_and_reruns_byte_identically() {
    use prost::Message as _;
    let script =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/valley-fold-in-half.toml");
    let dirs: Vec<_> = (0..2)
        .map(|k| std::env::temp_dir().join(format!("shellfold-mcap-{}-{k}", std::process::id())))
        .collect();
    for d in &dirs {
        let (code, _, err) = run(&[
            "run",
            script.to_str().unwrap(),
            "--out",
            d.to_str().unwrap(),
            "--fps",
            "10",
            "-q",
        ]);
        assert_eq!(code, 0, "{err}");
    }
    let bytes = std::fs::read(dirs[0].join("valley-fold-in-half.mcap")).unwrap();
    assert_eq!(
        bytes,
        std::fs::read(dirs[1].join("valley-fold-in-half.mcap")).unwrap(),
        "re-run differs"
    );
    let mut count = std::collections::BTreeMap::<String, usize>::new();
    let mut last_time = 0u64;
    let mut vertices = 0;
    for msg in mcap::MessageStream::new(&bytes).unwrap() {
        let msg = msg.unwrap();
        *count.entry(msg.channel.topic.clone()).or_default() += 1;
        assert_eq!(msg.channel.message_encoding, "protobuf");
        assert!(msg.log_time >= last_time || msg.channel.topic == "/sim/topology");
        last_time = last_time.max(msg.log_time);
        match msg.channel.topic.as_str() {
            "/sim/state" => {
                let s = shellfold_cli::record::messages::State::decode(&*msg.data).unwrap();
                assert!(s.positions.iter().all(|p| p.is_finite()));
                vertices = s.positions.len() / 3;
            }
            "/viz/paper" => {
                let u = shellfold_cli::record::messages::SceneUpdate::decode(&*msg.data).unwrap();
                assert_eq!(u.entities[0].triangles[0].points.len() % 3, 0);
            }
            "/sim/topology" => {
                let t = shellfold_cli::record::messages::Topology::decode(&*msg.data).unwrap();
                assert_eq!(t.triangles.len() % 3, 0);
                assert_eq!(t.edge_kinds.len() * 2, t.edges.len());
            }
            _ => {}
        }
    }
    // 3 s at 10 frames per second plus the first frame; topology at the start and after the fold.
    assert_eq!(count["/sim/state"], 31, "{count:?}");
    assert_eq!(count["/viz/paper"], 31);
    assert_eq!(count["/viz/creases"], 31);
    assert_eq!(count["/sim/edges"], 31);
    assert_eq!(count["/sim/diagnostics"], 30);
    assert_eq!(count["/sim/topology"], 2);
    assert!(vertices > 300);
    assert_eq!(last_time, 3_000_000_000);
}

#[test]
fn crease_writes_the_flat_pattern_of_a_script() {
    let script =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/valley-fold-in-half.toml");
    let dir = std::env::temp_dir().join(format!("shellfold-crease-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("half.fold");
    let (code, out, err) = run(&[
        "crease",
        script.to_str().unwrap(),
        "--out",
        f.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("crease edges"), "{out}");
    let pat = fold_mesh::fold_format::read_fold_file(&f).unwrap();
    pat.mesh.validate().unwrap();
    let valleys: Vec<f64> = pat
        .mesh
        .edges()
        .filter_map(|e| pat.mesh.edge_kind(e).crease().map(|c| c.angle_deg))
        .collect();
    assert!(
        valleys.len() >= 10 && valleys.iter().all(|&a| a == 180.0),
        "{valleys:?}"
    );
    // The crease line lies on y = 0.075 of the flat sheet.
    for e in pat.mesh.edges() {
        if pat.mesh.edge_kind(e).is_crease() {
            for v in pat.mesh.edge_vertices(e) {
                assert!((pat.mesh.uv(v)[1] - 0.075).abs() < 1e-12);
            }
        }
    }
}

/// A fresh temporary directory for one test.
fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("shellfold-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

const PAPER: &str = "[paper]\nwidth = 0.1\nheight = 0.1\nmesh = \"minimal\"\n";

#[test]
fn every_script_error_names_its_place_exits_2_and_writes_nothing() {
    let dir = temp("errors");
    // (file, text, what the message must contain)
    let cases: &[(&str, String, &[&str])] = &[
        (
            "outside.toml",
            format!("{PAPER}\n[[step]]\nop = \"fold\"\nfrom = [0, 0]\nto = [0.2, 0.1]\nangle = 90\n"),
            &["outside.toml:6:", "step 1", "(0.2, 0.1)", "outside"],
        ),
        (
            "zero.toml",
            format!("{PAPER}\n[[step]]\nop = \"fold\"\nfrom = [0.05, 0.05]\nto = [0.05, 0.05]\nangle = 90\n"),
            &["zero.toml:6:", "step 1", "zero length"],
        ),
        (
            "angle.toml",
            format!("{PAPER}\n[[step]]\nop = \"pin\"\nat = [\"center\"]\n\n[[step]]\nop = \"fold\"\nfrom = \"left-mid\"\nto = \"right-mid\"\nangle = 190\n"),
            &["angle.toml:10:", "step 2", "190"],
        ),
        (
            "preset.toml",
            "[paper]\nwidth = 0.1\nheight = 0.1\nmaterial = \"tissue\"\n".to_string(),
            &["preset.toml:1:", "tissue"],
        ),
        (
            "op.toml",
            format!("{PAPER}\n[[step]]\nop = \"crumple\"\n"),
            &["op.toml:7:", "crumple"],
        ),
        (
            "key.toml",
            format!("{PAPER}colour = \"red\"\n"),
            &["key.toml:5:", "colour"],
        ),
        (
            "path.toml",
            format!("{PAPER}\n[solver]\nmax_angle_step = -1\n"),
            &["path.toml:6:", "max_angle_step -1"],
        ),
        (
            "barrier.toml",
            format!("{PAPER}\n[contact]\nbarrier_distance = 1.5\n"),
            &["barrier.toml:6:", "contact: barrier_distance 1.5"],
        ),
        (
            "barrier0.toml",
            format!("{PAPER}\n[contact]\nbarrier_distance = 0\n"),
            &["barrier0.toml:6:", "barrier_distance 0"],
        ),
        (
            "stiff.toml",
            format!("{PAPER}\n[contact]\nstiffness = -1\n"),
            &["stiff.toml:6:", "stiffness -1"],
        ),
        (
            "explicit.toml",
            format!("{PAPER}\n[solver]\nintegrator = \"explicit-euler\"\n\n[contact]\nenabled = true\n"),
            &["explicit.toml:9:", "contact needs an implicit integrator"],
        ),
        (
            "through.toml",
            format!("{PAPER}\n[[step]]\nop = \"fold-through\"\nfrom = [0.05, 0]\nto = [0.05, 0.3]\nangle = 90\n"),
            &["through.toml:6:", "step 1", "(0.05, 0.3)", "outside"],
        ),
        (
            "through0.toml",
            format!("{PAPER}\n[[step]]\nop = \"fold-through\"\nfrom = \"center\"\nto = \"center\"\nangle = 90\n"),
            &["through0.toml:6:", "step 1", "zero length"],
        ),
        (
            "sequence.toml",
            format!("{PAPER}\n[[step]]\nop = \"fold-creases\"\nfolds = [0]\nangles = [90, 45]\n"),
            &["sequence.toml:6:", "step 1", "2 angles for 1 folds"],
        ),
        (
            "bending.toml",
            "[paper]\nwidth = 0.1\nheight = 0.1\nbending = \"plate\"\n".to_string(),
            &["bending.toml:1:", "bending: unknown bending model \"plate\"; choices: hinge, midedge"],
        ),
        (
            "thick.toml",
            "[paper]\nwidth = 0.1\nheight = 0.1\nmaterial = { youngs_modulus = 4e9, poisson = 0.3, thickness = 0.0, density = 800 }\n".to_string(),
            &["thick.toml:1:", "thickness t = 0"],
        ),
        (
            "friction.toml",
            format!("{PAPER}\n[contact]\nfriction = -0.2\n"),
            &["friction.toml:6:", "friction -0.2"],
        ),
        (
            "contactkey.toml",
            format!("{PAPER}\n[contact]\nrestitution = 0.3\n"),
            &["contactkey.toml:", "restitution"],
        ),
        (
            "syntax.json",
            "{ \"paper\": { \"width\": 0.1, \"height\": 0.1 }, \"step\": [ { \"op\": \"fold\" ] }"
                .to_string(),
            &["syntax.json:1:"],
        ),
    ];
    for (file, text, needles) in cases {
        let path = dir.join(file);
        std::fs::write(&path, text).unwrap();
        let out = dir.join(format!("out-{file}"));
        let (code, _, err) = run(&[
            "run",
            path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, shellfold_cli::EXIT_BAD_INPUT, "{file}: {err}");
        for n in *needles {
            assert!(err.contains(n), "{file}: {n:?} not in {err:?}");
        }
        assert!(!out.exists(), "{file}: wrote {}", out.display());
    }
}

#[test]
fn a_batch_runs_every_script_reports_each_and_one_failure_does_not_stop_the_others() {
    let dir = temp("batch");
    let inputs = dir.join("in");
    std::fs::create_dir_all(&inputs).unwrap();
    let ok = |angle: i32| {
        format!("{PAPER}\n[solver]\nintegrator = \"quasi-static\"\ndt = 0.25\n\n[[step]]\nop = \"pin\"\nat = [\"bottom-left\", \"bottom-right\"]\n\n[[step]]\nop = \"fold\"\nfrom = \"left-mid\"\nto = \"right-mid\"\nangle = {angle}\nduration = 0.5\n")
    };
    std::fs::write(inputs.join("a.toml"), ok(60)).unwrap();
    std::fs::write(inputs.join("b.toml"), ok(-60)).unwrap();
    std::fs::write(
        inputs.join("c.toml"),
        format!("{PAPER}\n[[step]]\nop = \"fold\"\nfrom = [0, 0]\nto = [0.5, 0]\nangle = 10\n"),
    )
    .unwrap();
    std::fs::write(inputs.join("notes.txt"), "not a script").unwrap();
    let out = dir.join("out");
    let (code, stdout, err) = run(&[
        "run",
        inputs.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--jobs",
        "2",
    ]);
    assert_eq!(code, shellfold_cli::EXIT_BAD_INPUT, "{err}");
    assert!(err.contains("c.toml:6: step 1"), "{err}");
    for stem in ["a", "b"] {
        for ext in ["mcap", "obj", "fold"] {
            assert!(out.join(format!("{stem}.{ext}")).is_file(), "{stem}.{ext}");
        }
    }
    assert!(!out.join("c.mcap").exists());
    // The summary table: a row per script with status, wall time, steps and energy.
    let table: Vec<&str> = stdout
        .lines()
        .skip_while(|l| !l.starts_with("script"))
        .collect();
    assert!(
        table[0].contains("status") && table[0].contains("energy"),
        "{stdout}"
    );
    assert!(
        table
            .iter()
            .any(|l| l.contains("a.toml") && l.contains(" ok ")),
        "{stdout}"
    );
    assert!(
        table
            .iter()
            .any(|l| l.contains("c.toml") && l.contains("bad input")),
        "{stdout}"
    );
    assert!(stdout.contains("2 of 3 succeeded"), "{stdout}");
    // A batch gives the same files as running each alone.
    let alone = dir.join("alone");
    let (code, _, err) = run(&[
        "run",
        inputs.join("a.toml").to_str().unwrap(),
        "--out",
        alone.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(
        std::fs::read(alone.join("a.mcap")).unwrap(),
        std::fs::read(out.join("a.mcap")).unwrap()
    );
    // Two inputs that would write the same outputs are refused before anything runs.
    let other = dir.join("other");
    std::fs::create_dir_all(&other).unwrap();
    std::fs::write(other.join("a.toml"), ok(30)).unwrap();
    let (code, _, err) = run(&[
        "run",
        inputs.join("a.toml").to_str().unwrap(),
        other.join("a.toml").to_str().unwrap(),
        "--out",
        dir.join("clash").to_str().unwrap(),
    ]);
    assert_eq!(code, shellfold_cli::EXIT_BAD_INPUT);
    assert!(err.contains("same output files"), "{err}");
    assert!(!dir.join("clash").exists());
}

#[test]
fn a_fold_pattern_runs_with_all_creases_together_at_the_fold_percent() {
    let bird = patterns().join("bird-base.fold");
    let dir = temp("pattern");
    let (code, out, err) = run(&[
        "run",
        bird.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
        "--fold-percent",
        "25",
        "--size",
        "0.1",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("bird-base.fold: ok"), "{out}");
    let (doc, edges) = common::read_result(&dir.join("bird-base.fold"));
    // The sheet is 0.1 m on its longer side, from the origin.
    let xs: Vec<f64> = doc["vertices_coords"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p[0].as_f64().unwrap())
        .collect();
    let (lo, hi) = xs
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
    assert!(
        lo.abs() < 1e-9 && (hi - 0.1).abs() < 1e-9,
        "x from {lo} to {hi}"
    );
    // The bird base is not rigidly foldable, so at 25 % the creases share the fold
    // unevenly; each still folds the way its assignment says.
    let mut n = 0;
    for e in common::creases(&edges) {
        let (a, t) = (e.measured, e.target);
        assert!(a * t > 0.0 && a.abs() < 0.5 * t.abs(), "{a}° for {t}°");
        n += 1;
    }
    assert!(n >= 12, "{n} creases");
    // A single crease (no vertex to share it with) goes exactly to the percentage, and a
    // pattern in centimetres keeps its size.
    let one = dir.join("one-crease.fold");
    std::fs::write(
        &one,
        r#"{"file_spec": 1.1, "frame_unit": "cm",
            "vertices_coords": [[0,0],[5,0],[10,0],[10,10],[5,10],[0,10]],
            "edges_vertices": [[0,1],[1,2],[2,3],[3,4],[4,5],[5,0],[1,4],[0,4],[1,3]],
            "edges_assignment": ["B","B","B","B","B","B","V","F","F"],
            "faces_vertices": [[0,1,4],[0,4,5],[1,2,3],[1,3,4]]}"#,
    )
    .unwrap();
    let (code, _, err) = run(&[
        "run",
        one.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
        "--fold-percent",
        "50",
        "-q",
    ]);
    assert_eq!(code, 0, "{err}");
    let (doc, edges) = common::read_result(&dir.join("one-crease.fold"));
    let v: Vec<f64> = common::creases(&edges).map(|e| e.measured).collect();
    assert_eq!(v.len(), 1);
    assert!((v[0] - 90.0).abs() < 0.05, "{v:?}");
    let x_max = doc["vertices_coords"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p[0].as_f64().unwrap())
        .fold(0.0, f64::max);
    assert!((x_max - 0.1).abs() < 1e-12, "{x_max}");
    let (code, _, err) = run(&[
        "run",
        bird.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
        "--fold-percent",
        "120",
    ]);
    assert_eq!(code, shellfold_cli::EXIT_BAD_INPUT);
    assert!(
        err.contains("bird-base.fold") && err.contains("120"),
        "{err}"
    );
}

/// A strip of three panels with a valley (edge 8) and a mountain (edge 9) crease.
const STRIP: &str = r#""file_spec": 1.1,
    "vertices_coords": [[0,0],[1,0],[2,0],[3,0],[0,1],[1,1],[2,1],[3,1]],
    "edges_vertices": [[0,1],[1,2],[2,3],[3,7],[7,6],[6,5],[5,4],[4,0],[1,5],[2,6]],
    "edges_assignment": ["B","B","B","B","B","B","B","B","V","M"],
    "faces_vertices": [[0,1,5,4],[1,2,6,5],[2,3,7,6]]"#;

/// Measured angle of every crease edge of a result FOLD by its fold id (the input's edge).
fn measured_by_fold(doc: &serde_json::Value) -> std::collections::BTreeMap<u64, Vec<f64>> {
    let folds = doc["shellfold:edges_fold"].as_array().unwrap();
    let angles = doc["file_frames"][0]["edges_foldAngle"].as_array().unwrap();
    let mut out: std::collections::BTreeMap<u64, Vec<f64>> = Default::default();
    for (f, a) in folds.iter().zip(angles) {
        if let Some(f) = f.as_u64() {
            out.entry(f).or_default().push(a.as_f64().unwrap());
        }
    }
    out
}

#[test]
fn a_fold_pattern_with_a_sequence_folds_it_step_by_step() {
    let dir = temp("sequence");
    let inputs = dir.join("in");
    std::fs::create_dir_all(&inputs).unwrap();
    let f = inputs.join("strip.fold");
    // Valley to 90°, then the mountain to −90°, then the valley reversed to −45°.
    std::fs::write(
        &f,
        format!(
            r#"{{{STRIP}, "shellfold:sequence": [
                {{"edges": [8], "angle": 90, "duration": 0.5}},
                {{"edges": [9], "duration": 0.5, "percent": 50}},
                {{"edges": [8, 9], "angles": [-45, -90], "duration": 0.5}}]}}"#
        ),
    )
    .unwrap();
    let (code, out, err) = run(&["run", f.to_str().unwrap(), "--out", dir.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("strip.fold: ok"), "{out}");
    let (doc, _) = common::read_result(&dir.join("strip.fold"));
    let got = measured_by_fold(&doc);
    for (fold, want) in [(8, -45.0), (9, -90.0)] {
        let a = &got[&fold];
        assert!(!a.is_empty());
        for v in a {
            assert!((v - want).abs() < 0.5, "fold {fold}: {v}° for {want}°");
        }
    }
    // Bad sequences name the step and exit 2, writing nothing.
    let cases = [
        (
            r#"[{"edges": [3], "angle": 90}]"#,
            "shellfold:sequence[0]: edge 3 is not a crease",
        ),
        (
            r#"[{"edges": [8]}, {"edges": [8], "angles": [1, 2]}]"#,
            "shellfold:sequence[1]: fold-creases has 2 angles for 1 folds",
        ),
        (
            r#"[{"edges": [8], "angle": 200}]"#,
            "shellfold:sequence[0]: fold 8: angle 200",
        ),
        (
            r#"[{"edges": [8], "turn": 1}]"#,
            "shellfold:sequence[0]: unknown field `turn`",
        ),
        (r#"[]"#, "shellfold:sequence must be a non-empty list"),
    ];
    for (k, (seq, needle)) in cases.iter().enumerate() {
        let bad = inputs.join(format!("bad{k}.fold"));
        std::fs::write(&bad, format!(r#"{{{STRIP}, "shellfold:sequence": {seq}}}"#)).unwrap();
        let out_dir = dir.join(format!("out{k}"));
        let (code, _, err) = run(&[
            "run",
            bad.to_str().unwrap(),
            "--out",
            out_dir.to_str().unwrap(),
        ]);
        assert_eq!(code, shellfold_cli::EXIT_BAD_INPUT, "{seq}: {err}");
        assert!(
            err.contains(&format!("bad{k}.fold")) && err.contains(needle),
            "{seq}: {err}"
        );
        assert!(
            !out_dir.join(format!("bad{k}.fold")).exists(),
            "{seq}: wrote a result"
        );
    }
    let (code, _, err) = run(&[
        "run",
        f.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
        "--fold-percent",
        "50",
    ]);
    assert_eq!(code, shellfold_cli::EXIT_BAD_INPUT);
    assert!(err.contains("shellfold:sequence"), "{err}");
}

/// A PNG's width and height, from its header.
fn png_size(path: &std::path::Path) -> (u32, u32) {
    let b = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(
        &b[..8],
        b"\x89PNG\r\n\x1a\n",
        "{} is not a PNG",
        path.display()
    );
    let be = |i: usize| u32::from_be_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]);
    (be(16), be(20))
}

#[test]
fn run_renders_the_final_state_stills_and_an_animation_and_render_reads_the_recording() {
    let dir = temp("images");
    let script = dir.join("half.toml");
    std::fs::write(
        &script,
        format!("{PAPER}\n[solver]\nintegrator = \"quasi-static\"\ndt = 0.25\n\n[[step]]\nop = \"pin\"\nat = [\"bottom-left\", \"bottom-right\"]\n\n[[step]]\nop = \"fold\"\nfrom = \"left-mid\"\nto = \"right-mid\"\nangle = 120\nduration = 1\n\n[view]\nfront = \"#2060c0\"\nsize = [200, 120]\n"),
    )
    .unwrap();
    let out = dir.join("out");
    let (code, stdout, err) = run(&[
        "run",
        script.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--frames",
        "3",
        "--animation",
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(png_size(&out.join("half.png")), (200, 120));
    for k in 0..3 {
        assert_eq!(
            png_size(&out.join(format!("half-frame-{k:03}.png"))),
            (200, 120)
        );
    }
    assert!(!out.join("half-frame-003.png").exists());
    let gif = std::fs::read(out.join("half.gif")).unwrap();
    assert_eq!(&gif[..6], b"GIF89a");
    assert!(
        stdout.contains("half.png") && stdout.contains("half.gif"),
        "{stdout}"
    );
    // The last still is the final state: the same image as the PNG.
    assert_eq!(
        std::fs::read(out.join("half-frame-002.png")).unwrap(),
        std::fs::read(out.join("half.png")).unwrap()
    );
    // `render` draws the recording's last frame the same way, with the recorded [view].
    let again = dir.join("again.png");
    let (code, stdout, err) = run(&[
        "render",
        out.join("half.mcap").to_str().unwrap(),
        "--out",
        again.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("t = 1.0000 s"), "{stdout}");
    assert_eq!(
        std::fs::read(&again).unwrap(),
        std::fs::read(out.join("half.png")).unwrap()
    );
    // An earlier time gives another frame; a missing file is bad input.
    let (code, stdout, err) = run(&[
        "render",
        out.join("half.mcap").to_str().unwrap(),
        "--at",
        "0.3",
        "--out",
        again.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("t = 0.2500 s"), "{stdout}");
    let (code, _, err) = run(&[
        "render",
        dir.join("nope.mcap").to_str().unwrap(),
        "--out",
        again.to_str().unwrap(),
    ]);
    assert_eq!(code, shellfold_cli::EXIT_BAD_INPUT);
    assert!(err.contains("nope.mcap"), "{err}");
    // --no-png: no image at all.
    let bare = dir.join("bare");
    let (code, _, err) = run(&[
        "run",
        script.to_str().unwrap(),
        "--out",
        bare.to_str().unwrap(),
        "--no-png",
        "-q",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(!bare.join("half.png").exists() && bare.join("half.mcap").exists());
}

#[test]
fn crease_draws_the_pattern_as_a_diagram() {
    let script =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/waterbomb-base.toml");
    let dir = temp("diagram");
    let png = dir.join("wb.png");
    let (code, out, err) = run(&[
        "crease",
        script.to_str().unwrap(),
        "--png",
        png.to_str().unwrap(),
        "--size",
        "300",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("wb.png"), "{out}");
    assert_eq!(png_size(&png), (300, 300));
    let (code, _, err) = run(&["crease", script.to_str().unwrap()]);
    assert_eq!(code, shellfold_cli::EXIT_BAD_INPUT);
    assert!(err.contains("--out") || err.contains("--png"), "{err}");
}

#[test]
fn an_svg_crease_pattern_runs_and_inspects_like_its_fold_file() {
    // Origami Simulator's bird base and crane, as drawn and as its own FOLD exports: as many
    // vertices, edges and creases of each assignment.
    let counts = |out: &str| -> Vec<String> {
        out.lines()
            .filter(|l| l.contains("vertices ") || l.contains("creases:"))
            .map(|l| l.split(" (source").next().unwrap_or(l).trim().to_string())
            .collect()
    };
    for name in ["bird-base", "traditional-crane"] {
        let (code, svg_out, err) = run(&[
            "inspect",
            patterns().join(format!("{name}.svg")).to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{err}");
        assert!(svg_out.contains("mesh valid: yes"), "{svg_out}");
        let (code, fold_out, err) = run(&[
            "inspect",
            patterns().join(format!("{name}.fold")).to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{err}");
        assert_eq!(counts(&svg_out), counts(&fold_out), "{name}");
        assert_eq!(counts(&svg_out).len(), 2, "{svg_out}");
    }

    // A valley at half opacity folds to 90°.
    let dir = temp("svg");
    let one = dir.join("one-valley.svg");
    std::fs::write(
        &one,
        r##"<svg xmlns="http://www.w3.org/2000/svg">
<rect x="0" y="0" width="200" height="100" fill="none" stroke="#000000"/>
<line x1="100" y1="0" x2="100" y2="100" stroke="#0000ff" stroke-opacity="0.5"/>
</svg>"##,
    )
    .unwrap();
    let out_dir = dir.join("out");
    let (code, out, err) = run(&[
        "run",
        one.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
        "--no-png",
        "--size",
        "0.2",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("one-valley.svg: ok"), "{out}");
    let (_, edges) = common::read_result(&out_dir.join("one-valley.fold"));
    let v: Vec<(f64, f64)> = common::creases(&edges)
        .map(|e| (e.target, e.measured))
        .collect();
    assert!(!v.is_empty());
    for (t, m) in v {
        assert_eq!(t, 90.0);
        assert!((m - 90.0).abs() < 0.1, "{m}° for 90°");
    }

    // A stroke outside the conventions: exit 2 naming the file, line and element, and
    // nothing written.
    let bad = dir.join("bad.svg");
    std::fs::write(
        &bad,
        "<svg xmlns=\"http://www.w3.org/2000/svg\">\n<rect x=\"0\" y=\"0\" width=\"1\" height=\"1\" stroke=\"black\"/>\n<line x1=\"0\" y1=\"0\" x2=\"1\" y2=\"1\" stroke=\"orange\"/>\n</svg>\n",
    )
    .unwrap();
    let bad_out = dir.join("bad-out");
    let (code, _, err) = run(&[
        "run",
        bad.to_str().unwrap(),
        "--out",
        bad_out.to_str().unwrap(),
    ]);
    assert_eq!(code, shellfold_cli::EXIT_BAD_INPUT, "{err}");
    assert!(
        err.contains("bad.svg")
            && err.contains("line 3, <line>")
            && err.contains("outside the conventions"),
        "{err}"
    );
    assert!(
        !bad_out.exists() || std::fs::read_dir(&bad_out).unwrap().next().is_none(),
        "something was written"
    );
    let (code, _, err) = run(&["inspect", bad.to_str().unwrap()]);
    assert_eq!(code, shellfold_cli::EXIT_BAD_INPUT, "{err}");
    assert!(err.contains("line 3"), "{err}");
}

#[test]
fn a_pattern_folds_quasi_statically_with_path_following_from_the_command_line() {
    let bird = patterns().join("bird-base.svg");
    let dir = temp("path-following");
    let (code, _, err) = run(&[
        "run",
        bird.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
        "--no-png",
        "-q",
        "--integrator",
        "quasi-static",
        "--max-angle-step",
        "1",
        // Path following of the contact-free model: with contact the stacked flaps stop
        // short of 180° by what their thickness needs (a crease of the bird base ended at
        // 176.1°), which says nothing about the folding path.
        "--no-contact",
    ]);
    assert_eq!(code, 0, "{err}");
    let (_, edges) = common::read_result(&dir.join("bird-base.fold"));
    let mut n = 0;
    for e in common::creases(&edges) {
        assert!(
            (e.measured - e.target).abs() < 0.5,
            "{}° for {}°",
            e.measured,
            e.target
        );
        n += 1;
    }
    assert_eq!(n, 20);
    for (flag, value, says) in [
        (
            "--integrator",
            "leapfrog",
            "unknown integrator \"leapfrog\"",
        ),
        ("--dt", "0", "time step 0 s must be positive"),
        (
            "--max-angle-step",
            "-2",
            "max angle step -2° must be positive",
        ),
    ] {
        let bad = dir.join(format!("bad-{}", flag.trim_start_matches('-')));
        let arg = format!("{flag}={value}");
        let (code, _, err) = run(&[
            "run",
            bird.to_str().unwrap(),
            "--out",
            bad.to_str().unwrap(),
            &arg,
        ]);
        assert_eq!(code, shellfold_cli::EXIT_BAD_INPUT, "{flag} {value}: {err}");
        assert!(err.contains("bird-base.svg") && err.contains(says), "{err}");
        assert!(!bad.join("bird-base.fold").exists());
    }
}
