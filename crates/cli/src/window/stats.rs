//! Frame times and fold latency (`shellfold view --stats`): how long the window takes to
//! draw a frame while the simulation runs, and from confirming a fold to the first frame that
//! shows its crease cut.

use std::time::{Duration, Instant};

use super::snapshot::Snapshot;

/// What `--stats` reports.
#[derive(Debug, Default)]
pub struct FrameStats {
    running: Vec<Duration>,
    paused: Vec<Duration>,
    /// A fold sent: when, and the topology it was sent on.
    pending: Option<(Instant, u64)>,
    latencies: Vec<Duration>,
    triangles: usize,
}

/// Mean, median and 95th percentile in milliseconds, and the count.
fn numbers(v: &[Duration]) -> Option<(usize, f64, f64, f64)> {
    if v.is_empty() {
        return None;
    }
    let mut ms: Vec<f64> = v.iter().map(|d| d.as_secs_f64() * 1e3).collect();
    ms.sort_by(f64::total_cmp);
    let mean = ms.iter().sum::<f64>() / ms.len() as f64;
    let at = |q: f64| ms[((ms.len() - 1) as f64 * q).round() as usize];
    Some((ms.len(), mean, at(0.5), at(0.95)))
}

fn summary(name: &str, v: &[Duration]) -> String {
    match numbers(v) {
        None => format!("{name}: no frames"),
        Some((n, mean, median, p95)) => format!(
            "{name}: {n} frames, mean {mean:.2} ms, median {median:.2} ms, 95th percentile {p95:.2} ms"
        ),
    }
}

fn json_of(v: &[Duration]) -> serde_json::Value {
    match numbers(v) {
        None => serde_json::json!({ "frames": 0 }),
        Some((n, mean, median, p95)) => serde_json::json!({
            "frames": n, "mean_ms": mean, "median_ms": median, "p95_ms": p95
        }),
    }
}

impl FrameStats {
    /// A frame drawn in `took`, showing `snap`.
    pub fn frame(&mut self, took: Duration, snap: &Snapshot, running: bool) {
        self.triangles = snap.frame.triangles().len();
        if running {
            self.running.push(took);
        } else {
            self.paused.push(took);
        }
        if let Some((at, topology)) = self.pending {
            if snap.topology != topology {
                self.latencies.push(at.elapsed());
                self.pending = None;
            }
        }
    }

    /// A fold was sent while `snap` was shown.
    pub fn fold_sent(&mut self, snap: &Snapshot) {
        self.pending = Some((Instant::now(), snap.topology));
    }

    /// The numbers as JSON.
    pub fn json(&self) -> serde_json::Value {
        serde_json::json!({
            "triangles": self.triangles,
            "running": json_of(&self.running),
            "paused": json_of(&self.paused),
            "fold_latency_ms": self.latencies.iter().map(|d| d.as_secs_f64() * 1e3).collect::<Vec<_>>(),
        })
    }

    /// The report, one line each.
    pub fn report(&self) -> String {
        let lat: Vec<String> = self
            .latencies
            .iter()
            .map(|d| format!("{:.1} ms", d.as_secs_f64() * 1e3))
            .collect();
        format!(
            "{} triangles\n{}\n{}\nfold to first folded frame: {}",
            self.triangles,
            summary("frame time while running", &self.running),
            summary("frame time while paused", &self.paused),
            if lat.is_empty() {
                "no fold".into()
            } else {
                lat.join(", ")
            }
        )
    }
}
