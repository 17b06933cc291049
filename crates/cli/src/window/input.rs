//! The window's input in its own terms, from the windowing system or from a replay: what
//! the 3D view and the shortcuts act on, and the egui events the panel gets in replay.

use super::replay::{Button, ReplayEvent};

/// A key the window knows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AppKey {
    /// Run or pause.
    Space,
    /// Confirm a dialog.
    Enter,
    /// Cancel a dialog or the selection.
    Escape,
    /// Next field.
    Tab,
    /// Delete a character.
    Backspace,
    /// A letter key (lower case).
    Letter(char),
}

/// The key a replay names.
pub fn key_named(name: &str) -> Option<AppKey> {
    Some(match name {
        "space" => AppKey::Space,
        "enter" => AppKey::Enter,
        "escape" => AppKey::Escape,
        "tab" => AppKey::Tab,
        "backspace" => AppKey::Backspace,
        _ => {
            let mut c = name.chars();
            match (c.next(), c.next()) {
                (Some(l), None) if l.is_ascii_lowercase() => AppKey::Letter(l),
                _ => return None,
            }
        }
    })
}

impl AppKey {
    /// egui's name for it.
    pub fn egui(self) -> Option<egui::Key> {
        Some(match self {
            AppKey::Space => egui::Key::Space,
            AppKey::Enter => egui::Key::Enter,
            AppKey::Escape => egui::Key::Escape,
            AppKey::Tab => egui::Key::Tab,
            AppKey::Backspace => egui::Key::Backspace,
            AppKey::Letter(c) => egui::Key::from_name(&c.to_ascii_uppercase().to_string())?,
        })
    }
}

/// One input event.
#[derive(Debug, Clone, PartialEq)]
pub enum Input {
    /// The cursor is at this window point (pixels).
    Moved([f64; 2]),
    /// A mouse button went down or up at a point.
    Button {
        /// Which.
        button: Button,
        /// Down (true) or up.
        pressed: bool,
        /// Window pixels.
        at: [f64; 2],
        /// Shift held.
        shift: bool,
    },
    /// The wheel turned (positive: zoom in).
    Wheel {
        /// Window pixels.
        at: [f64; 2],
        /// Lines.
        lines: f64,
    },
    /// A key was pressed.
    Key(AppKey),
    /// Text typed.
    Text(String),
}

/// The inputs a replay event stands for (all in one frame).
pub fn inputs_of(e: &ReplayEvent) -> Vec<Input> {
    match e {
        ReplayEvent::Move { at } => vec![Input::Moved(*at)],
        ReplayEvent::Click { at, button } => vec![
            Input::Moved(*at),
            Input::Button {
                button: *button,
                pressed: true,
                at: *at,
                shift: false,
            },
            Input::Button {
                button: *button,
                pressed: false,
                at: *at,
                shift: false,
            },
        ],
        ReplayEvent::Drag {
            from,
            to,
            button,
            shift,
            steps,
        } => {
            let press = |pressed, at| Input::Button {
                button: *button,
                pressed,
                at,
                shift: *shift,
            };
            let mut v = vec![Input::Moved(*from), press(true, *from)];
            let n = (*steps).max(1);
            for k in 1..=n {
                let t = f64::from(k) / f64::from(n);
                v.push(Input::Moved(
                    [0, 1].map(|i| from[i] + t * (to[i] - from[i])),
                ));
            }
            v.push(press(false, *to));
            v
        }
        ReplayEvent::Scroll { at, lines } => vec![
            Input::Moved(*at),
            Input::Wheel {
                at: *at,
                lines: *lines,
            },
        ],
        ReplayEvent::Key { key } => key_named(key).map(Input::Key).into_iter().collect(),
        ReplayEvent::Text { text } => vec![Input::Text(text.clone())],
        ReplayEvent::Wait { .. }
        | ReplayEvent::Screenshot { .. }
        | ReplayEvent::Resize { .. }
        | ReplayEvent::Quit => Vec::new(),
    }
}

fn egui_button(b: Button) -> egui::PointerButton {
    match b {
        Button::Left => egui::PointerButton::Primary,
        Button::Middle => egui::PointerButton::Middle,
        Button::Right => egui::PointerButton::Secondary,
    }
}

fn pos(p: [f64; 2], points_per_pixel: f32) -> egui::Pos2 {
    egui::pos2(
        p[0] as f32 * points_per_pixel,
        p[1] as f32 * points_per_pixel,
    )
}

/// The egui events of a replayed input (`points_per_pixel`: 1 / egui's pixels per point).
pub fn egui_events(i: &Input, points_per_pixel: f32) -> Vec<egui::Event> {
    match i {
        Input::Moved(p) => vec![egui::Event::PointerMoved(pos(*p, points_per_pixel))],
        Input::Button {
            button,
            pressed,
            at,
            shift,
        } => vec![egui::Event::PointerButton {
            pos: pos(*at, points_per_pixel),
            button: egui_button(*button),
            pressed: *pressed,
            modifiers: egui::Modifiers {
                shift: *shift,
                ..egui::Modifiers::NONE
            },
        }],
        Input::Wheel { lines, .. } => vec![egui::Event::MouseWheel {
            unit: egui::MouseWheelUnit::Line,
            delta: egui::vec2(0.0, *lines as f32),
            phase: egui::TouchPhase::Move,
            modifiers: egui::Modifiers::NONE,
            source: egui::MouseWheelSource::Wheel,
        }],
        Input::Key(k) => {
            let Some(key) = k.egui() else {
                return Vec::new();
            };
            let ev = |pressed| egui::Event::Key {
                key,
                physical_key: None,
                pressed,
                repeat: false,
                modifiers: egui::Modifiers::NONE,
            };
            let mut v = vec![ev(true)];
            if *k == AppKey::Space {
                v.push(egui::Event::Text(" ".into()));
            } else if let AppKey::Letter(c) = k {
                v.push(egui::Event::Text(c.to_string()));
            }
            v.push(ev(false));
            v
        }
        Input::Text(t) => vec![egui::Event::Text(t.clone())],
    }
}
