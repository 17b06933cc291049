//! FOLD 1.x import and export.
//!
//! [`read_fold`] turns a FOLD crease pattern into a sheet [`Mesh`]:
//!
//! - `vertices_coords` in 2D, or in 3D lying in one plane (within
//!   [`ImportOptions::tolerance_rel`]; a folded state is an error). The plane is mapped to 2D
//!   so that the file's faces are counter-clockwise ([`PlaneMap`]): Origami Simulator's x–z
//!   files map to `(u, v) = (x, −z)`. FOLD vertex `i` is [`VertexId`]`(i)`.
//! - `edges_vertices` with `edges_assignment`: B (outline), M, V, F, U (creases), C (a cut:
//!   accepted only along the outline, where it is boundary), J (join: a plain edge).
//!   Without `edges_assignment`, outline edges are B and the others take their letter from
//!   the fold angle's sign (U when there is none).
//! - `edges_foldAngle` in degrees, valley positive, `null` allowed; or the legacy
//!   `edges_foldAngles` in radians. Where no angle is given, M is −180, V 180, F and U 0.
//!   An angle whose sign contradicts the letter is an error.
//! - `faces_vertices`, optional: polygons, ear-clipped into triangles. Without it the faces
//!   are traced from the edges (the bounded faces of the planar graph).
//! - Every FOLD edge becomes a mesh edge ([`FoldPattern::edge_map`]); each M/V/F/U edge a
//!   [`Crease`](crate::Crease) whose [`FoldId`](crate::FoldId) is the FOLD edge index (or
//!   `shellfold:edges_fold` where the file has it); B edges must be exactly the sheet's
//!   outline; the diagonals that triangulate faces are plain.
//! - Metadata (`file_*`, `frame_title`, `frame_unit`, …) lands in [`FoldMeta`]; unknown keys,
//!   `file_frames` included, are kept in [`FoldPattern::extra`] (only the top-level frame is
//!   read); derived topology (`vertices_vertices`, `faces_edges`, `edges_faces`, orders, …)
//!   is dropped.
//!
//! Malformed input is a [`FoldError`] that names the key and index: missing keys, wrong types
//! or lengths, a `file_spec` other than 1.x, indices out of range, unknown letters, non-planar coordinates, coincident
//! vertices, duplicate edges, edges that cross, touch or overlap, faces that are not simple
//! polygons or overlap, B edges inside the sheet, outline edges that are not B, and JSON
//! syntax errors (with line and column).
//!
//! [`write_fold`] writes a mesh back as a FOLD 1.1 crease pattern, optionally with a folded
//! frame; reading it again gives the same mesh.

mod check;
mod error;
mod export;
mod faces;
mod import;
mod parse;
mod plane;

use std::path::Path;

use serde_json::{Map, Value};

use crate::{EdgeId, Mesh};

pub use error::FoldError;
pub use export::{to_string_pretty, write_fold, ExportOptions};
pub use plane::PlaneMap;

#[cfg(doc)]
use crate::VertexId;

/// Options of [`read_fold_with`].
#[derive(Copy, Clone, Debug)]
pub struct ImportOptions {
    /// Material length per FOLD length: every coordinate is multiplied by it (a FOLD file in
    /// centimetres imports in metres with 0.01). Default 1.
    pub scale: f64,
    /// Geometric tolerance relative to the diagonal of the pattern's bounding box: how far a
    /// 3D vertex may lie from the plane of the others, and how close two vertices (or a
    /// vertex and an edge it does not belong to) may come before they count as touching.
    /// Default 1e-6 (files written in single precision, like Origami Simulator's, are
    /// accurate to about 1e-7).
    pub tolerance_rel: f64,
}

impl Default for ImportOptions {
    fn default() -> Self {
        ImportOptions {
            scale: 1.0,
            tolerance_rel: 1e-6,
        }
    }
}

/// The metadata of a FOLD file (its `file_*` keys and the top-level frame's `frame_*` keys).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FoldMeta {
    /// `file_spec`: the FOLD version (1.0, 1.1, …).
    pub file_spec: Option<f64>,
    /// `file_creator`.
    pub file_creator: Option<String>,
    /// `file_author`.
    pub file_author: Option<String>,
    /// `file_title`.
    pub file_title: Option<String>,
    /// `file_description`.
    pub file_description: Option<String>,
    /// `file_classes`.
    pub file_classes: Vec<String>,
    /// `frame_title`.
    pub frame_title: Option<String>,
    /// `frame_description`.
    pub frame_description: Option<String>,
    /// `frame_classes` (Origami Simulator writes `foldedForm` even for a flat pattern; it is
    /// not used to decide anything).
    pub frame_classes: Vec<String>,
    /// `frame_attributes`.
    pub frame_attributes: Vec<String>,
    /// `frame_unit`: `"unit"` (unitless, the default), `"m"`, `"cm"`, `"mm"`, `"um"`,
    /// `"nm"`, `"in"`, `"pt"`.
    pub frame_unit: Option<String>,
}

impl FoldMeta {
    /// The title: `frame_title`, else `file_title`.
    pub fn title(&self) -> Option<&str> {
        self.frame_title.as_deref().or(self.file_title.as_deref())
    }

    /// The length of the file's unit in metres, for the physical units of the FOLD spec;
    /// `None` for `"unit"`, a missing unit or an unknown one.
    pub fn unit_in_metres(&self) -> Option<f64> {
        Some(match self.frame_unit.as_deref()? {
            "m" => 1.0,
            "cm" => 0.01,
            "mm" => 0.001,
            "um" => 1e-6,
            "nm" => 1e-9,
            "in" => 0.0254,
            "pt" => 0.0254 / 72.0,
            _ => return None,
        })
    }
}

/// An imported crease pattern.
#[derive(Clone, Debug)]
pub struct FoldPattern {
    /// The sheet. Its vertex `i` is FOLD vertex `i`, at `plane.to_uv(vertices_coords[i])`.
    pub mesh: Mesh,
    /// For each FOLD edge (index into `edges_vertices`), the mesh edges it became, in order
    /// along the edge (currently always exactly one).
    pub edge_map: Vec<Vec<EdgeId>>,
    /// For each mesh face, the face it triangulates: an index into `faces_vertices`, or into
    /// the faces traced from the edges when the file had none ([`FoldPattern::faces_traced`]).
    pub face_map: Vec<usize>,
    /// True when the file had no `faces_vertices` and the faces were traced from the edges.
    pub faces_traced: bool,
    /// The map from the file's coordinates to material coordinates (and back).
    pub plane: PlaneMap,
    /// Title, unit and the other metadata.
    pub meta: FoldMeta,
    /// Top-level keys the import does not interpret (custom keys, `file_frames`, …), as they
    /// were. Per-element ones (`vertices_*`, `edges_*`, `faces_*`) refer to the file's
    /// elements.
    pub extra: Map<String, Value>,
}

impl FoldPattern {
    /// Export options that write this pattern's title, unit and the unknown keys that do not
    /// depend on the file's element numbering (everything in [`FoldPattern::extra`] except
    /// `vertices_*`, `edges_*`, `faces_*` and `file_frames`). The unit is dropped when the
    /// import scaled the coordinates.
    pub fn export_options(&self) -> ExportOptions {
        let extra = self
            .extra
            .iter()
            .filter(|(k, _)| {
                !(k.starts_with("vertices_")
                    || k.starts_with("edges_")
                    || k.starts_with("faces_")
                    || k.as_str() == "file_frames")
            })
            .map(|(k, v)| (k.clone(), v.clone()))
            .collect();
        ExportOptions {
            title: self.meta.title().map(str::to_string),
            unit: if self.plane.scale == 1.0 {
                self.meta.frame_unit.clone()
            } else {
                None
            },
            extra,
            ..ExportOptions::default()
        }
    }
}

/// Reads a FOLD 1.x crease pattern with default [`ImportOptions`].
///
/// # Errors
/// [`FoldError`] naming the key and index of what is wrong; see the [module](self) docs.
pub fn read_fold(json_text: &str) -> Result<FoldPattern, FoldError> {
    read_fold_with(json_text, &ImportOptions::default())
}

/// Reads a FOLD 1.x crease pattern.
///
/// # Errors
/// [`FoldError`] naming the key and index of what is wrong; see the [module](self) docs.
pub fn read_fold_with(json_text: &str, opts: &ImportOptions) -> Result<FoldPattern, FoldError> {
    let text = json_text.strip_prefix('\u{feff}').unwrap_or(json_text);
    // serde_json's errors carry line and column; its `float_roundtrip` feature (on in this
    // workspace) reads every number exactly.
    let doc: Value = serde_json::from_str(text)?;
    read_fold_value(doc, opts)
}

/// Reads a FOLD 1.x crease pattern from an already parsed JSON document.
///
/// # Errors
/// As [`read_fold_with`].
pub fn read_fold_value(doc: Value, opts: &ImportOptions) -> Result<FoldPattern, FoldError> {
    import::build(parse::parse(doc)?, opts)
}

/// Reads a FOLD file with default [`ImportOptions`].
///
/// # Errors
/// [`FoldError::Io`] when the file cannot be read, else as [`read_fold`].
pub fn read_fold_file(path: impl AsRef<Path>) -> Result<FoldPattern, FoldError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|source| FoldError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    read_fold(&text)
}

/// Writes [`write_fold`]'s document to a file, indented.
///
/// # Errors
/// [`FoldError::Io`] when the file cannot be written; as [`write_fold`].
pub fn write_fold_file(
    path: impl AsRef<Path>,
    mesh: &Mesh,
    opts: &ExportOptions,
) -> Result<(), FoldError> {
    let path = path.as_ref();
    std::fs::write(path, to_string_pretty(mesh, opts)?).map_err(|source| FoldError::Io {
        path: path.to_path_buf(),
        source,
    })
}
