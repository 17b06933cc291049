//! Every model in `assets/` folds: exit 0, no NaN, each crease ends near its target, and the
//! recording reads back with every protobuf message decoding.
//!
//! "Near" is 2° for every crease edge of every model (the target: the rest angle the crease
//! was last folded to, which a folding sequence may have changed), and for creases folded
//! flat (±180°) with contact what the paper's thickness allows ([`FLAT_MAX_DEV`]).
//! Paper–paper contact is on for the models that fold with it within these bounds (the
//! valley fold, both bases, the elephant) and off, with the reason and the measured miss in
//! the asset, for those that do not yet. Models whose targets paper could reach only by
//! bending (a tail that needs the back flat-folded) were written with targets it can reach,
//! and creases that would be cut into folded paper next to vertices are cut while the sheet
//! is flat (see the comments in the assets).

use std::path::{Path, PathBuf};

use prost::Message as _;

use crate::common;
use shellfold_cli::record::messages::{Diagnostics, Edges, SceneUpdate, State, Topology};

fn asset(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../assets")
        .join(name)
}

/// Every model, by file name: the test fails when `assets/` has one more or one less.
const ASSETS: &[&str] = &[
    "apple.toml",
    "curled-sheet.toml",
    "dog.toml",
    "elephant.toml",
    "preliminary-base.toml",
    "valley-fold-in-half.toml",
    "waterbomb-base.toml",
];

/// Largest |measured − target| of any crease edge, degrees.
const MAX_DEV: f64 = 2.0;
/// Largest mean |measured − target| over a model's crease edges, degrees.
const MEAN_DEV: f64 = 0.5;
/// The same for creases folded flat (±180°) with contact on. Such a crease stops where the
/// vertices beside it meet the other layers, 2 asin(g / (h₁ + h₂)) short of 180° for a gap
/// g between them (from t, plus the barrier's range, up to a few t where more layers stack
/// at the fold) and their distances h₁, h₂ from the crease (2–4 mm on these 7.5 mm meshes):
/// up to about 8° for g = 4 t = 0.28 mm and h₁ + h₂ = 4 mm.
const FLAT_MAX_DEV: f64 = 8.0;
/// Largest mean |measured − target| over a model's flat-folded crease edges, degrees.
const FLAT_MEAN_DEV: f64 = 4.0;

fn run(args: &[&str]) -> (u8, String) {
    let mut out = Vec::new();
    let mut err = Vec::new();
    let mut all = vec!["shellfold"];
    all.extend_from_slice(args);
    let code = shellfold_cli::run(all, &mut out, &mut err);
    (code, String::from_utf8_lossy(&err).into_owned())
}

/// |measured − target| over the crease edges of a model: the last recorded angles against
/// the rest angles they were folding to (the last step's targets, also where a folding
/// sequence changed them), the mountain and valley edges of the result FOLD; (max, mean,
/// count), separately for targets of ±180° and the rest.
struct Deviation {
    flat: (f64, f64, usize),
    other: (f64, f64, usize),
}

fn crease_deviation(fold: &Path, last: &Edges) -> Deviation {
    let (_, edges) = common::read_result(fold);
    let (mut flat, mut other) = ((0.0f64, 0.0, 0), (0.0f64, 0.0, 0));
    for ((&e, &angle), &rest) in last.edge.iter().zip(&last.angle).zip(&last.rest_angle) {
        let kind = edges[e as usize].kind.as_str();
        if kind != "M" && kind != "V" {
            continue;
        }
        let d = (angle - rest).abs();
        assert!(d.is_finite());
        let acc = if rest.abs() == 180.0 {
            &mut flat
        } else {
            &mut other
        };
        acc.0 = acc.0.max(d);
        acc.1 += d;
        acc.2 += 1;
    }
    let mean = |a: (f64, f64, usize)| (a.0, a.1 / a.2.max(1) as f64, a.2);
    Deviation {
        flat: mean(flat),
        other: mean(other),
    }
}

/// Decodes every message of a recording; returns the count per topic and the last
/// `/sim/edges`.
fn decode_all(mcap: &Path) -> (std::collections::BTreeMap<String, usize>, Edges) {
    let bytes = std::fs::read(mcap).unwrap();
    let mut count = std::collections::BTreeMap::new();
    let mut last = None;
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let data = &*m.data;
        match m.channel.topic.as_str() {
            "/viz/paper" | "/viz/creases" => {
                SceneUpdate::decode(data).unwrap();
            }
            "/sim/state" => {
                let s = State::decode(data).unwrap();
                assert!(s.positions.iter().all(|p| p.is_finite()));
            }
            "/sim/topology" => {
                Topology::decode(data).unwrap();
            }
            "/sim/edges" => {
                let e = Edges::decode(data).unwrap();
                assert!(e.angle.iter().all(|a| a.is_finite()));
                last = Some(e);
            }
            "/sim/diagnostics" => {
                Diagnostics::decode(data).unwrap();
            }
            other => panic!("unexpected topic {other}"),
        }
        *count.entry(m.channel.topic.clone()).or_insert(0) += 1;
    }
    (count, last.expect("no /sim/edges"))
}

#[test]
fn every_asset_folds_to_its_targets_and_records_a_readable_mcap() {
    let dir = std::env::temp_dir().join(format!("shellfold-assets-{}", std::process::id()));
    // The test covers every asset: a new one must be added to the table.
    let mut files: Vec<String> = std::fs::read_dir(asset(""))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|f| f.ends_with(".toml") || f.ends_with(".json"))
        .collect();
    files.sort();
    let mut listed: Vec<String> = ASSETS.iter().map(|a| a.to_string()).collect();
    listed.sort();
    assert_eq!(files, listed, "assets/ and the table differ");
    // One batch run, as a user would: all assets in parallel.
    let (code, err) = run(&[
        "run",
        asset("").to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
        "--fps",
        "10",
        "-q",
    ]);
    assert_eq!(code, 0, "{err}");
    let mut report = String::new();
    for a in ASSETS {
        let stem = a.trim_end_matches(".toml");
        let obj = std::fs::read_to_string(dir.join(format!("{stem}.obj"))).unwrap();
        assert!(
            !obj.contains("NaN") && !obj.contains("inf"),
            "{stem}: NaN in OBJ"
        );
        let (count, last) = decode_all(&dir.join(format!("{stem}.mcap")));
        let dev = crease_deviation(&dir.join(format!("{stem}.fold")), &last);
        let (max, mean, n) = dev.other;
        let (flat_max, flat_mean, flat_n) = dev.flat;
        report.push_str(&format!(
            "{stem}: {n} crease edges, max {max:.2}°, mean {mean:.2}°; \
             {flat_n} folded flat, max {flat_max:.2}°, mean {flat_mean:.2}°\n"
        ));
        assert!(n + flat_n > 0, "{stem}: no creases");
        assert!(
            max <= MAX_DEV && mean <= MEAN_DEV,
            "{stem}: crease deviation max {max:.2}° (bound {MAX_DEV}), mean {mean:.2}° (bound {MEAN_DEV})"
        );
        assert!(
            flat_max <= FLAT_MAX_DEV && flat_mean <= FLAT_MEAN_DEV,
            "{stem}: flat-folded crease deviation max {flat_max:.2}° (bound {FLAT_MAX_DEV}), \
             mean {flat_mean:.2}° (bound {FLAT_MEAN_DEV})"
        );
        for topic in [
            "/viz/paper",
            "/viz/creases",
            "/sim/state",
            "/sim/topology",
            "/sim/edges",
            "/sim/diagnostics",
        ] {
            assert!(
                count.get(topic).copied().unwrap_or(0) > 0,
                "{stem}: no {topic}"
            );
        }
    }
    println!("{report}");
}
