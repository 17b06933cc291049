//! Fold scripts: the serde types of the TOML/JSON format (`docs/script-format.md`), their
//! validation (errors name the file, the step and, for TOML, the line), and applying a
//! script to a [`crate::Simulation`] — a loop over its calls that the CLI and Python share.

mod apply;
mod input;
mod parse;
mod pattern;
mod types;

pub use apply::{
    apply, begin_step, build, cut_all_folds, fold_lines, pin_points, pin_region, pin_segment,
    run_for, ScriptEvent, StepRun,
};
pub use input::{is_pattern, load_input, pattern_document, Input};
pub use parse::{parse_script, resolve, ScriptError};
pub use pattern::{pattern_script, pattern_sheet, PatternRun};
pub use types::{
    default_edge_length, AddVertexStep, ContactSpec, CreaseSpec, FoldAllStep, FoldCreasesStep,
    FoldStep, FoldThroughStep, MaterialSpec, MeshSpec, PaperSpec, PinSpec, Point, RegionSpec,
    Script, SegmentSpec, SettleStep, SolverSpec, Step, ViewTable, DEFAULT_DT,
};
