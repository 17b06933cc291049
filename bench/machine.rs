//! What every benchmark records about where it ran: the commit, the CPU and its cores. Included by the
//! bench targets of each crate (`#[path = ".../bench/machine.rs"] mod machine;`).

/// The short hash of HEAD, or "" outside a git checkout.
pub fn commit() -> String {
    std::process::Command::new("git")
        .args(["rev-parse", "--short", "HEAD"])
        .output()
        .ok()
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .map(|s| s.trim().to_string())
        .unwrap_or_default()
}

/// The CPU's model name from /proc/cpuinfo, or "" where there is none.
pub fn cpu() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|v| v.trim().to_string())
        })
        .unwrap_or_default()
}

/// The cores this process may use, or 0 where that is unknown.
#[allow(dead_code)] // not every bench that includes this file records it
pub fn cores() -> usize {
    std::thread::available_parallelism().map_or(0, |n| n.get())
}

#[allow(dead_code)] // not every bench that includes this file records it
/// Tracked files with uncommitted changes ("commit" names the base the measured code was
/// built on; these are what differed from it).
pub fn uncommitted() -> Vec<String> {
    std::process::Command::new("git")
        .args(["status", "--porcelain", "--untracked-files=no"])
        .output()
        .ok()
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .map(|s| {
            s.lines()
                .filter_map(|l| l.get(3..))
                .map(str::to_string)
                .collect()
        })
        .unwrap_or_default()
}
