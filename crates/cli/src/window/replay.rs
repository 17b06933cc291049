//! Input replay (`shellfold view --replay events.toml`): mouse and key events in window
//! coordinates, run one per frame in order, so a test (or a demonstration) drives the real
//! window. The events go where a person's would: to the panel and dialogs (egui) and to the
//! 3D view. `wait` events hold the replay until the simulation is idle, which makes what
//! follows deterministic however long the steps take.
//!
//! ```toml
//! size = [800, 600]                                 # window size in pixels (default 1024 × 768)
//! [[event]]
//! kind = "drag"                                      # left: turn; middle: zoom; shift+left: pan
//! from = [400, 300]
//! to = [460, 320]
//! [[event]]
//! kind = "click"                                     # right button picks (default "right")
//! at = [120, 500]
//! [[event]]
//! kind = "text"                                      # typed into the focused field
//! text = "120"
//! [[event]]
//! kind = "key"                                       # space, enter, escape, tab, backspace, a–z
//! key = "enter"
//! [[event]]
//! kind = "wait"                                      # until the worker is idle (and `seconds`)
//! [[event]]
//! kind = "screenshot"                                # the window's pixels as PNG
//! path = "after-fold.png"
//! [[event]]
//! kind = "quit"
//! ```

use std::path::{Path, PathBuf};

use serde::Deserialize;

/// A replay file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Replay {
    /// Window size in pixels.
    pub size: Option<[u32; 2]>,
    /// The events, in order.
    #[serde(default, rename = "event")]
    pub events: Vec<ReplayEvent>,
}

/// A mouse button.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Button {
    /// Left: turn (shift: pan); clicks in the panel.
    #[default]
    Left,
    /// Middle: zoom.
    Middle,
    /// Right: pick.
    Right,
}

/// One replayed event.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum ReplayEvent {
    /// The cursor moves to `at`.
    Move {
        /// Window pixels.
        at: [f64; 2],
    },
    /// Press and release at `at`.
    Click {
        /// Window pixels.
        at: [f64; 2],
        /// Which button (default right: a pick; left clicks the panel's buttons).
        #[serde(default = "right")]
        button: Button,
    },
    /// Press at `from`, move to `to` in `steps` moves, release.
    Drag {
        /// Start, window pixels.
        from: [f64; 2],
        /// End, window pixels.
        to: [f64; 2],
        /// Which button (default left).
        #[serde(default)]
        button: Button,
        /// Shift held (pan with the left button).
        #[serde(default)]
        shift: bool,
        /// Moves between press and release (default 8).
        #[serde(default = "default_moves")]
        steps: u32,
    },
    /// The wheel turns by `lines` at `at` (positive: zoom in).
    Scroll {
        /// Window pixels.
        at: [f64; 2],
        /// Lines turned.
        lines: f64,
    },
    /// A key is pressed and released.
    Key {
        /// Its name: `space`, `enter`, `escape`, `tab`, `backspace`, or a letter.
        key: String,
    },
    /// Text typed into the focused field.
    Text {
        /// The characters.
        text: String,
    },
    /// Waits until the simulation is idle (paused, every command taken), then `seconds`
    /// more.
    Wait {
        /// Seconds after idle (default 0).
        #[serde(default)]
        seconds: f64,
    },
    /// Writes the window's pixels to `path` (PNG), relative to the replay file.
    Screenshot {
        /// Where.
        path: PathBuf,
    },
    /// The window changes size.
    Resize {
        /// Pixels.
        size: [u32; 2],
    },
    /// Closes the window (as its close button does).
    Quit,
}

/// A press comes a frame after the cursor got there, as a person's does: egui clicks only
/// what the pointer hovered in the frame before.
fn hover_first(e: ReplayEvent) -> Vec<ReplayEvent> {
    let at = match &e {
        ReplayEvent::Click { at, .. } | ReplayEvent::Scroll { at, .. } => *at,
        ReplayEvent::Drag { from, .. } => *from,
        _ => return vec![e],
    };
    vec![ReplayEvent::Move { at }, e]
}

fn right() -> Button {
    Button::Right
}

fn default_moves() -> u32 {
    8
}

/// Window size without a `size`.
pub const DEFAULT_SIZE: [u32; 2] = [1024, 768];

impl Replay {
    /// Reads and checks `path`; paths in it become relative to its folder.
    ///
    /// # Errors
    /// A message naming the file, and the event for a bad key name or size.
    pub fn read(path: &Path) -> Result<Replay, String> {
        let name = path.display();
        let text = std::fs::read_to_string(path).map_err(|e| format!("{name}: {e}"))?;
        let mut r: Replay = toml::from_str(&text).map_err(|e| format!("{name}: {e}"))?;
        let dir = path.parent().unwrap_or(Path::new("."));
        for (k, e) in r.events.iter_mut().enumerate() {
            match e {
                ReplayEvent::Key { key } if super::input::key_named(key).is_none() => {
                    return Err(format!("{name}: event[{k}]: unknown key \"{key}\""));
                }
                ReplayEvent::Screenshot { path } if path.is_relative() => *path = dir.join(&*path),
                ReplayEvent::Resize { size } if size.iter().any(|&s| s == 0 || s > 8192) => {
                    return Err(format!("{name}: event[{k}]: size {size:?} out of 1..8192"));
                }
                ReplayEvent::Wait { seconds } if !(seconds.is_finite() && *seconds >= 0.0) => {
                    return Err(format!("{name}: event[{k}]: wait seconds must be ≥ 0"));
                }
                _ => {}
            }
        }
        if let Some(s) = r.size {
            if s.iter().any(|&v| v == 0 || v > 8192) {
                return Err(format!("{name}: size {s:?} out of 1..8192"));
            }
        }
        r.events = r.events.into_iter().flat_map(hover_first).collect();
        Ok(r)
    }
}
