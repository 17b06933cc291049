//! A sheet mesh as a FOLD 1.1 crease pattern.

use serde_json::{json, Map, Value};

use super::FoldError;
use crate::{EdgeKind, Mesh};

/// What [`write_fold`] writes besides the mesh.
#[derive(Clone, Debug, Default)]
pub struct ExportOptions {
    /// Write the edges of the triangulation (plain edges) as `"J"` (join, FOLD 1.2) instead
    /// of `"F"` (flat crease, understood by every FOLD 1.x reader). Either way
    /// `shellfold:edges_kind` tells them apart from real flat creases.
    pub triangulation_as_join: bool,
    /// `frame_title`.
    pub title: Option<String>,
    /// `frame_unit`; `None` writes `"m"` (material coordinates are metres).
    pub unit: Option<String>,
    /// A folded state to add as `file_frames[0]` (`foldedForm`, inheriting from the crease
    /// pattern): 3D positions, one per mesh vertex.
    pub folded_positions: Option<Vec<[f64; 3]>>,
    /// Measured fold angles of the folded state in degrees (valley positive), one per mesh
    /// edge, written as that frame's `edges_foldAngle`.
    pub folded_angles_deg: Option<Vec<f64>>,
    /// More top-level keys to write as they are (e.g. [`crate::fold_format::FoldPattern`]'s
    /// unknown keys). Keys that `write_fold` writes itself take precedence.
    pub extra: Map<String, Value>,
}

/// The FOLD 1.1 crease pattern of `mesh`: `vertices_coords` (2D material coordinates),
/// `edges_vertices`, `edges_assignment` (B for the outline; M, V, F, U for creases; F, or J
/// with [`ExportOptions::triangulation_as_join`], for plain edges), `edges_foldAngle` (the
/// crease target in degrees, 0 for plain and boundary edges), `faces_vertices` (the
/// counter-clockwise triangles), and `shellfold:edges_fold` (the [`crate::FoldId`] of each
/// crease edge, null otherwise) and `shellfold:edges_kind` (`"plain"`, `"crease"`,
/// `"boundary"`), which [`crate::fold_format::read_fold`] uses to restore the mesh exactly.
/// FOLD vertex, edge and face indices are the mesh's.
///
/// Non-finite numbers (which JSON cannot hold) are written as null.
///
/// # Errors
/// [`FoldError::Length`] when `folded_positions` does not have one entry per vertex or
/// `folded_angles_deg` one per edge.
pub fn write_fold(mesh: &Mesh, opts: &ExportOptions) -> Result<Value, FoldError> {
    let mut obj = opts.extra.clone();
    let ne = mesh.n_edges();
    let mut ev = Vec::with_capacity(ne);
    let mut ea = Vec::with_capacity(ne);
    let mut angle = Vec::with_capacity(ne);
    let mut fold = Vec::with_capacity(ne);
    let mut kind = Vec::with_capacity(ne);
    let plain_letter = if opts.triangulation_as_join { "J" } else { "F" };
    for e in mesh.edges() {
        let [a, b] = mesh.edge_vertices(e);
        ev.push(json!([a.0, b.0]));
        match mesh.edge_kind(e) {
            EdgeKind::Boundary => {
                ea.push(json!("B"));
                angle.push(json!(0.0));
                fold.push(Value::Null);
                kind.push(json!("boundary"));
            }
            EdgeKind::Plain => {
                ea.push(json!(plain_letter));
                angle.push(json!(0.0));
                fold.push(Value::Null);
                kind.push(json!("plain"));
            }
            EdgeKind::Crease(c) => {
                ea.push(json!(c.assignment.letter().to_string()));
                angle.push(Value::from(c.angle_deg));
                fold.push(json!(c.fold.0));
                kind.push(json!("crease"));
            }
        }
    }
    let coords: Vec<Value> = mesh
        .uvs()
        .iter()
        .map(|p| Value::Array(vec![Value::from(p[0]), Value::from(p[1])]))
        .collect();
    let faces: Vec<Value> = mesh
        .faces()
        .map(|f| {
            let [a, b, c] = mesh.face_vertices(f);
            json!([a.0, b.0, c.0])
        })
        .collect();
    let mut put = |k: &str, v: Value| {
        obj.insert(k.to_string(), v);
    };
    put("file_spec", json!(1.1));
    put("file_creator", json!("shellfold"));
    put("file_classes", json!(["singleModel"]));
    if let Some(t) = &opts.title {
        put("frame_title", json!(t));
    }
    put("frame_classes", json!(["creasePattern"]));
    put("frame_attributes", json!(["2D"]));
    put("frame_unit", json!(opts.unit.as_deref().unwrap_or("m")));
    put("vertices_coords", Value::Array(coords));
    put("edges_vertices", Value::Array(ev));
    put("edges_assignment", Value::Array(ea));
    put("edges_foldAngle", Value::Array(angle));
    put("faces_vertices", Value::Array(faces));
    put("shellfold:edges_fold", Value::Array(fold));
    put("shellfold:edges_kind", Value::Array(kind));
    if opts.folded_positions.is_some() || opts.folded_angles_deg.is_some() {
        let mut frame = Map::new();
        frame.insert("frame_classes".into(), json!(["foldedForm"]));
        frame.insert("frame_attributes".into(), json!(["3D"]));
        frame.insert("frame_parent".into(), json!(0));
        frame.insert("frame_inherit".into(), json!(true));
        if let Some(p) = &opts.folded_positions {
            if p.len() != mesh.n_vertices() {
                return Err(FoldError::Length {
                    key: "folded_positions",
                    len: p.len(),
                    other: "vertices_coords",
                    other_len: mesh.n_vertices(),
                });
            }
            let c: Vec<Value> = p
                .iter()
                .map(|q| Value::Array(q.iter().map(|&x| Value::from(x)).collect()))
                .collect();
            frame.insert("vertices_coords".into(), Value::Array(c));
        }
        if let Some(a) = &opts.folded_angles_deg {
            if a.len() != ne {
                return Err(FoldError::Length {
                    key: "folded_angles_deg",
                    len: a.len(),
                    other: "edges_vertices",
                    other_len: ne,
                });
            }
            let a: Vec<Value> = a.iter().map(|&x| Value::from(x)).collect();
            frame.insert("edges_foldAngle".into(), Value::Array(a));
        }
        put("file_frames", json!([Value::Object(frame)]));
    }
    Ok(Value::Object(obj))
}

/// [`write_fold`] as indented JSON text.
///
/// # Errors
/// As [`write_fold`].
pub fn to_string_pretty(mesh: &Mesh, opts: &ExportOptions) -> Result<String, FoldError> {
    // Serialising a `Value` cannot fail: its keys are strings.
    Ok(serde_json::to_string_pretty(&write_fold(mesh, opts)?).unwrap_or_default())
}
