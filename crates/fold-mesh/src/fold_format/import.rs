//! Typed FOLD arrays to a sheet mesh: plane, geometric checks, faces, triangulation, kinds.

use std::collections::HashMap;

use crate::geom::{polygon_area, P2};
use crate::{ear_clip, Assignment, Crease, EdgeKind, FaceId, FoldId, Mesh, VertexId};

use super::check;
use super::error::FoldError;
use super::faces;
use super::parse::{Letter, Raw, SfKind};
use super::plane::PlaneMap;
use super::{FoldPattern, ImportOptions};

pub(crate) fn build(mut raw: Raw, opts: &ImportOptions) -> Result<FoldPattern, FoldError> {
    if !(opts.scale.is_finite() && opts.scale > 0.0) {
        return Err(FoldError::Pattern(format!(
            "import scale {} must be positive and finite",
            opts.scale
        )));
    }
    let tol_rel = if opts.tolerance_rel.is_finite() {
        opts.tolerance_rel.max(0.0)
    } else {
        0.0
    };
    let ne = raw.edges.len();
    let nv = raw.coords.len();

    // 2D material coordinates.
    let plane = if raw.dim == 2 {
        PlaneMap::identity_2d(opts.scale)
    } else {
        PlaneMap::fit(&raw.coords, raw.faces.as_deref(), tol_rel, opts.scale)?
    };
    let uv: Vec<P2> = raw.coords.iter().map(|&p| plane.to_uv(p)).collect();
    if let Some(i) = uv
        .iter()
        .position(|p| !(p[0].is_finite() && p[1].is_finite()))
    {
        return Err(FoldError::Value {
            at: format!("vertices_coords[{i}]"),
            why: "is too large to handle".into(),
        });
    }

    // Geometry of the pattern.
    let tol = check::tolerance(&uv, tol_rel);
    check::coincident_vertices(&uv, tol)?;
    check::duplicate_edges(&raw.edges)?;
    check::intersections(&uv, &raw.edges, tol)?;

    // Faces: given, or traced from the edges.
    let is_outline: Vec<bool> = match &raw.assignment {
        Some(a) => a
            .iter()
            .map(|l| matches!(l, Letter::B | Letter::C))
            .collect(),
        None => vec![false; ne],
    };
    let traced = raw.faces.is_none();
    let polys = match raw.faces.take() {
        Some(f) => f,
        None => faces::trace(&uv, &raw.edges, &is_outline)?,
    };
    let face_name = |fi: usize| {
        if traced {
            format!(
                "the face traced from the edges through vertices {:?}",
                polys[fi]
            )
        } else {
            format!("faces_vertices[{fi}]")
        }
    };
    let mut used = vec![false; nv];
    let mut sides: HashMap<(usize, usize), usize> = HashMap::new();
    let mut tris: Vec<[u32; 3]> = Vec::new();
    let mut face_map: Vec<usize> = Vec::new();
    for (fi, poly) in polys.iter().enumerate() {
        if !traced {
            check::simple_polygon(&uv, poly, tol).map_err(|why| FoldError::Face {
                at: face_name(fi),
                why,
            })?;
        }
        let pts: Vec<P2> = poly.iter().map(|&v| uv[v]).collect();
        let ccw = polygon_area(&pts) > 0.0;
        let n = poly.len();
        for k in 0..n {
            used[poly[k]] = true;
            let (a, b) = (poly[k], poly[(k + 1) % n]);
            let side = if ccw { (a, b) } else { (b, a) };
            if let Some(other) = sides.insert(side, fi) {
                return Err(FoldError::Face {
                    at: face_name(fi),
                    why: format!(
                        "it overlaps {}: both lie on the same side of their common side {}–{}",
                        face_name(other),
                        side.0,
                        side.1
                    ),
                });
            }
        }
        let idx: Vec<u32> = poly.iter().map(|&v| v as u32).collect();
        let t = ear_clip(&uv, &idx).map_err(|why| FoldError::Face {
            at: face_name(fi),
            why,
        })?;
        face_map.extend(std::iter::repeat_n(fi, t.len()));
        tris.extend(t);
    }
    if let Some(v) = used.iter().position(|&u| !u) {
        return Err(FoldError::Pattern(format!(
            "vertex {v} is not used by any face{}",
            if traced {
                " (it only touches edges that bound no face)"
            } else {
                " of faces_vertices"
            }
        )));
    }
    if nv > u32::MAX as usize / 2 || tris.len() > u32::MAX as usize / 4 {
        return Err(FoldError::Pattern("the pattern is too large".into()));
    }
    let mut mesh = Mesh::from_triangles(uv, &tris).map_err(|e| FoldError::Mesh {
        context: format!(
            "the faces do not form one sheet ({} triangles from {} faces)",
            tris.len(),
            polys.len()
        ),
        source: e,
    })?;
    connected(&mesh, &face_map, &face_name)?;

    // Edge kinds.
    let mut covered = vec![false; mesh.n_edges()];
    let mut edge_map = Vec::with_capacity(ne);
    for (i, &[u, v]) in raw.edges.iter().enumerate() {
        let h = mesh
            .halfedge_between(VertexId(u as u32), VertexId(v as u32))
            .ok_or_else(|| {
                FoldError::Pattern(format!(
                    "edges_vertices[{i}] (vertices {u}–{v}) is not a side of any face{}",
                    if traced { "" } else { " of faces_vertices" }
                ))
            })?;
        let e = h.edge();
        covered[e.idx()] = true;
        edge_map.push(vec![e]);
        let boundary = mesh.is_boundary_edge(e);
        let angle = raw.angles[i];
        let letter = match &raw.assignment {
            Some(a) => a[i],
            None if boundary => Letter::B,
            None => match angle {
                Some(x) if x > 0.0 => Letter::V,
                Some(x) if x < 0.0 => Letter::M,
                Some(_) => Letter::F,
                None => Letter::U,
            },
        };
        let place = format!("edges_vertices[{i}] (vertices {u}–{v})");
        let sf = raw.sf_kind.as_ref().and_then(|k| k[i]);
        let kind = match letter {
            Letter::B | Letter::C => {
                if !boundary {
                    return Err(FoldError::Pattern(if letter == Letter::B {
                        format!("{place} is assigned B (boundary) but has faces on both sides")
                    } else {
                        format!("{place} is a cut (C) through the inside of the sheet: cuts are not supported (only cuts along the sheet's outline, which are plain boundary)")
                    }));
                }
                if matches!(sf, Some(SfKind::Plain | SfKind::Crease)) {
                    return Err(kind_conflict(i, letter));
                }
                EdgeKind::Boundary
            }
            _ if boundary => {
                let l = letter.as_str();
                let why = format!("lies on the sheet's outline but is assigned {l}");
                return Err(FoldError::Pattern(format!(
                    "{place} {why}; outline edges must be B"
                )));
            }
            Letter::J => {
                if matches!(sf, Some(SfKind::Crease | SfKind::Boundary)) {
                    return Err(kind_conflict(i, letter));
                }
                EdgeKind::Plain
            }
            Letter::M | Letter::V | Letter::F | Letter::U => match sf {
                Some(SfKind::Boundary) => return Err(kind_conflict(i, letter)),
                Some(SfKind::Plain) if matches!(letter, Letter::M | Letter::V) => {
                    return Err(kind_conflict(i, letter))
                }
                Some(SfKind::Plain) => EdgeKind::Plain,
                _ => EdgeKind::Crease(crease(&raw, i, letter, angle)?),
            },
        };
        if let EdgeKind::Crease(_) = kind {
            mesh.set_edge_kind(e, kind).map_err(|err| FoldError::Mesh {
                context: place,
                source: err,
            })?;
        }
    }
    for e in mesh.edges() {
        if mesh.is_boundary_edge(e) && !covered[e.idx()] {
            let [a, b] = mesh.edge_vertices(e);
            return Err(FoldError::Pattern(format!(
                "the sheet's outline runs along vertices {}–{}, which are not joined by an edge in edges_vertices (outline edges must be listed and assigned B)",
                a.0, b.0
            )));
        }
    }
    mesh.validate()
        .map_err(|msg| FoldError::Pattern(format!("the imported sheet is invalid: {msg}")))?;
    Ok(FoldPattern {
        mesh,
        edge_map,
        face_map,
        faces_traced: traced,
        plane,
        meta: raw.meta,
        extra: raw.extra,
    })
}

fn kind_conflict(i: usize, letter: Letter) -> FoldError {
    FoldError::Value {
        at: format!("shellfold:edges_kind[{i}]"),
        why: format!("contradicts edges_assignment[{i}] = {}", letter.as_str()),
    }
}

/// The crease of FOLD edge `i`: assignment from the letter, angle from the file (checked
/// against the letter) or derived from it.
fn crease(raw: &Raw, i: usize, letter: Letter, angle: Option<f64>) -> Result<Crease, FoldError> {
    let assignment = match letter {
        Letter::M => Assignment::Mountain,
        Letter::V => Assignment::Valley,
        Letter::F => Assignment::Flat,
        _ => Assignment::Unassigned,
    };
    let angle_deg = match angle {
        None => match assignment {
            Assignment::Mountain => -180.0,
            Assignment::Valley => 180.0,
            _ => 0.0,
        },
        Some(a) => {
            let bad = match assignment {
                Assignment::Mountain => a > 0.0,
                Assignment::Valley => a < 0.0,
                Assignment::Flat => a != 0.0,
                Assignment::Unassigned => false,
            };
            if bad {
                return Err(FoldError::Value {
                    at: format!("{}[{i}]", raw.angles_key),
                    why: format!(
                        "is {a} degrees, which contradicts edges_assignment[{i}] = {} (valley angles are positive, mountain negative, flat zero)",
                        letter.as_str()
                    ),
                });
            }
            a
        }
    };
    let fold = match &raw.sf_fold {
        None => FoldId(i as u32),
        Some(ids) => FoldId(ids[i].ok_or_else(|| FoldError::Value {
            at: format!("shellfold:edges_fold[{i}]"),
            why: "is null, but the edge is a crease".into(),
        })?),
    };
    Ok(Crease {
        fold,
        assignment,
        angle_deg,
    })
}

/// All faces must be reachable from the first across interior edges.
fn connected(
    mesh: &Mesh,
    face_map: &[usize],
    face_name: &dyn Fn(usize) -> String,
) -> Result<(), FoldError> {
    let mut seen = vec![false; mesh.n_faces()];
    let mut stack = vec![FaceId(0)];
    seen[0] = true;
    while let Some(f) = stack.pop() {
        for h in mesh.face_halfedges(f) {
            if let Some(g) = mesh.face_of(h.twin()) {
                if !seen[g.idx()] {
                    seen[g.idx()] = true;
                    stack.push(g);
                }
            }
        }
    }
    if let Some(f) = seen.iter().position(|&s| !s) {
        return Err(FoldError::Pattern(format!(
            "the faces form more than one piece: {} is not connected to {}",
            face_name(face_map[f]),
            face_name(face_map[0])
        )));
    }
    Ok(())
}
