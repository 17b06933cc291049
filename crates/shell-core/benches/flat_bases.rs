//! The flat-folded preliminary and waterbomb bases (`assets/preliminary-base.toml`,
//! `assets/waterbomb-base.toml`) with paper–paper contact and without it.
//!
//! `cargo bench -p shell-core --bench flat_bases` runs each asset's script as `shellfold run`
//! does (parse, build, apply), once with its contact on and once with `[contact] enabled =
//! false`, alternated over three rounds in this process, and writes
//! `bench/results/flat_bases.json` (commit, the tracked files with uncommitted changes, CPU,
//! cores and the numbers). Per run: wall time (median and fastest round), time steps, Newton
//! iterations per step, the most contact pairs in reach, and, from the last round, how many
//! time steps end with the sheet crossing itself and the most crossing face pairs in one
//! step (the independent triangle test of shell-core's contact tests, not the solver's own
//! checks).

#[path = "../tests/it/independent.rs"]
#[allow(dead_code)]
mod independent;
#[path = "../../../bench/machine.rs"]
mod machine;

use std::ops::ControlFlow;
use std::time::Instant;

use serde_json::{json, Value};
use shell_core::script::{apply, build, parse_script, Script, ScriptEvent};

const ASSETS: [&str; 2] = ["preliminary-base.toml", "waterbomb-base.toml"];
const ROUNDS: usize = 3;

/// One run of an asset.
struct BaseRun {
    asset: &'static str,
    contact: bool,
    wall_s: f64,
    steps: usize,
    newton: usize,
    max_pairs: usize,
    /// Time steps ending with crossing faces, and the most crossing pairs in one; `None`
    /// when not checked (the checks take longer than the run).
    crossings: Option<(usize, usize)>,
}

impl BaseRun {
    fn json(&self) -> Value {
        json!({
            "asset": self.asset,
            "contact": self.contact,
            "wall_s": self.wall_s,
            "steps": self.steps,
            "newton_per_step": self.newton as f64 / self.steps.max(1) as f64,
            "contact_pairs_max": self.max_pairs,
            "steps_crossing": self.crossings.map(|c| c.0),
            "crossing_pairs_max": self.crossings.map(|c| c.1),
        })
    }
}

fn script(asset: &str, contact: bool) -> Script {
    let path = format!("{}/../../assets/{asset}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).expect("asset");
    let mut s = parse_script(&text, &path).expect("script");
    s.contact.enabled = Some(contact);
    s
}

fn run(asset: &'static str, contact: bool, check: bool) -> BaseRun {
    let s = script(asset, contact);
    let mut sim = build(&s).expect("build");
    let (mut steps, mut newton, mut max_pairs) = (0, 0, 0);
    let (mut steps_crossing, mut most_crossing) = (0, 0);
    let mut check_s = 0.0;
    let t0 = Instant::now();
    apply(&s, &mut sim, |sim, e| {
        if let ScriptEvent::Stepped(d) = e {
            steps += 1;
            newton += d.newton_iterations;
            max_pairs = max_pairs.max(d.contact_pairs);
            if check {
                let t1 = Instant::now();
                let n = independent::crossing_faces(sim.model().faces(), &sim.state().x).len();
                if n > 0 {
                    steps_crossing += 1;
                    most_crossing = most_crossing.max(n);
                }
                check_s += t1.elapsed().as_secs_f64();
            }
        }
        ControlFlow::Continue(())
    })
    .unwrap_or_else(|(k, e)| panic!("{asset}: step {k}: {e}"));
    BaseRun {
        asset,
        contact,
        wall_s: t0.elapsed().as_secs_f64() - check_s,
        steps,
        newton,
        max_pairs,
        crossings: check.then_some((steps_crossing, most_crossing)),
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    println!(
        "{:>24} {:>7} {:>5} {:>7} {:>7} {:>6} {:>9} {:>9}",
        "asset", "contact", "round", "wall_s", "steps", "newt", "pairs", "crossing"
    );
    let mut runs = Vec::new();
    for round in 0..ROUNDS {
        for asset in ASSETS {
            for contact in [true, false] {
                let r = run(asset, contact, round + 1 == ROUNDS);
                let crossing = r
                    .crossings
                    .map_or(String::from("-"), |(n, m)| format!("{n} ({m})"));
                println!(
                    "{:>24} {:>7} {:>5} {:>7.2} {:>7} {:>6.2} {:>9} {:>9}",
                    asset,
                    if contact { "on" } else { "off" },
                    round + 1,
                    r.wall_s,
                    r.steps,
                    r.newton as f64 / r.steps.max(1) as f64,
                    r.max_pairs,
                    crossing
                );
                runs.push(r);
            }
        }
    }
    let mut summary = Vec::new();
    for asset in ASSETS {
        let of = |contact: bool| {
            runs.iter()
                .filter(move |r| r.asset == asset && r.contact == contact)
        };
        let wall = |contact: bool| median(of(contact).map(|r| r.wall_s).collect());
        let best = |contact: bool| of(contact).map(|r| r.wall_s).fold(f64::INFINITY, f64::min);
        let last = |contact: bool| of(contact).next_back().expect("a run");
        let (on, off) = (last(true), last(false));
        println!(
            "{asset}: median wall {:.2} s on, {:.2} s off (ratio {:.2}); fastest {:.2} / {:.2}; \
             Newton/step {:.2} on, {:.2} off; crossing steps {} of {} on, {} of {} off",
            wall(true),
            wall(false),
            wall(true) / wall(false),
            best(true),
            best(false),
            on.newton as f64 / on.steps as f64,
            off.newton as f64 / off.steps as f64,
            on.crossings.map_or(0, |c| c.0),
            on.steps,
            off.crossings.map_or(0, |c| c.0),
            off.steps,
        );
        summary.push(json!({
            "asset": asset,
            "median_wall_s_on": wall(true),
            "median_wall_s_off": wall(false),
            "best_wall_s_on": best(true),
            "best_wall_s_off": best(false),
            "ratio_on_off": wall(true) / wall(false),
            "newton_per_step_on": on.newton as f64 / on.steps as f64,
            "newton_per_step_off": off.newton as f64 / off.steps as f64,
            "steps_on": on.steps,
            "steps_off": off.steps,
            "steps_crossing_on": on.crossings.map(|c| c.0),
            "steps_crossing_off": off.crossings.map(|c| c.0),
            "crossing_pairs_max_off": off.crossings.map(|c| c.1),
        }));
    }
    let doc = json!({
        "bench": "flat_bases",
        "commit": machine::commit(),
        "uncommitted": machine::uncommitted(),
        "cpu": machine::cpu(),
        "cores": machine::cores(),
        "rounds": ROUNDS,
        "summary": summary,
        "runs": runs.iter().map(BaseRun::json).collect::<Vec<_>>(),
    });
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../bench/results");
    if std::fs::create_dir_all(dir).is_ok() {
        if let Err(e) = std::fs::write(format!("{dir}/flat_bases.json"), format!("{doc}\n")) {
            eprintln!("flat_bases bench: writing {dir}/flat_bases.json: {e}");
        }
    }
}
