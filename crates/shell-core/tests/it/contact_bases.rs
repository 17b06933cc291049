//! The preliminary and waterbomb bases of `assets/`, folded flat with paper–paper contact.
//!
//! Each asset script runs as `shellfold run` runs it (parse, build, apply). After every time
//! step the independent triangle test ([`crate::independent`]) must find no crossing face
//! pair and the independent distances no pair closer than 0.9 t, and the layers must come
//! into contact. At the end the model is flat and layered ([`assert_flat_and_layered`]):
//! lines normal to its plane through the faces away from creases and edges pass through
//! exactly four layers (the sheet's area is four times the base's), in the same order
//! everywhere, the stack no higher than a tenth of the base's side. How near each crease
//! ends to its angle, the end-to-end test of `tests/assets.rs` checks.
//!
//! A flat base is not "all creases to ±180°": at the centre of either base eight creases
//! meet, and Maekawa's theorem (|M − V| = 2 at a flat-folded vertex) rules out four
//! mountains and four valleys folded at once. In the flat preliminary base the four
//! half-midlines lie on the base's outer edges (folded), two opposite half-diagonals fold
//! the flaps together and the other two stay flat (0°, the front and back layers); in the
//! waterbomb base the diagonals and midlines trade places. Both assets fold these angles.

use std::path::{Path, PathBuf};

use shell_core::script::{apply, build, parse_script, ScriptEvent};
use shell_core::{contact::ContactParams, Material, Simulation, Vec3};

use crate::independent::{best_plane, crossing_faces, layers_at, PairSet};

fn asset(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../assets")
        .join(name)
}

fn kami() -> Material {
    Material::preset("kami").unwrap()
}

/// Runs the asset `name`, checking every time step for crossings and for pairs closer than
/// 0.9 t, and that the layers came into contact (pairs within the barrier's reach).
fn run_base(name: &str) -> Simulation {
    let path = asset(name);
    let text = std::fs::read_to_string(&path).unwrap();
    let script = parse_script(&text, &path.to_string_lossy()).unwrap();
    assert!(
        script.contact.enabled.unwrap_or(true),
        "{name}: contact off"
    );
    let mut sim = build(&script).unwrap();
    let t = kami().thickness();
    let reach = t * (1.0 + ContactParams::default().barrier_fraction);
    let mut pairs: Option<PairSet> = None;
    let (mut steps, mut most_pairs) = (0, 0);
    let t0 = std::time::Instant::now();
    apply(&script, &mut sim, |sim, e| {
        match e {
            ScriptEvent::Surgery => {
                // Cutting creases changes the faces: pairs are taken from the new mesh.
                pairs = None;
            }
            ScriptEvent::Stepped(d) => {
                steps += 1;
                most_pairs = most_pairs.max(d.contact_pairs);
                let x = &sim.state().x;
                let ps = pairs.get_or_insert_with(|| {
                    PairSet::new(sim.model().faces(), sim.model().rest_positions(), reach)
                });
                let c = crossing_faces(&ps.faces, x);
                assert!(
                    c.is_empty(),
                    "{name}: t = {:.3} s: {} crossing face pairs, e.g. {:?}",
                    sim.state().t,
                    c.len(),
                    &c[..c.len().min(5)]
                );
                if let Some((pair, d)) = ps.closest(x, 0.9 * t) {
                    panic!(
                        "{name}: t = {:.3} s: {} are {:.3} t apart",
                        sim.state().t,
                        ps.describe(pair),
                        d / t
                    );
                }
            }
            ScriptEvent::Begin(_) => {}
        }
        std::ops::ControlFlow::Continue(())
    })
    .unwrap_or_else(|(k, e)| panic!("{name}: step {k}: {e}"));
    eprintln!(
        "{name}: {steps} time steps in {:.1} s, up to {most_pairs} contact pairs",
        t0.elapsed().as_secs_f64()
    );
    assert!(
        most_pairs >= 50,
        "{name}: at most {most_pairs} pairs came within reach"
    );
    sim
}

/// Distance from `p` to the line through `a` and `b`.
fn distance_to_line(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    ((p[0] - a[0]) * dy - (p[1] - a[1]) * dx).abs() / dx.hypot(dy)
}

/// The checks of a flat base on a square sheet of side `side` with its creases through the
/// centre: through the centroid of every face at least `margin` from the creases and the
/// sheet's edges, the line normal to the model's plane meets exactly four layers, at least
/// 0.9 t apart; and the layers are ordered: each sheet sector (the eighth of the square
/// between a half-diagonal and a half-midline) lies at the same place in the stack at every
/// such line, the sectors forming two stacks of four (the base's two halves).
fn assert_flat_and_layered(name: &str, sim: &Simulation, side: f64, margin: f64) {
    let t = kami().thickness();
    let x = &sim.state().x;
    let (_, n) = best_plane(x);
    let uv = sim.mesh().uvs();
    let faces = sim.model().faces();
    let centre = [side / 2.0, side / 2.0];
    let lines = [[0.0, 0.0], [0.0, side], [centre[0], 0.0], [0.0, centre[1]]];
    let material_centroid = |f: &[usize; 3]| {
        let s = f
            .iter()
            .fold([0.0, 0.0], |s, &v| [s[0] + uv[v][0], s[1] + uv[v][1]]);
        [s[0] / 3.0, s[1] / 3.0]
    };
    let sector = |f: &[usize; 3]| {
        let c = material_centroid(f);
        let a = (c[1] - centre[1])
            .atan2(c[0] - centre[0])
            .rem_euclid(std::f64::consts::TAU);
        (a / std::f64::consts::FRAC_PI_4) as usize
    };
    let mut stacks: Vec<Vec<usize>> = Vec::new();
    let (mut lines_checked, mut closest, mut span) = (0, f64::INFINITY, 0.0f64);
    for f in faces {
        let c = material_centroid(f);
        let near_crease = lines.iter().any(|&a| {
            let b = [
                a[0] + (centre[0] - a[0]) * 2.0,
                a[1] + (centre[1] - a[1]) * 2.0,
            ];
            distance_to_line(c, a, b) < margin
        });
        let near_edge = c.iter().any(|&u| u < margin || u > side - margin);
        if near_crease || near_edge {
            continue;
        }
        let p = f.iter().fold(Vec3::zeros(), |s, &v| s + x[v]) / 3.0;
        let hits = layers_at(&p, &n, faces, x, t);
        let heights: Vec<f64> = hits.iter().map(|h| h.height / t).collect();
        assert_eq!(
            hits.len(),
            4,
            "{name}: {} layers at {c:?} (heights {heights:.2?} t)",
            hits.len()
        );
        span = span.max(hits[3].height - hits[0].height);
        for w in hits.windows(2) {
            closest = closest.min(w[1].height - w[0].height);
        }
        let stack: Vec<usize> = hits.iter().map(|h| sector(&faces[h.face])).collect();
        match stacks.iter().find(|s| {
            let mut a = (*s).clone();
            let mut b = stack.clone();
            a.sort();
            b.sort();
            a == b
        }) {
            Some(s) => assert_eq!(
                s, &stack,
                "{name}: the layers at {c:?} are in another order"
            ),
            None => stacks.push(stack),
        }
        lines_checked += 1;
    }
    eprintln!(
        "{name}: {lines_checked} lines through four layers, closest layers {:.2} t apart, \
         stacks up to {:.1} t high; stacks of sectors {stacks:?}",
        closest / t,
        span / t
    );
    assert!(
        lines_checked > 50,
        "{name}: only {lines_checked} lines checked"
    );
    assert!(
        closest >= 0.9 * t,
        "{name}: layers {:.3} t apart",
        closest / t
    );
    assert!(
        span <= 0.1 * side / 2.0,
        "{name}: a stack of four layers {:.1} mm high",
        span * 1e3
    );
    let mut all: Vec<usize> = stacks.concat();
    all.sort();
    assert_eq!(stacks.len(), 2, "{name}: stacks {stacks:?}");
    assert_eq!(all, (0..8).collect::<Vec<_>>(), "{name}: stacks {stacks:?}");
}

#[test]
fn the_preliminary_base_folds_flat_without_crossing() {
    let sim = run_base("preliminary-base.toml");
    assert_flat_and_layered("preliminary base", &sim, 0.15, 0.004);
}

#[test]
fn the_waterbomb_base_folds_flat_without_crossing() {
    let sim = run_base("waterbomb-base.toml");
    assert_flat_and_layered("waterbomb base", &sim, 0.15, 0.004);
}
