//! Helpers shared by the end-to-end tests.

use std::path::Path;

/// One edge of a result FOLD file: its assignment letter, the angle measured in the folded
/// frame and the target angle (degrees).
pub struct EdgeResult {
    /// `B`, `M`, `V`, `F` or `U`.
    pub kind: String,
    /// `file_frames[0].edges_foldAngle`.
    pub measured: f64,
    /// `edges_foldAngle`.
    pub target: f64,
}

/// Reads a FOLD file written by `shellfold run`: the document and every edge's result.
pub fn read_result(path: &Path) -> (serde_json::Value, Vec<EdgeResult>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let doc: serde_json::Value = serde_json::from_str(&text).unwrap();
    let measured = doc["file_frames"][0]["edges_foldAngle"].as_array().unwrap();
    let target = doc["edges_foldAngle"].as_array().unwrap();
    let kind = doc["edges_assignment"].as_array().unwrap();
    let edges = (0..kind.len())
        .map(|i| EdgeResult {
            kind: kind[i].as_str().unwrap().to_string(),
            measured: measured[i].as_f64().unwrap(),
            target: target[i].as_f64().unwrap(),
        })
        .collect();
    (doc, edges)
}

/// The mountain and valley edges.
pub fn creases(edges: &[EdgeResult]) -> impl Iterator<Item = &EdgeResult> {
    edges.iter().filter(|e| e.kind == "M" || e.kind == "V")
}
