//! The script format, as serde types. Unknown keys are errors, but for `[view]`: it is kept as
//! written, for the command line to read and check.

use serde::{Deserialize, Serialize};

use crate::contact::ContactParams;
use crate::Ramp;

/// A whole fold script.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Script {
    /// The sheet.
    pub paper: PaperSpec,
    /// How to simulate it.
    #[serde(default)]
    pub solver: SolverSpec,
    /// Paper–paper contact.
    #[serde(default, skip_serializing_if = "ContactSpec::is_default")]
    pub contact: ContactSpec,
    /// What to do, in order.
    #[serde(default, rename = "step")]
    pub steps: Vec<Step>,
    /// `[view]`: how images of the run look, kept as written and unchecked. The command
    /// line reads and checks it (colours, camera, size, creases); the physics ignores it.
    #[serde(default, skip_serializing_if = "ViewTable::is_empty")]
    pub view: ViewTable,
}

/// A script's `[view]` section as written: keys and values, unread. Empty when the script
/// has none.
pub type ViewTable = serde_json::Map<String, serde_json::Value>;

/// The sheet: size, material, mesh, gravity.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PaperSpec {
    /// Width in metres (x); the flat sheet's origin is its lower-left corner.
    pub width: f64,
    /// Height in metres (y).
    pub height: f64,
    /// A preset name or explicit constants. Default "kami".
    #[serde(default)]
    pub material: MaterialSpec,
    /// Triangulation. Default: [`default_edge_length`] (the shorter side / 20, or / 30 with
    /// gravity).
    #[serde(default, skip_serializing_if = "MeshSpec::is_default")]
    pub mesh: MeshSpec,
    /// Gravity along −z (9.81 m/s²). Default off.
    #[serde(default)]
    pub gravity: bool,
    /// How plain paper bends: "hinge" (default, Discrete Shells' hinges) or "midedge" (the
    /// plate's energy on each face's mid-edge curvature, with the material's Poisson ratio).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bending: Option<String>,
}

impl PaperSpec {
    /// The bending model `bending` names.
    ///
    /// # Errors
    /// A message naming the choices.
    pub fn bending_model(&self) -> Result<crate::BendingModel, String> {
        self.bending.as_deref().map_or(
            Ok(crate::BendingModel::Hinge),
            crate::BendingModel::from_name,
        )
    }
}

/// A material: a preset name or its constants.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(untagged)]
pub enum MaterialSpec {
    /// "kami", "printer-paper", "cardstock" or "cloth-like".
    Preset(String),
    /// Explicit constants in SI units.
    Custom {
        /// Young's modulus (Pa).
        youngs_modulus: f64,
        /// Poisson ratio.
        poisson: f64,
        /// Thickness (m).
        thickness: f64,
        /// Density (kg/m³).
        density: f64,
    },
}

impl Default for MaterialSpec {
    fn default() -> Self {
        MaterialSpec::Preset("kami".into())
    }
}

/// The triangulation: `"minimal"` or `{ edge_length = … }`.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize, Default)]
#[serde(untagged)]
pub enum MeshSpec {
    /// The default: [`default_edge_length`].
    #[default]
    #[serde(skip)]
    Default,
    /// `"minimal"`: two triangles.
    Named(String),
    /// Near-equilateral triangles of this edge length (m).
    EdgeLength {
        /// Edge length in metres.
        edge_length: f64,
    },
}

impl MeshSpec {
    /// Whether this is the default triangulation (written as no `mesh` key).
    pub fn is_default(&self) -> bool {
        matches!(self, MeshSpec::Default)
    }
}

/// Solver choice.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SolverSpec {
    /// Integrator name (see `Integrator::from_name`). Default "backward-euler".
    #[serde(default = "default_integrator")]
    pub integrator: String,
    /// Time step (s). Default 1/60.
    #[serde(default = "default_dt")]
    pub dt: f64,
    /// Rayleigh mass damping α (1/s). Default 0.
    #[serde(default)]
    pub mass_damping: f64,
    /// Rayleigh stiffness damping β (s). Default 0.
    #[serde(default)]
    pub stiffness_damping: f64,
    /// Path following: the largest change of any crease's rest angle within one sub-step
    /// (degrees); sub-steps are halved to keep to it. Default: no limit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_angle_step: Option<f64>,
}

/// `[contact]`: how layers of the paper keep apart ([`crate::contact`]).
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize, Default)]
#[serde(deny_unknown_fields)]
pub struct ContactSpec {
    /// Contact on or off. Default: on, except under the explicit baselines, which have none
    /// (asking for it there is an error).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub enabled: Option<bool>,
    /// The barrier's range as a fraction of the paper's thickness, in (0, 1]. Default 0.5.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub barrier_distance: Option<f64>,
    /// The barrier's stiffness κ in J/m². Default: the paper's bending stiffness over the
    /// barrier range squared.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness: Option<f64>,
    /// The coefficient of friction between layers, at least 0 (0: frictionless). Default:
    /// the material's ([`crate::PAPER_FRICTION`] for every preset).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction: Option<f64>,
}

impl ContactSpec {
    fn is_default(&self) -> bool {
        *self == ContactSpec::default()
    }

    /// The contact options for `integrator` (`None`: off).
    ///
    /// # Errors
    /// A message naming the bad key.
    pub fn params(&self, integrator: &crate::Integrator) -> Result<Option<ContactParams>, String> {
        let enabled = self.enabled.unwrap_or(!integrator.is_explicit());
        if !enabled {
            return Ok(None);
        }
        if integrator.is_explicit() {
            return Err(format!(
                "enabled: contact needs an implicit integrator, not {} (set enabled = false)",
                integrator.name()
            ));
        }
        let mut c = ContactParams::default();
        if let Some(f) = self.barrier_distance {
            if !(f > 0.0 && f <= 1.0) {
                return Err(format!(
                    "barrier_distance {f} must be above 0 and at most 1 (a fraction of the thickness)"
                ));
            }
            c.barrier_fraction = f;
        }
        if let Some(k) = self.stiffness {
            if !(k > 0.0 && k.is_finite()) {
                return Err(format!("stiffness {k} must be positive J/m²"));
            }
            c.stiffness = Some(k);
        }
        if let Some(mu) = self.friction {
            if !(mu >= 0.0 && mu.is_finite()) {
                return Err(format!("friction {mu} must be finite and at least 0"));
            }
            c.friction = Some(mu);
        }
        Ok(Some(c))
    }
}

fn default_integrator() -> String {
    "backward-euler".into()
}

fn default_dt() -> f64 {
    DEFAULT_DT
}

/// The default time step of a script (s): backward Euler folds to the same angles at 1/30 s
/// as at 1/60 s, 1.2–1.7× faster (`docs/speed-vs-accuracy.md`).
pub const DEFAULT_DT: f64 = 1.0 / 30.0;

/// The default edge length of a script's sheet: the shorter side / 20, or / 30 with gravity.
/// Crease folds reach their angles as exactly at / 20 as at / 30, 2–3× faster; facets
/// that sag under their weight need about 30 elements along the bent length
/// (`docs/speed-vs-accuracy.md`).
pub fn default_edge_length(width: f64, height: f64, gravity: bool) -> f64 {
    width.min(height) / if gravity { 30.0 } else { 20.0 }
}

impl Default for SolverSpec {
    fn default() -> Self {
        SolverSpec {
            integrator: default_integrator(),
            dt: default_dt(),
            mass_damping: 0.0,
            stiffness_damping: 0.0,
            max_angle_step: None,
        }
    }
}

/// A point of the flat sheet: `[x, y]` in metres or a name (`"bottom-left"`, `"top-mid"`,
/// `"center"`, …; see `docs/script-format.md`).
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(untagged)]
pub enum Point {
    /// Coordinates in metres.
    At([f64; 2]),
    /// A named point.
    Named(String),
}

/// One step of a script.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(tag = "op", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Step {
    /// Cut creases and fold them over a duration.
    Fold(FoldStep),
    /// Hold vertices where they are.
    Pin(PinSpec),
    /// Release pinned vertices.
    Unpin(PinSpec),
    /// Run until equilibrium, or for a fixed duration.
    Settle(SettleStep),
    /// Fold every crease already in the sheet to a percentage of its assigned angle.
    FoldAll(FoldAllStep),
    /// Fold chosen creases (by fold id) to chosen angles: one step of a folding sequence.
    FoldCreases(FoldCreasesStep),
    /// A fold given on the folded paper, through every layer its line crosses.
    FoldThrough(FoldThroughStep),
    /// Make material points vertices (nothing else changes).
    AddVertex(AddVertexStep),
}

/// `op = "add-vertex"`: each point becomes a vertex of the mesh (splitting the edge or face it
/// lies on; a point at a vertex changes nothing). The shape is carried over unchanged.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct AddVertexStep {
    /// The points.
    pub at: Vec<Point>,
}

/// `op = "fold-through"`: a fold given on the folded paper, through every layer it crosses
/// ([`crate::Simulation::fold_through`]): the line through where the material points
/// `from` and `to` are now, cutting straight down through the layers (the plane holding the
/// line and the normal of the layer they lie on). Each layer gets a crease along the cut;
/// layers facing as the layer of `from` and `to` does fold by `angle`, the others by
/// `−angle`. The creases ramp over `duration` like a `fold`'s; they are numbered as fold ids
/// in the order of the cut, after those cut before.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FoldThroughStep {
    /// A point of the fold line on the flat sheet (where it is now defines the line).
    pub from: Point,
    /// Another point of the fold line.
    pub to: Point,
    /// Fold angle (degrees, + valley, − mountain) of the creases in layers facing as the
    /// layer of `from` and `to`; the others fold the other way.
    pub angle: f64,
    /// Fold only this many layers, from the layer of `from` and `to` (an outer one) into
    /// the stack. Default: all.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub layers: Option<usize>,
    /// Seconds over which the rest angles ramp. Default 1.
    #[serde(default = "default_duration")]
    pub duration: f64,
    /// "linear" (default) or "smoothstep".
    #[serde(default)]
    pub ramp: Ramp,
    /// Use 2 tan(θ/2) for these creases (stiffer near 180°; no ±180° targets).
    #[serde(default)]
    pub tan: bool,
}

/// `op = "fold-creases"`: the creases of the folds named ramp together to their angles (a
/// step of a folding sequence; a FOLD pattern's `shellfold:sequence` is a list of these).
/// Folds are named by id: a FOLD pattern's edge index, or, for creases cut by `fold` steps,
/// the crease lines' order of cutting from 0 (the first `fold` step's first line is 0).
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FoldCreasesStep {
    /// The folds (`edges` in a FOLD file's sequence).
    #[serde(alias = "edges")]
    pub folds: Vec<u32>,
    /// One angle for every fold named (degrees, + valley, − mountain).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angle: Option<f64>,
    /// One angle per fold (degrees).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angles: Option<Vec<f64>>,
    /// A percentage of each crease's assigned angle, 0–100. Default 100 when neither
    /// `angle` nor `angles` is given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub percent: Option<f64>,
    /// Seconds over which the rest angles ramp. Default 1.
    #[serde(default = "default_duration")]
    pub duration: f64,
    /// "linear" (default) or "smoothstep".
    #[serde(default)]
    pub ramp: Ramp,
    /// Use 2 tan(θ/2) (stiffer near 180°; no ±180° targets).
    #[serde(default)]
    pub tan: bool,
}

impl FoldCreasesStep {
    /// The step's angles, checked: at most one of `angle`, `angles`, `percent`, with one
    /// angle per fold, each in [−180°, 180°], and a percentage in [0, 100].
    ///
    /// # Errors
    /// A message naming the bad key.
    pub fn crease_angles(&self) -> Result<crate::CreaseAngles, String> {
        use crate::CreaseAngles;
        let n = self.folds.len();
        let angles = match (self.angle, &self.angles, self.percent) {
            (None, None, None) => CreaseAngles::Percent(100.0),
            (None, None, Some(p)) => {
                if !(p.is_finite() && (0.0..=100.0).contains(&p)) {
                    return Err(format!("fold-creases percent {p} is outside [0, 100]"));
                }
                CreaseAngles::Percent(p)
            }
            (Some(a), None, None) => CreaseAngles::Degrees(vec![a; n]),
            (None, Some(a), None) if a.len() == n => CreaseAngles::Degrees(a.clone()),
            (None, Some(a), None) => {
                return Err(format!(
                    "fold-creases has {} angles for {n} folds: give one per fold",
                    a.len()
                ))
            }
            _ => return Err("fold-creases takes one of angle, angles, percent".into()),
        };
        if let CreaseAngles::Degrees(a) = &angles {
            for (f, a) in self.folds.iter().zip(a) {
                if !(a.is_finite() && a.abs() <= 180.0) {
                    return Err(format!("fold {f}: angle {a}° is outside [−180, 180]"));
                }
                if self.tan && a.abs() >= 180.0 {
                    return Err(format!(
                        "fold {f}: angle {a}° with tan = true: 2 tan(θ/2) is infinite at ±180°"
                    ));
                }
            }
        }
        Ok(angles)
    }

    /// Checks the whole step: folds named once each, angles, duration.
    ///
    /// # Errors
    /// A message naming the bad key.
    pub fn check(&self) -> Result<(), String> {
        if self.folds.is_empty() {
            return Err("fold-creases names no folds".into());
        }
        let mut seen = std::collections::BTreeSet::new();
        if let Some(f) = self.folds.iter().find(|f| !seen.insert(**f)) {
            return Err(format!("fold-creases names fold {f} twice"));
        }
        self.crease_angles()?;
        if !(self.duration.is_finite() && self.duration >= 0.0) {
            return Err(format!(
                "fold-creases duration {} s must be ≥ 0",
                self.duration
            ));
        }
        Ok(())
    }
}

/// `op = "fold-all"`: every crease of the sheet (cut by earlier folds, or imported from a
/// FOLD pattern) ramps together to `percent` of its assigned angle — Origami Simulator's
/// fold percent; 0 unfolds.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FoldAllStep {
    /// Percentage of each crease's assigned angle, 0–100. Default 100.
    #[serde(default = "default_percent")]
    pub percent: f64,
    /// Seconds over which the rest angles ramp. Default 1.
    #[serde(default = "default_duration")]
    pub duration: f64,
    /// "linear" (default) or "smoothstep".
    #[serde(default)]
    pub ramp: Ramp,
    /// Use 2 tan(θ/2) (stiffer near 180°; needs percent < 100 for ±180° creases).
    #[serde(default)]
    pub tan: bool,
}

fn default_percent() -> f64 {
    100.0
}

/// `op = "fold"`: one crease (`from`, `to`, `angle`) or several (`creases`) folding together.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FoldStep {
    /// Start of a single crease.
    pub from: Option<Point>,
    /// End of a single crease.
    pub to: Option<Point>,
    /// Angle of a single crease (degrees, + valley, − mountain).
    pub angle: Option<f64>,
    /// Several creases folding together.
    pub creases: Option<Vec<CreaseSpec>>,
    /// Seconds over which the rest angles ramp (the simulation runs meanwhile). Default 1.
    #[serde(default = "default_duration")]
    pub duration: f64,
    /// "linear" (default) or "smoothstep".
    #[serde(default)]
    pub ramp: Ramp,
    /// Use 2 tan(θ/2) for these creases (stiffer near 180°). Default false.
    #[serde(default)]
    pub tan: bool,
}

fn default_duration() -> f64 {
    1.0
}

/// One crease of a multi-crease fold.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct CreaseSpec {
    /// Start.
    pub from: Point,
    /// End.
    pub to: Point,
    /// Degrees, + valley, − mountain.
    pub angle: f64,
}

/// What to pin or unpin: points, every vertex on a segment, or every vertex in a rectangle.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PinSpec {
    /// Points (each becomes a vertex if it is not one).
    pub at: Option<Vec<Point>>,
    /// Every vertex within the snap tolerance of this segment.
    pub segment: Option<SegmentSpec>,
    /// Every vertex inside this axis-aligned rectangle (boundary included).
    pub region: Option<RegionSpec>,
}

/// A segment of the flat sheet.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SegmentSpec {
    /// Start.
    pub from: Point,
    /// End.
    pub to: Point,
}

/// An axis-aligned rectangle of the flat sheet.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RegionSpec {
    /// Lower-left corner.
    pub min: [f64; 2],
    /// Upper-right corner.
    pub max: [f64; 2],
}

/// `op = "settle"`: until equilibrium (at most `duration`), exactly `duration` with
/// `until_rest = false`, or exactly `steps` time steps of the solver's dt.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SettleStep {
    /// Longest (or exact) simulated time, seconds. Default 5.
    #[serde(default = "default_settle")]
    pub duration: f64,
    /// Stop at equilibrium. Default true.
    #[serde(default = "default_true")]
    pub until_rest: bool,
    /// Exactly this many time steps of dt, instead of `duration` (`until_rest` must then be
    /// false). The interactive window records free running this way: a count of steps is
    /// exact, where a duration summed from steps may differ from n·dt in its last bit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steps: Option<u64>,
}

fn default_settle() -> f64 {
    5.0
}

fn default_true() -> bool {
    true
}
