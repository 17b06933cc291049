//! JSON to typed arrays: keys, types, lengths and index ranges. No geometry here.

use serde_json::{Map, Value};

use super::error::{describe, FoldError};
use super::FoldMeta;

/// An `edges_assignment` letter.
#[derive(Copy, Clone, PartialEq, Eq, Debug)]
pub(crate) enum Letter {
    B,
    M,
    V,
    F,
    U,
    C,
    J,
}

impl Letter {
    fn parse(s: &str) -> Option<Letter> {
        Some(match s {
            "B" | "b" => Letter::B,
            "M" | "m" => Letter::M,
            "V" | "v" => Letter::V,
            "F" | "f" => Letter::F,
            "U" | "u" => Letter::U,
            "C" | "c" => Letter::C,
            "J" | "j" => Letter::J,
            _ => return None,
        })
    }

    pub(crate) fn as_str(self) -> &'static str {
        match self {
            Letter::B => "B",
            Letter::M => "M",
            Letter::V => "V",
            Letter::F => "F",
            Letter::U => "U",
            Letter::C => "C",
            Letter::J => "J",
        }
    }
}

/// Our own `shellfold:edges_kind`.
#[derive(Copy, Clone, PartialEq, Eq, Debug)]
pub(crate) enum SfKind {
    Plain,
    Crease,
    Boundary,
}

/// The typed content of a FOLD file's top-level frame.
#[derive(Debug)]
pub(crate) struct Raw {
    /// Coordinates, padded with z = 0 for 2D files.
    pub coords: Vec<[f64; 3]>,
    /// 2 or 3.
    pub dim: usize,
    pub edges: Vec<[usize; 2]>,
    pub assignment: Option<Vec<Letter>>,
    /// Degrees, valley positive, `None` where null (or where the key is absent: all `None`).
    pub angles: Vec<Option<f64>>,
    /// The key the angles came from, for messages.
    pub angles_key: &'static str,
    pub faces: Option<Vec<Vec<usize>>>,
    pub sf_fold: Option<Vec<Option<u32>>>,
    pub sf_kind: Option<Vec<Option<SfKind>>>,
    pub meta: FoldMeta,
    pub extra: Map<String, Value>,
}

/// Keys describing topology that the import rebuilds (and would be stale after triangulation):
/// dropped rather than kept.
const DERIVED: &[&str] = &[
    "vertices_vertices",
    "vertices_edges",
    "vertices_faces",
    "edges_faces",
    "edges_length",
    "edges_lengths",
    "faces_edges",
    "faces_faces",
    "faceOrders",
    "edgeOrders",
];

fn type_err(at: impl Into<String>, expected: &'static str, v: &Value) -> FoldError {
    FoldError::Type {
        at: at.into(),
        expected,
        found: describe(v),
    }
}

fn array<'a>(v: &'a Value, at: &dyn Fn() -> String) -> Result<&'a Vec<Value>, FoldError> {
    v.as_array().ok_or_else(|| type_err(at(), "an array", v))
}

fn number(v: &Value, at: &dyn Fn() -> String) -> Result<f64, FoldError> {
    v.as_f64().ok_or_else(|| type_err(at(), "a number", v))
}

/// A non-negative integer (integral floats such as `3.0` are accepted).
fn index(v: &Value, at: &dyn Fn() -> String) -> Result<u64, FoldError> {
    if let Some(i) = v.as_u64() {
        return Ok(i);
    }
    match v.as_f64() {
        Some(f) if f >= 0.0 && f.fract() == 0.0 && f < 9.0e15 => Ok(f as u64),
        _ => Err(type_err(at(), "a non-negative integer index", v)),
    }
}

fn vertex_index(v: &Value, at: &dyn Fn() -> String, n_vertices: usize) -> Result<usize, FoldError> {
    let i = index(v, at)?;
    if i >= n_vertices as u64 {
        return Err(FoldError::Index {
            at: at(),
            what: "vertex",
            index: i,
            count: n_vertices,
        });
    }
    Ok(i as usize)
}

fn string(obj: &mut Map<String, Value>, key: &'static str) -> Result<Option<String>, FoldError> {
    match obj.remove(key) {
        None | Some(Value::Null) => Ok(None),
        Some(Value::String(s)) => Ok(Some(s)),
        Some(v) => Err(type_err(key, "a string", &v)),
    }
}

fn strings(obj: &mut Map<String, Value>, key: &'static str) -> Result<Vec<String>, FoldError> {
    match obj.remove(key) {
        None | Some(Value::Null) => Ok(Vec::new()),
        Some(Value::Array(a)) => a
            .into_iter()
            .enumerate()
            .map(|(i, v)| match v {
                Value::String(s) => Ok(s),
                v => Err(type_err(format!("{key}[{i}]"), "a string", &v)),
            })
            .collect(),
        // A single string where a list is expected: accept it as a list of one.
        Some(Value::String(s)) => Ok(vec![s]),
        Some(v) => Err(type_err(key, "an array of strings", &v)),
    }
}

/// Checks that a per-edge array has one entry per edge.
fn per_edge<'a>(
    v: &'a Value,
    key: &'static str,
    n_edges: usize,
) -> Result<&'a Vec<Value>, FoldError> {
    let a = array(v, &|| key.to_string())?;
    if a.len() != n_edges {
        return Err(FoldError::Length {
            key,
            len: a.len(),
            other: "edges_vertices",
            other_len: n_edges,
        });
    }
    Ok(a)
}

/// Reads the top-level frame of a parsed FOLD document.
pub(crate) fn parse(doc: Value) -> Result<Raw, FoldError> {
    let mut obj = match doc {
        Value::Object(o) => o,
        v => {
            return Err(FoldError::NotAnObject {
                found: describe(&v),
            })
        }
    };
    let frames_hint = if obj.contains_key("file_frames") {
        " (only the top-level frame is read; its geometry cannot come from file_frames alone)"
    } else {
        ""
    };
    let missing = |key: &'static str| FoldError::MissingKey {
        key,
        hint: frames_hint.to_string(),
    };

    // Metadata.
    let file_spec = match obj.remove("file_spec") {
        None | Some(Value::Null) => None,
        Some(Value::Number(n)) => n.as_f64(),
        Some(Value::String(s)) => match s.trim().parse::<f64>() {
            Ok(f) => Some(f),
            Err(_) => return Err(type_err("file_spec", "a version number", &Value::String(s))),
        },
        Some(v) => return Err(type_err("file_spec", "a version number", &v)),
    };
    if let Some(spec) = file_spec {
        if !(1.0..2.0).contains(&spec) {
            return Err(FoldError::Value {
                at: "file_spec".into(),
                why: format!("is {spec}; only FOLD 1.x is supported"),
            });
        }
    }
    let meta = FoldMeta {
        file_spec,
        file_creator: string(&mut obj, "file_creator")?,
        file_author: string(&mut obj, "file_author")?,
        file_title: string(&mut obj, "file_title")?,
        file_description: string(&mut obj, "file_description")?,
        file_classes: strings(&mut obj, "file_classes")?,
        frame_title: string(&mut obj, "frame_title")?,
        frame_description: string(&mut obj, "frame_description")?,
        frame_classes: strings(&mut obj, "frame_classes")?,
        frame_attributes: strings(&mut obj, "frame_attributes")?,
        frame_unit: string(&mut obj, "frame_unit")?,
    };

    // vertices_coords.
    let vc = obj
        .remove("vertices_coords")
        .ok_or_else(|| missing("vertices_coords"))?;
    let vc = array(&vc, &|| "vertices_coords".into())?;
    let mut dim = 0usize;
    let mut coords = Vec::with_capacity(vc.len());
    for (i, p) in vc.iter().enumerate() {
        let at = || format!("vertices_coords[{i}]");
        let p = array(p, &at)?;
        if p.len() != 2 && p.len() != 3 {
            return Err(FoldError::Value {
                at: at(),
                why: format!("has {} coordinates; only 2D and 3D are supported", p.len()),
            });
        }
        if i == 0 {
            dim = p.len();
        } else if p.len() != dim {
            return Err(FoldError::Value {
                at: at(),
                why: format!(
                    "has {} coordinates, but vertices_coords[0] has {dim}",
                    p.len()
                ),
            });
        }
        let mut q = [0.0; 3];
        for (k, c) in p.iter().enumerate() {
            q[k] = number(c, &|| format!("vertices_coords[{i}][{k}]"))?;
        }
        coords.push(q);
    }
    if coords.len() < 3 {
        return Err(FoldError::Value {
            at: "vertices_coords".into(),
            why: format!("has {} vertices; a sheet needs at least 3", coords.len()),
        });
    }
    let nv = coords.len();

    // edges_vertices.
    let ev = obj
        .remove("edges_vertices")
        .ok_or_else(|| missing("edges_vertices"))?;
    let ev = array(&ev, &|| "edges_vertices".into())?;
    let mut edges = Vec::with_capacity(ev.len());
    for (i, e) in ev.iter().enumerate() {
        let at = || format!("edges_vertices[{i}]");
        let e = array(e, &at)?;
        if e.len() != 2 {
            return Err(FoldError::Value {
                at: at(),
                why: format!("has {} vertices; an edge has 2", e.len()),
            });
        }
        let u = vertex_index(&e[0], &at, nv)?;
        let v = vertex_index(&e[1], &at, nv)?;
        if u == v {
            return Err(FoldError::Value {
                at: at(),
                why: format!("joins vertex {u} to itself"),
            });
        }
        edges.push([u, v]);
    }
    if edges.is_empty() {
        return Err(FoldError::Value {
            at: "edges_vertices".into(),
            why: "is empty".into(),
        });
    }
    let ne = edges.len();

    // edges_assignment.
    let assignment = match obj.remove("edges_assignment") {
        None | Some(Value::Null) => None,
        Some(v) => {
            let a = per_edge(&v, "edges_assignment", ne)?;
            let mut out = Vec::with_capacity(ne);
            for (i, l) in a.iter().enumerate() {
                let s = l
                    .as_str()
                    .ok_or_else(|| type_err(format!("edges_assignment[{i}]"), "a letter", l))?;
                out.push(Letter::parse(s).ok_or_else(|| FoldError::Assignment {
                    index: i,
                    letter: s.to_string(),
                })?);
            }
            Some(out)
        }
    };

    // edges_foldAngle (degrees) or the legacy edges_foldAngles (radians).
    let (angle_val, angles_key, radians) = match obj.remove("edges_foldAngle") {
        Some(v) if !v.is_null() => {
            // The legacy key alongside the current one is redundant: drop it.
            obj.remove("edges_foldAngles");
            (Some(v), "edges_foldAngle", false)
        }
        _ => match obj.remove("edges_foldAngles") {
            Some(v) if !v.is_null() => (Some(v), "edges_foldAngles", true),
            _ => (None, "edges_foldAngle", false),
        },
    };
    let mut angles = vec![None; ne];
    if let Some(v) = angle_val {
        let a = per_edge(&v, angles_key, ne)?;
        for (i, x) in a.iter().enumerate() {
            if x.is_null() {
                continue;
            }
            let at = || format!("{angles_key}[{i}]");
            let x = number(x, &at)?;
            let (deg, limit) = if radians {
                (x.to_degrees(), std::f64::consts::PI)
            } else {
                (x, 180.0)
            };
            if x.abs() > limit * (1.0 + 1e-9) {
                return Err(FoldError::Value {
                    at: at(),
                    why: if radians {
                        format!("is {x}, outside [-π, π] (the legacy edges_foldAngles is read in radians)")
                    } else {
                        format!("is {x}, outside [-180, 180] degrees")
                    },
                });
            }
            angles[i] = Some(deg.clamp(-180.0, 180.0));
        }
    }

    // faces_vertices.
    let faces = match obj.remove("faces_vertices") {
        None | Some(Value::Null) => None,
        Some(v) => {
            let a = array(&v, &|| "faces_vertices".into())?;
            let mut out = Vec::with_capacity(a.len());
            for (f, face) in a.iter().enumerate() {
                let at = || format!("faces_vertices[{f}]");
                let face = array(face, &at)?;
                let mut vs = Vec::with_capacity(face.len());
                for x in face {
                    vs.push(vertex_index(x, &at, nv)?);
                }
                out.push(vs);
            }
            if out.is_empty() {
                None
            } else {
                Some(out)
            }
        }
    };

    // Our own keys.
    let sf_fold = match obj.remove("shellfold:edges_fold") {
        None | Some(Value::Null) => None,
        Some(v) => {
            let a = per_edge(&v, "shellfold:edges_fold", ne)?;
            let mut out = Vec::with_capacity(ne);
            for (i, x) in a.iter().enumerate() {
                out.push(if x.is_null() {
                    None
                } else {
                    let id = index(x, &|| format!("shellfold:edges_fold[{i}]"))?;
                    Some(u32::try_from(id).map_err(|_| FoldError::Value {
                        at: format!("shellfold:edges_fold[{i}]"),
                        why: format!("is {id}, too large for a fold id"),
                    })?)
                });
            }
            Some(out)
        }
    };
    let sf_kind = match obj.remove("shellfold:edges_kind") {
        None | Some(Value::Null) => None,
        Some(v) => {
            let a = per_edge(&v, "shellfold:edges_kind", ne)?;
            let mut out = Vec::with_capacity(ne);
            for (i, x) in a.iter().enumerate() {
                out.push(match x.as_str() {
                    _ if x.is_null() => None,
                    Some("plain") => Some(SfKind::Plain),
                    Some("crease") => Some(SfKind::Crease),
                    Some("boundary") => Some(SfKind::Boundary),
                    _ => {
                        return Err(type_err(
                            format!("shellfold:edges_kind[{i}]"),
                            "\"plain\", \"crease\" or \"boundary\"",
                            x,
                        ))
                    }
                });
            }
            Some(out)
        }
    };

    for k in DERIVED {
        obj.remove(*k);
    }
    Ok(Raw {
        coords,
        dim,
        edges,
        assignment,
        angles,
        angles_key,
        faces,
        sf_fold,
        sf_kind,
        meta,
        extra: obj,
    })
}
