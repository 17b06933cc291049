//! Reading and checking a script: syntax errors come with line and column from the parser,
//! semantic ones name the step (and its line in TOML).

use std::fmt;

use super::types::{FoldStep, MaterialSpec, MeshSpec, PinSpec, Point, Script, Step};
use crate::{Integrator, Material};

/// A script problem, with where it is.
#[derive(Clone, Debug, PartialEq)]
pub struct ScriptError {
    /// The file (or `"<script>"`).
    pub file: String,
    /// 1-based line, when known.
    pub line: Option<usize>,
    /// 1-based column, when known.
    pub column: Option<usize>,
    /// 1-based step number, when the problem is in a step.
    pub step: Option<usize>,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for ScriptError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(l) = self.line {
            write!(f, ":{l}")?;
            if let Some(c) = self.column {
                write!(f, ":{c}")?;
            }
        }
        if let Some(s) = self.step {
            write!(f, ": step {s}")?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for ScriptError {}

fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// Parses a script: TOML, or JSON when `file` ends in `.json`. Checks every value (sizes,
/// presets, integrator, points on the paper, angles, durations) before anything runs.
///
/// # Errors
/// [`ScriptError`] naming the file, line/column and step.
pub fn parse_script(text: &str, file: &str) -> Result<Script, ScriptError> {
    let err = |line: Option<usize>, column: Option<usize>, step: Option<usize>, message: String| {
        ScriptError {
            file: file.to_string(),
            line,
            column,
            step,
            message,
        }
    };
    let json = file.to_ascii_lowercase().ends_with(".json");
    let script: Script = if json {
        serde_json::from_str(text)
            .map_err(|e| err(Some(e.line()), Some(e.column()), None, e.to_string()))?
    } else {
        toml::from_str(text).map_err(|e| {
            let (l, c) = e.span().map_or((None, None), |s| {
                let (l, c) = line_col(text, s.start);
                (Some(l), Some(c))
            });
            err(l, c, None, e.message().to_string())
        })?
    };
    // Lines of `[paper]`, `[solver]` and each `[[step]]` (TOML only) to point at.
    let header_line = |name: &str, k: usize| -> Option<usize> {
        if json {
            return None;
        }
        text.lines()
            .enumerate()
            .filter(|(_, l)| l.trim_start().starts_with(name))
            .nth(k)
            .map(|(i, _)| i + 1)
    };
    let paper_err = |m: String| err(header_line("[paper]", 0), None, None, format!("paper: {m}"));
    let p = &script.paper;
    if !(p.width.is_finite() && p.height.is_finite() && p.width > 0.0 && p.height > 0.0) {
        return Err(paper_err(format!(
            "width {} and height {} must be positive metres",
            p.width, p.height
        )));
    }
    material(&p.material).map_err(paper_err)?;
    p.bending_model()
        .map_err(|m| paper_err(format!("bending: {m}")))?;
    match &p.mesh {
        MeshSpec::Named(n) if n != "minimal" => {
            return Err(paper_err(format!(
                "mesh \"{n}\" is not \"minimal\" or {{ edge_length = … }}"
            )))
        }
        MeshSpec::EdgeLength { edge_length: h } => {
            if !(h.is_finite() && *h > 0.0) {
                return Err(paper_err(format!("mesh edge_length {h} must be positive")));
            }
            let tris = 2.0 * p.width * p.height / (h * h * 0.866);
            if tris > 4e6 {
                return Err(paper_err(format!("mesh edge_length {h} m gives about {tris:.0} triangles; the limit is 4 million")));
            }
        }
        _ => {}
    }
    let s = &script.solver;
    let integrator = Integrator::from_name(&s.integrator).map_err(|m| {
        err(
            header_line("[solver]", 0),
            None,
            None,
            format!("solver: {m}"),
        )
    })?;
    script.contact.params(&integrator).map_err(|m| {
        err(
            header_line("[contact]", 0).or_else(|| header_line("[solver]", 0)),
            None,
            None,
            format!("contact: {m}"),
        )
    })?;
    if !(s.dt.is_finite() && s.dt > 0.0) {
        return Err(err(
            header_line("[solver]", 0),
            None,
            None,
            format!("solver: dt {} must be positive seconds", s.dt),
        ));
    }
    if !(s.mass_damping >= 0.0
        && s.stiffness_damping >= 0.0
        && s.mass_damping.is_finite()
        && s.stiffness_damping.is_finite())
    {
        return Err(err(
            header_line("[solver]", 0),
            None,
            None,
            "solver: damping must be finite and ≥ 0".into(),
        ));
    }
    if let Some(a) = s.max_angle_step {
        if !(a.is_finite() && a > 0.0) {
            return Err(err(
                header_line("[solver]", 0),
                None,
                None,
                format!("solver: max_angle_step {a} must be positive degrees"),
            ));
        }
    }
    for (k, st) in script.steps.iter().enumerate() {
        let step_err = |m: String| err(header_line("[[step]]", k), None, Some(k + 1), m);
        check_step(st, p.width, p.height).map_err(step_err)?;
    }
    Ok(script)
}

/// The material a spec names.
pub(crate) fn material(m: &MaterialSpec) -> Result<Material, String> {
    match m {
        MaterialSpec::Preset(name) => Material::preset(name).map_err(|e| e.to_string()),
        MaterialSpec::Custom {
            youngs_modulus,
            poisson,
            thickness,
            density,
        } => Material::new(*youngs_modulus, *poisson, *thickness, *density)
            .map_err(|e| e.to_string()),
    }
}

/// Resolves a point (coordinates or a name) on a `w × h` sheet whose lower-left corner is
/// the origin, clamping coordinates within 10⁻⁹ of the larger side onto the sheet.
///
/// # Errors
/// A message for an unknown name or a point outside the sheet.
pub fn resolve(p: &Point, w: f64, h: f64) -> Result<[f64; 2], String> {
    let xy = match p {
        Point::At(a) => *a,
        Point::Named(n) => match n.as_str() {
            "bottom-left" => [0.0, 0.0],
            "bottom-right" => [w, 0.0],
            "top-left" => [0.0, h],
            "top-right" => [w, h],
            "bottom-mid" => [0.5 * w, 0.0],
            "top-mid" => [0.5 * w, h],
            "left-mid" => [0.0, 0.5 * h],
            "right-mid" => [w, 0.5 * h],
            "center" => [0.5 * w, 0.5 * h],
            other => {
                return Err(format!(
                    "unknown point \"{other}\"; named points: bottom-left, bottom-right, top-left, top-right, bottom-mid, top-mid, left-mid, right-mid, center"
                ))
            }
        },
    };
    let tol = 1e-9 * w.max(h);
    if !(xy[0].is_finite() && xy[1].is_finite())
        || xy[0] < -tol
        || xy[1] < -tol
        || xy[0] > w + tol
        || xy[1] > h + tol
    {
        return Err(format!(
            "point ({}, {}) is outside the {w} × {h} m paper",
            xy[0], xy[1]
        ));
    }
    Ok([xy[0].clamp(0.0, w), xy[1].clamp(0.0, h)])
}

fn check_step(st: &Step, w: f64, h: f64) -> Result<(), String> {
    match st {
        Step::Fold(f) => {
            for (a, b, angle) in fold_creases(f)? {
                let (a, b) = (resolve(&a, w, h)?, resolve(&b, w, h)?);
                if ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt() <= 1e-9 * w.max(h) {
                    return Err(format!(
                        "fold from ({}, {}) to ({}, {}) has zero length",
                        a[0], a[1], b[0], b[1]
                    ));
                }
                if !(angle.is_finite() && angle.abs() <= 180.0) {
                    return Err(format!("fold angle {angle}° is outside [−180, 180]"));
                }
                if f.tan && angle.abs() >= 180.0 {
                    return Err(format!("fold angle {angle}° with tan = true: 2 tan(θ/2) is infinite at ±180°; use at most 179.9"));
                }
            }
            if !(f.duration.is_finite() && f.duration >= 0.0) {
                return Err(format!("fold duration {} s must be ≥ 0", f.duration));
            }
        }
        Step::Pin(p) | Step::Unpin(p) => check_pin(p, w, h)?,
        Step::FoldAll(f) => {
            if !(f.percent.is_finite() && (0.0..=100.0).contains(&f.percent)) {
                return Err(format!(
                    "fold-all percent {} is outside [0, 100]",
                    f.percent
                ));
            }
            if !(f.duration.is_finite() && f.duration >= 0.0) {
                return Err(format!("fold-all duration {} s must be ≥ 0", f.duration));
            }
        }
        Step::FoldCreases(f) => f.check()?,
        Step::FoldThrough(f) => {
            let (a, b) = (resolve(&f.from, w, h)?, resolve(&f.to, w, h)?);
            if a == b {
                return Err(format!(
                    "fold-through from ({}, {}) to ({}, {}) has zero length",
                    a[0], a[1], b[0], b[1]
                ));
            }
            if !(f.angle.is_finite() && f.angle.abs() <= 180.0) {
                return Err(format!(
                    "fold-through angle {}° is outside [−180, 180]",
                    f.angle
                ));
            }
            if f.tan && f.angle.abs() >= 180.0 {
                return Err(format!("fold-through angle {}° with tan = true: 2 tan(θ/2) is infinite at ±180°; use at most 179.9", f.angle));
            }
            if !(f.duration.is_finite() && f.duration >= 0.0) {
                return Err(format!(
                    "fold-through duration {} s must be ≥ 0",
                    f.duration
                ));
            }
        }
        Step::Settle(s) => {
            if !(s.duration.is_finite() && s.duration > 0.0) {
                return Err(format!("settle duration {} s must be positive", s.duration));
            }
            if s.steps.is_some() && s.until_rest {
                return Err("settle with `steps` runs exactly that many steps: \
                            set until_rest = false"
                    .into());
            }
        }
        Step::AddVertex(a) => {
            if a.at.is_empty() {
                return Err("add-vertex needs at least one point in `at`".into());
            }
            for q in &a.at {
                resolve(q, w, h)?;
            }
        }
    }
    Ok(())
}

/// The creases of a fold step: the single one or the list, not both.
pub(crate) fn fold_creases(f: &FoldStep) -> Result<Vec<(Point, Point, f64)>, String> {
    match (&f.from, &f.to, f.angle, &f.creases) {
        (Some(a), Some(b), Some(angle), None) => Ok(vec![(a.clone(), b.clone(), angle)]),
        (None, None, None, Some(cs)) if !cs.is_empty() => Ok(cs
            .iter()
            .map(|c| (c.from.clone(), c.to.clone(), c.angle))
            .collect()),
        (None, None, None, Some(_)) => Err("fold has an empty creases list".into()),
        (_, _, _, Some(_)) => Err("fold has both from/to/angle and creases; use one".into()),
        _ => Err("fold needs from, to and angle (or creases = [{ from, to, angle }, …])".into()),
    }
}

fn check_pin(p: &PinSpec, w: f64, h: f64) -> Result<(), String> {
    let given = [p.at.is_some(), p.segment.is_some(), p.region.is_some()]
        .iter()
        .filter(|&&b| b)
        .count();
    if given != 1 {
        return Err("pin/unpin takes exactly one of at, segment, region".into());
    }
    if let Some(at) = &p.at {
        for q in at {
            resolve(q, w, h)?;
        }
    }
    if let Some(s) = &p.segment {
        resolve(&s.from, w, h)?;
        resolve(&s.to, w, h)?;
    }
    if let Some(r) = &p.region {
        let ordered = r.min[0] <= r.max[0] && r.min[1] <= r.max[1];
        let finite = r.min.iter().chain(&r.max).all(|v| v.is_finite());
        if !(ordered && finite) {
            return Err(format!(
                "region min {:?} must be below and left of max {:?}",
                r.min, r.max
            ));
        }
    }
    Ok(())
}
