//! Cost of a 1024×1024 frame of a ~10k-triangle folded sheet: renderer creation, then ms per
//! frame (CPU preparation, drawing, readback) over 10 frames after one warm-up.
//!
//! Then the overhead `--frames 30` adds to `shellfold run` of
//! `assets/valley-fold-in-half.toml` (best of 2 runs each, alternating).
//!
//! `cargo bench -p shellfold-cli --bench render` prints the result and writes
//! `bench/results/render.json` at the workspace root. With `SHELLFOLD_RENDER_PNG=path` it
//! also saves the last frame there.

#[path = "../../../bench/machine.rs"]
mod machine;

use std::time::Instant;

use shellfold_cli::render::{save_png, Camera, Line, LineKind, Renderer, Scene, Style};

const SIDE: u32 = 71;
const FRAMES: usize = 10;

/// A `SIDE`×`SIDE`-vertex sheet curled along x (an arc) and pleated along y by two creases
/// (a valley at one third, a mountain at two thirds).
struct Sheet {
    positions: Vec<[f64; 3]>,
    triangles: Vec<[u32; 3]>,
    lines: Vec<Line>,
    sharp: Vec<[u32; 2]>,
    outline: Vec<[u32; 2]>,
}

fn sheet() -> Sheet {
    let n = SIDE - 1;
    let id = |i: u32, j: u32| j * SIDE + i;
    let (c1, c2) = (n / 3, 2 * n / 3);
    let step = 1.0 / f64::from(n);
    // The pleat: y-profile as a polyline, flat, up at 50°, back down at 20°.
    let profile = |j: u32| -> (f64, f64) {
        let (a1, a2) = (50f64.to_radians(), (-20f64).to_radians());
        let l = |k: u32| f64::from(k) * step;
        if j <= c1 {
            (l(j), 0.0)
        } else if j <= c2 {
            let t = l(j - c1);
            (l(c1) + t * a1.cos(), t * a1.sin())
        } else {
            let (y0, z0) = (l(c1) + l(c2 - c1) * a1.cos(), l(c2 - c1) * a1.sin());
            let t = l(j - c2);
            (y0 + t * a2.cos(), z0 + t * a2.sin())
        }
    };
    let radius = 0.6;
    let mut positions = Vec::new();
    for j in 0..SIDE {
        let (y, zy) = profile(j);
        for i in 0..SIDE {
            let x = f64::from(i) * step - 0.5;
            let phi = x / radius;
            positions.push([radius * phi.sin(), y, radius * (1.0 - phi.cos()) + zy]);
        }
    }
    let mut triangles = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            triangles.push([a, b, c]);
            triangles.push([a, c, d]);
        }
    }
    let mut lines = Vec::new();
    let mut sharp = Vec::new();
    for (j, kind) in [(c1, LineKind::Valley), (c2, LineKind::Mountain)] {
        for i in 0..n {
            let (a, b) = (id(i, j), id(i + 1, j));
            sharp.push([a, b]);
            lines.push(Line {
                a: positions[a as usize],
                b: positions[b as usize],
                kind,
            });
        }
    }
    let mut outline = Vec::new();
    for k in 0..n {
        outline.push([id(k, 0), id(k + 1, 0)]);
        outline.push([id(n, k), id(n, k + 1)]);
        outline.push([id(k + 1, n), id(k, n)]);
        outline.push([id(0, k + 1), id(0, k)]);
    }
    Sheet {
        positions,
        triangles,
        lines,
        sharp,
        outline,
    }
}

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

fn main() {
    let s = sheet();
    let scene = Scene {
        positions: &s.positions,
        triangles: &s.triangles,
        lines: &s.lines,
        sharp: &s.sharp,
        outline: &s.outline,
    };
    let (style, camera) = (Style::default(), Camera::default());

    let t = Instant::now();
    let mut renderer = match Renderer::new() {
        Ok(r) => r,
        Err(e) => {
            eprintln!("render bench: {e}");
            std::process::exit(1);
        }
    };
    let create_ms = ms(t);
    let t = Instant::now();
    let first = renderer.render(&scene, &style, &camera);
    let first_ms = ms(t);
    let mut frame = match first {
        Ok(f) => f,
        Err(e) => {
            eprintln!("render bench: {e}");
            std::process::exit(1);
        }
    };
    let mut times = Vec::with_capacity(FRAMES);
    for _ in 0..FRAMES {
        let t = Instant::now();
        match renderer.render(&scene, &style, &camera) {
            Ok(f) => frame = f,
            Err(e) => {
                eprintln!("render bench: {e}");
                std::process::exit(1);
            }
        }
        times.push(ms(t));
    }
    let min = times.iter().copied().fold(f64::INFINITY, f64::min);
    let mean = times.iter().sum::<f64>() / times.len() as f64;
    if let Ok(path) = std::env::var("SHELLFOLD_RENDER_PNG") {
        if let Err(e) = save_png(&frame, std::path::Path::new(&path)) {
            eprintln!("render bench: {e}");
        }
    }

    let (run_plain, run_frames) = frames_overhead();

    let commit = machine::commit();
    let cpu = machine::cpu();
    let cores = machine::cores();
    let json = serde_json::json!({
        "bench": "render",
        "commit": commit,
        "cpu": cpu,
        "cores": cores,
        "adapter": renderer.adapter_info(),
        "triangles": s.triangles.len(),
        "lines": s.lines.len() + s.outline.len(),
        "width": camera.width,
        "height": camera.height,
        "frames": FRAMES,
        "create_ms": (create_ms * 10.0).round() / 10.0,
        "first_frame_ms": (first_ms * 10.0).round() / 10.0,
        "frame_ms_min": (min * 10.0).round() / 10.0,
        "frame_ms_mean": (mean * 10.0).round() / 10.0,
        "run": "assets/valley-fold-in-half.toml",
        "run_s_without_images": (run_plain * 100.0).round() / 100.0,
        "run_s_with_frames_30": (run_frames * 100.0).round() / 100.0,
        "frames_30_overhead_s": ((run_frames - run_plain) * 100.0).round() / 100.0,
    });
    let text = format!("{json}\n");
    print!("{text}");
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../bench/results");
    if std::fs::create_dir_all(dir).is_ok() {
        if let Err(e) = std::fs::write(format!("{dir}/render.json"), text) {
            eprintln!("render bench: writing {dir}/render.json: {e}");
        }
    }
}

/// Best wall time of `shellfold run` on the valley fold without images and with
/// `--frames 30` (2 alternating runs each), in seconds.
fn frames_overhead() -> (f64, f64) {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let script = format!("{root}/assets/valley-fold-in-half.toml");
    let out = std::env::temp_dir().join(format!("shellfold-bench-{}", std::process::id()));
    let out = out.to_string_lossy().into_owned();
    let time = |extra: &[&str]| {
        let mut args = vec!["shellfold", "run", &script, "--out", &out, "-q", "--no-png"];
        args.extend_from_slice(extra);
        let t = Instant::now();
        let code = shellfold_cli::run(args, &mut std::io::sink(), &mut std::io::stderr());
        if code != 0 {
            eprintln!("render bench: shellfold run exited {code}");
            std::process::exit(1);
        }
        t.elapsed().as_secs_f64()
    };
    let (mut plain, mut frames) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..2 {
        plain = plain.min(time(&[]));
        frames = frames.min(time(&["--frames", "30"]));
    }
    let _ = std::fs::remove_dir_all(&out);
    (plain, frames)
}
