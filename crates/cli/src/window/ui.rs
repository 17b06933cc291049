//! What the user sees and does: the mouse on the 3D view (the paper's mapping: left turns
//! the trackball, middle zooms, right picks; shift+left and the wheel pan and zoom too), the
//! shortcuts, the side panel with the step's diagnostics, the fold dialog, and the marks
//! drawn over the sheet (pins, the selection, what a click would pick).
//!
//! Picking follows the paper: a right click on a vertex selects it; on a second vertex it
//! opens the fold dialog for the line through both (extended to the sheet's outline); on the
//! selected vertex again it pins or releases it; on an edge it adds a vertex there.

use std::sync::Arc;

use shell_core::script::{AddVertexStep, FoldStep, PinSpec, Point, SettleStep, Step};
use shell_core::Ramp;

use super::input::{AppKey, Input};
use super::pick::{Hit, Pick, Picker};
use super::playback::Timeline;
use super::replay::Button;
use super::snapshot::Snapshot;
use super::trackball::Trackball;
use super::worker::{Command, Published};

/// Colour of pinned vertices.
pub const PIN_COLOR: egui::Color32 = egui::Color32::from_rgb(255, 200, 0);
/// Colour of the selected vertex.
const SELECT_COLOR: egui::Color32 = egui::Color32::from_rgb(0, 200, 255);

/// What the window must do after input or a frame of the panel.
#[derive(Debug)]
pub enum Action {
    /// Send this to the worker.
    Worker(Command),
    /// Save the script (to `--save`, or `shellfold-view.toml`).
    Save,
    /// Close the window.
    Quit,
}

/// The fold dialog: the line is fixed, the angle and duration are typed.
#[derive(Debug, Clone)]
struct FoldDialog {
    from: [f64; 2],
    to: [f64; 2],
    angle: String,
    duration: String,
    error: Option<String>,
    focus: bool,
}

#[derive(Debug, Clone, Copy)]
struct Drag {
    button: Button,
    shift: bool,
    last: [f64; 2],
}

/// The interaction state of the window.
pub struct View {
    /// The camera control.
    pub trackball: Trackball,
    cursor: Option<[f64; 2]>,
    drag: Option<Drag>,
    selected: Option<Pick>,
    /// What a right click would pick now (shown before the click), and on which snapshot.
    hover: Option<Pick>,
    hover_on: Option<Arc<Snapshot>>,
    dialog: Option<FoldDialog>,
    /// Where egui's panel and windows were last frame (pixels): input there is theirs.
    egui_rects: Vec<egui::Rect>,
    picker: Option<(Arc<Snapshot>, Picker)>,
    /// The last message for the user (saved, undone, an error).
    pub status: String,
    /// Pixels per egui point.
    pub pixels_per_point: f32,
}

impl View {
    /// A view with this camera control.
    pub fn new(trackball: Trackball) -> View {
        View {
            trackball,
            cursor: None,
            drag: None,
            selected: None,
            hover: None,
            hover_on: None,
            dialog: None,
            egui_rects: Vec::new(),
            picker: None,
            status: String::new(),
            pixels_per_point: 1.0,
        }
    }

    /// Where the cursor is (window pixels), once it has moved.
    pub fn cursor(&self) -> Option<[f64; 2]> {
        self.cursor
    }

    fn over_egui(&self, p: [f64; 2]) -> bool {
        let q = egui::pos2(
            p[0] as f32 / self.pixels_per_point,
            p[1] as f32 / self.pixels_per_point,
        );
        self.dialog.is_some() || self.egui_rects.iter().any(|r| r.contains(q))
    }

    fn pick(&mut self, snap: &Arc<Snapshot>, at: [f64; 2]) -> Option<Pick> {
        let fresh = self
            .picker
            .as_ref()
            .is_some_and(|(s, _)| Arc::ptr_eq(s, snap));
        if !fresh {
            let f = &snap.frame;
            let p = Picker::new(
                f.positions().to_vec(),
                f.triangles().to_vec(),
                snap.uv.clone(),
            )?;
            self.picker = Some((Arc::clone(snap), p));
        }
        let projector = self.trackball.camera.projector().ok()?;
        self.picker.as_ref()?.1.pick(&projector, at[0], at[1])
    }

    /// What the cursor would pick on `snap` (nothing while dragging or over the panel).
    fn update_hover(&mut self, snap: &Arc<Snapshot>) {
        self.hover = match self.cursor {
            Some(p) if self.drag.is_none() && !self.over_egui(p) => self.pick(snap, p),
            _ => None,
        };
        self.hover_on = Some(Arc::clone(snap));
    }

    /// Handles one input; `keyboard_free`: egui has no text field focused.
    pub fn input(&mut self, i: &Input, snap: &Arc<Snapshot>, keyboard_free: bool) -> Vec<Action> {
        match i {
            Input::Moved(p) => {
                if let Some(d) = self.drag.as_mut() {
                    let (dx, dy) = (p[0] - d.last[0], p[1] - d.last[1]);
                    d.last = *p;
                    match (d.button, d.shift) {
                        (Button::Left, false) => self.trackball.turn(dx, dy),
                        (Button::Left, true) => self.trackball.pan(dx, dy),
                        (Button::Middle, _) => self.trackball.zoom((-dy * 0.01).exp()),
                        (Button::Right, _) => {}
                    }
                }
                self.cursor = Some(*p);
                self.update_hover(snap);
                Vec::new()
            }
            Input::Button {
                button,
                pressed: true,
                at,
                shift,
            } => {
                if self.over_egui(*at) {
                    return Vec::new();
                }
                if *button == Button::Right {
                    return self.right_click(snap, *at);
                }
                self.drag = Some(Drag {
                    button: *button,
                    shift: *shift,
                    last: *at,
                });
                Vec::new()
            }
            Input::Button { pressed: false, .. } => {
                self.drag = None;
                Vec::new()
            }
            Input::Wheel { at, lines } => {
                if !self.over_egui(*at) {
                    self.trackball.zoom((0.1 * lines).exp());
                }
                Vec::new()
            }
            Input::Key(AppKey::Letter('f')) if keyboard_free && self.dialog.is_none() => {
                let camera = self.trackball.camera.clone();
                let size = [camera.width, camera.height];
                self.trackball = Trackball::around(camera, snap.frame.positions(), size);
                Vec::new()
            }
            Input::Key(k) if keyboard_free && self.dialog.is_none() => self.shortcut(*k),
            Input::Key(_) | Input::Text(_) => Vec::new(),
        }
    }

    fn shortcut(&mut self, k: AppKey) -> Vec<Action> {
        let worker = |c| vec![Action::Worker(c)];
        match k {
            AppKey::Space => worker(Command::Toggle),
            AppKey::Letter('n') => worker(Command::StepOnce),
            AppKey::Letter('r') => worker(Command::RunQueued),
            AppKey::Letter('s') => worker(Command::Push(settle_step())),
            AppKey::Letter('u') => {
                self.selected = None;
                worker(Command::Undo)
            }
            AppKey::Letter('w') => vec![Action::Save],
            AppKey::Letter('q') => vec![Action::Quit],
            AppKey::Escape => {
                self.selected = None;
                Vec::new()
            }
            _ => Vec::new(),
        }
    }

    fn right_click(&mut self, snap: &Arc<Snapshot>, at: [f64; 2]) -> Vec<Action> {
        let Some(p) = self.pick(snap, at) else {
            self.selected = None;
            return Vec::new();
        };
        match (p.hit, self.selected.map(|s| s.hit)) {
            (Hit::Vertex(v), Some(Hit::Vertex(w))) if v == w => {
                self.selected = None;
                let on = !snap.pinned.contains(&v);
                let spec = PinSpec {
                    at: Some(vec![Point::At(p.material)]),
                    segment: None,
                    region: None,
                };
                let step = if on {
                    Step::Pin(spec)
                } else {
                    Step::Unpin(spec)
                };
                vec![Action::Worker(Command::Push(step))]
            }
            (Hit::Vertex(_), Some(Hit::Vertex(_))) => {
                let from = self.selected.map_or(p.material, |s| s.material);
                let (a, b) = extend_to_outline(from, p.material, &snap.outline_uv);
                self.dialog = Some(FoldDialog {
                    from: a,
                    to: b,
                    angle: String::new(),
                    duration: "1".into(),
                    error: None,
                    focus: true,
                });
                Vec::new()
            }
            (Hit::Vertex(_), _) => {
                self.selected = Some(p);
                Vec::new()
            }
            (Hit::Edge { .. }, _) => vec![Action::Worker(Command::Push(Step::AddVertex(
                AddVertexStep {
                    at: vec![Point::At(p.material)],
                },
            )))],
            (Hit::Face(_), _) => {
                self.selected = None;
                Vec::new()
            }
        }
    }

    /// One frame of the panel, the dialog and the marks over the sheet.
    pub fn ui(
        &mut self,
        ctx: &egui::Context,
        published: &Published,
        save_name: &str,
    ) -> Vec<Action> {
        let mut actions = Vec::new();
        // While running the sheet moves every step: no hover then (a pick per step would
        // rebuild the picking tree each frame); once paused, it follows the sheet.
        if published.running {
            self.hover = None;
        } else if !self
            .hover_on
            .as_ref()
            .is_some_and(|s| Arc::ptr_eq(s, &published.snapshot))
        {
            self.update_hover(&published.snapshot);
        }
        self.egui_rects.clear();
        let panel = egui::Window::new("shellfold")
            .default_pos(egui::pos2(8.0, 8.0))
            .resizable(false)
            .show(ctx, |ui| self.panel(ui, published, save_name, &mut actions));
        if let Some(r) = panel {
            self.egui_rects.push(r.response.rect);
        }
        if let Some(r) = self.fold_dialog(ctx, &mut actions) {
            self.egui_rects.push(r);
        }
        self.marks(ctx, &published.snapshot);
        actions
    }

    fn timeline(ui: &mut egui::Ui, p: &Published, t: &Timeline, actions: &mut Vec<Action>) {
        ui.label(format!(
            "{}   t = {:.3} s of {:.3} s",
            if p.running { "playing" } else { "paused" },
            t.time,
            t.end
        ));
        let mut time = t.time;
        let slider = egui::Slider::new(&mut time, t.start..=t.end.max(t.start))
            .fixed_decimals(3)
            .text("s");
        let r = ui.add(slider);
        // Only a person's change seeks: the slider also reports its own rounding.
        if r.changed() && (r.dragged() || r.clicked() || r.has_focus()) {
            actions.push(Action::Worker(Command::Seek(time)));
        }
        let play = if p.running {
            "Pause (space)"
        } else {
            "Play (space)"
        };
        if ui.button(play).clicked() {
            actions.push(Action::Worker(Command::Toggle));
        }
        ui.small("left drag: turn · shift+left: pan · middle drag, wheel: zoom · f: frame");
    }

    fn panel(
        &mut self,
        ui: &mut egui::Ui,
        p: &Published,
        save_name: &str,
        actions: &mut Vec<Action>,
    ) {
        if let Some(t) = &p.timeline {
            return View::timeline(ui, p, t, actions);
        }
        let s = &p.snapshot;
        ui.label(format!(
            "{} · t = {:.3} s · Newton {}",
            if p.running { "running" } else { "paused" },
            s.time,
            s.newton
        ));
        ui.small(format!(
            "energy {:.3e} J · contacts {} · queued {} · pins {}",
            s.energy,
            s.contacts,
            s.queued,
            s.pinned.len()
        ));
        ui.horizontal(|ui| {
            let run = if p.running { "Pause" } else { "Run" };
            let buttons = [
                (run, "space: run or pause", Some(Command::Toggle)),
                ("Step", "n: one time step", Some(Command::StepOnce)),
                (
                    "Play",
                    "r: run the queued steps, then pause",
                    Some(Command::RunQueued),
                ),
                (
                    "Settle",
                    "s: queue a settle (until at rest)",
                    Some(Command::Push(settle_step())),
                ),
                (
                    "Undo",
                    "u: undo the last fold",
                    s.can_undo.then_some(Command::Undo),
                ),
            ];
            for (label, hint, command) in buttons {
                let enabled = command.is_some();
                let b = ui
                    .add_enabled(enabled, egui::Button::new(label).small())
                    .on_hover_text(hint);
                if let (true, Some(c)) = (b.clicked(), command) {
                    if matches!(c, Command::Undo) {
                        self.selected = None;
                    }
                    actions.push(Action::Worker(c));
                }
            }
            let save = ui.add(egui::Button::new("Save").small());
            if save
                .on_hover_text(format!("w: save the script as {save_name}"))
                .clicked()
            {
                actions.push(Action::Save);
            }
        });
        ui.collapsing("Mouse and keys", |ui| {
            ui.small("left drag: turn · shift+left drag: pan · middle drag, wheel: zoom");
            ui.small("right click: pick a vertex; a second vertex: fold through both;");
            ui.small("the same vertex again: pin or release it; an edge: a new vertex there");
            ui.small("f: frame the model · space, n, r, s, u, w: the buttons · q: quit");
        });
        if let Some(e) = &p.error {
            ui.colored_label(egui::Color32::from_rgb(220, 60, 40), e);
        }
        if !self.status.is_empty() {
            ui.label(&self.status);
        }
    }

    fn fold_dialog(
        &mut self,
        ctx: &egui::Context,
        actions: &mut Vec<Action>,
    ) -> Option<egui::Rect> {
        let d = self.dialog.as_mut()?;
        let mut close = false;
        let mut confirm = false;
        let r = egui::Window::new("Fold")
            .collapsible(false)
            .resizable(false)
            .anchor(egui::Align2::CENTER_CENTER, egui::vec2(0.0, 0.0))
            .show(ctx, |ui| {
                ui.label(format!(
                    "from ({:.4}, {:.4}) to ({:.4}, {:.4})",
                    d.from[0], d.from[1], d.to[0], d.to[1]
                ));
                ui.horizontal(|ui| {
                    ui.label("angle (°, + valley, − mountain)");
                    let a = ui.text_edit_singleline(&mut d.angle);
                    if d.focus {
                        a.request_focus();
                        d.focus = false;
                    }
                    if a.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter)) {
                        confirm = true;
                    }
                });
                ui.horizontal(|ui| {
                    ui.label("duration (s)");
                    let r = ui.text_edit_singleline(&mut d.duration);
                    if r.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter)) {
                        confirm = true;
                    }
                });
                if let Some(e) = &d.error {
                    ui.colored_label(egui::Color32::from_rgb(220, 60, 40), e);
                }
                ui.horizontal(|ui| {
                    confirm |= ui.button("Fold").clicked();
                    close |= ui.button("Cancel").clicked();
                });
                close |= ui.input(|i| i.key_pressed(egui::Key::Escape));
            });
        if confirm {
            match fold_step(d) {
                Ok(step) => {
                    actions.push(Action::Worker(Command::Push(step)));
                    close = true;
                }
                Err(e) => d.error = Some(e),
            }
        }
        if close {
            self.dialog = None;
            self.selected = None;
        }
        r.map(|r| r.response.rect)
    }

    fn marks(&self, ctx: &egui::Context, snap: &Snapshot) {
        let Ok(projector) = self.trackball.camera.projector() else {
            return;
        };
        let painter = ctx.layer_painter(egui::LayerId::background());
        let ppp = self.pixels_per_point;
        let at = |p: [f64; 3]| {
            projector
                .to_pixel(p)
                .map(|(q, _)| egui::pos2(q[0] as f32 / ppp, q[1] as f32 / ppp))
        };
        let positions = snap.frame.positions();
        for &v in &snap.pinned {
            if let Some(q) = positions.get(v as usize).and_then(|&p| at(p)) {
                painter.circle(
                    q,
                    5.0,
                    PIN_COLOR,
                    egui::Stroke::new(1.0, egui::Color32::BLACK),
                );
            }
        }
        if let Some(q) = self.selected.and_then(|s| at(s.point)) {
            painter.circle_stroke(q, 7.0, egui::Stroke::new(2.5, SELECT_COLOR));
        }
        let Some(h) = self.hover.filter(|_| self.dialog.is_none()) else {
            return;
        };
        let white = egui::Color32::WHITE;
        match (h.hit, self.selected) {
            (Hit::Vertex(v), Some(s)) if s.hit != Hit::Vertex(v) => {
                // The fold this click would make: the line through both, to the outline.
                let (a, b) = extend_to_outline(s.material, h.material, &snap.outline_uv);
                let ends = [a, b].map(|uv| snap.point_at_uv(uv).and_then(at));
                if let [Some(a), Some(b)] = ends {
                    painter.line_segment([a, b], egui::Stroke::new(2.0, SELECT_COLOR));
                }
                if let Some(q) = at(h.point) {
                    painter.circle_stroke(q, 9.0, egui::Stroke::new(1.5, white));
                }
            }
            (Hit::Vertex(_), _) => {
                if let Some(q) = at(h.point) {
                    painter.circle_stroke(q, 9.0, egui::Stroke::new(1.5, white));
                }
            }
            (Hit::Edge { .. }, _) => {
                if let Some(q) = at(h.point) {
                    painter.circle(q, 3.0, white, egui::Stroke::new(1.0, egui::Color32::BLACK));
                }
            }
            (Hit::Face(_), _) => {}
        }
    }
}

fn settle_step() -> Step {
    Step::Settle(SettleStep {
        duration: 5.0,
        until_rest: true,
        steps: None,
    })
}

fn fold_step(d: &FoldDialog) -> Result<Step, String> {
    let angle: f64 = d
        .angle
        .trim()
        .parse()
        .map_err(|_| format!("angle \"{}\" is not a number", d.angle.trim()))?;
    if !(angle.is_finite() && angle.abs() <= 180.0) {
        return Err(format!("angle {angle}° is outside [−180°, 180°]"));
    }
    let duration: f64 = d
        .duration
        .trim()
        .parse()
        .map_err(|_| format!("duration \"{}\" is not a number", d.duration.trim()))?;
    if !(duration.is_finite() && duration >= 0.0) {
        return Err(format!("duration {duration} s must be ≥ 0"));
    }
    Ok(Step::Fold(FoldStep {
        from: Some(Point::At(d.from)),
        to: Some(Point::At(d.to)),
        angle: Some(angle),
        creases: None,
        duration,
        ramp: Ramp::default(),
        tan: false,
    }))
}

/// The line through `a` and `b` cut at the sheet's outline (its segments): the extreme
/// points where it crosses the outline, or `a` and `b` when it crosses none.
pub fn extend_to_outline(
    a: [f64; 2],
    b: [f64; 2],
    outline: &[[[f64; 2]; 2]],
) -> ([f64; 2], [f64; 2]) {
    let d = [b[0] - a[0], b[1] - a[1]];
    let cross = |u: [f64; 2], v: [f64; 2]| u[0] * v[1] - u[1] * v[0];
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    for [p, q] in outline {
        let e = [q[0] - p[0], q[1] - p[1]];
        let den = cross(d, e);
        if den.abs() <= 1e-300 {
            continue;
        }
        let w = [p[0] - a[0], p[1] - a[1]];
        let s = cross(w, e) / den;
        let t = cross(w, d) / den;
        if (-1e-12..=1.0 + 1e-12).contains(&t) {
            lo = lo.min(s);
            hi = hi.max(s);
        }
    }
    let (mut min, mut max) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for q in outline.iter().flatten() {
        for k in 0..2 {
            min[k] = min[k].min(q[k]);
            max[k] = max[k].max(q[k]);
        }
    }
    // Rounding must not put an end a hair outside the sheet; an end that is a pick stays
    // exactly the pick.
    let at = |s: f64, exact: [f64; 2]| {
        if s == 0.0 || s == 1.0 {
            return exact;
        }
        [0, 1].map(|k| (a[k] + s * d[k]).clamp(min[k], max[k]))
    };
    (at(lo, a), at(hi, b))
}
