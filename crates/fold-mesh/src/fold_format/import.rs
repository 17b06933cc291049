//! Typed FOLD arrays to a sheet mesh: plane, geometric checks, faces, triangulation, kinds.

use std::collections::HashMap;

use crate::geom::{polygon_area, P2};
use crate::{ear_clip, Assignment, Crease, EdgeId, EdgeKind, FaceId, FoldId, Mesh, VertexId};

use super::check;
use super::error::FoldError;
use super::faces;
use super::parse::{Letter, Raw, SfKind};
use super::plane::PlaneMap;
use super::{FoldPattern, ImportOptions};

/// Builds the sheet mesh of a parsed FOLD file: material coordinates, geometric checks,
/// faces (given or traced), their triangulation, then the kind of every edge.
pub(crate) fn build(mut raw: Raw, opts: &ImportOptions) -> Result<FoldPattern, FoldError> {
    let tol_rel = relative_tolerance(opts)?;
    let (plane, uv) = material_coords(&raw, opts.scale, tol_rel)?;
    let tol = check_geometry(&raw, &uv, tol_rel)?;
    let faces = Faces::new(&mut raw, &uv)?;
    let tris = triangulate(&faces, &uv, tol)?;
    faces.check_all_vertices_used(uv.len())?;
    let mut mesh = sheet(uv, &tris, &faces)?;
    connected(&mesh, &tris.face_map, &|fi| faces.name(fi))?;
    let edge_map = set_edge_kinds(&mut mesh, &raw, faces.traced)?;
    check_outline_listed(&mesh, &edge_map)?;
    mesh.validate()
        .map_err(|msg| FoldError::Pattern(format!("the imported sheet is invalid: {msg}")))?;
    Ok(FoldPattern {
        mesh,
        edge_map,
        face_map: tris.face_map,
        faces_traced: faces.traced,
        plane,
        meta: raw.meta,
        extra: raw.extra,
    })
}

/// The geometric tolerance relative to the pattern's size (non-finite counts as 0), after
/// checking the scale.
fn relative_tolerance(opts: &ImportOptions) -> Result<f64, FoldError> {
    if !(opts.scale.is_finite() && opts.scale > 0.0) {
        return Err(FoldError::Pattern(format!(
            "import scale {} must be positive and finite",
            opts.scale
        )));
    }
    Ok(if opts.tolerance_rel.is_finite() {
        opts.tolerance_rel.max(0.0)
    } else {
        0.0
    })
}

/// The plane of the pattern and the 2D material coordinates of its vertices in it.
fn material_coords(raw: &Raw, scale: f64, tol_rel: f64) -> Result<(PlaneMap, Vec<P2>), FoldError> {
    let plane = if raw.dim == 2 {
        PlaneMap::identity_2d(scale)
    } else {
        PlaneMap::fit(&raw.coords, raw.faces.as_deref(), tol_rel, scale)?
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
    Ok((plane, uv))
}

/// Checks that no two vertices coincide, no edge is listed twice and no two edges cross;
/// the absolute tolerance used.
fn check_geometry(raw: &Raw, uv: &[P2], tol_rel: f64) -> Result<f64, FoldError> {
    let tol = check::tolerance(uv, tol_rel);
    check::coincident_vertices(uv, tol)?;
    check::duplicate_edges(&raw.edges)?;
    check::intersections(uv, &raw.edges, tol)?;
    Ok(tol)
}

/// The pattern's polygonal faces: given in `faces_vertices`, or traced from the edges.
struct Faces {
    polys: Vec<Vec<usize>>,
    traced: bool,
}

impl Faces {
    /// Takes the file's faces, or traces them from the edges when it has none.
    fn new(raw: &mut Raw, uv: &[P2]) -> Result<Faces, FoldError> {
        let is_outline: Vec<bool> = match &raw.assignment {
            Some(a) => a
                .iter()
                .map(|l| matches!(l, Letter::B | Letter::C))
                .collect(),
            None => vec![false; raw.edges.len()],
        };
        Ok(match raw.faces.take() {
            Some(polys) => Faces {
                polys,
                traced: false,
            },
            None => Faces {
                polys: faces::trace(uv, &raw.edges, &is_outline)?,
                traced: true,
            },
        })
    }

    /// Face `fi` as messages name it.
    fn name(&self, fi: usize) -> String {
        if self.traced {
            format!(
                "the face traced from the edges through vertices {:?}",
                self.polys[fi]
            )
        } else {
            format!("faces_vertices[{fi}]")
        }
    }

    /// Every one of the `nv` vertices must be a corner of some face.
    fn check_all_vertices_used(&self, nv: usize) -> Result<(), FoldError> {
        let mut used = vec![false; nv];
        for &v in self.polys.iter().flatten() {
            used[v] = true;
        }
        match used.iter().position(|&u| !u) {
            Some(v) => Err(FoldError::Pattern(format!(
                "vertex {v} is not used by any face{}",
                if self.traced {
                    " (it only touches edges that bound no face)"
                } else {
                    " of faces_vertices"
                }
            ))),
            None => Ok(()),
        }
    }
}

/// The faces cut into triangles; `face_map[t]` is the face triangle `t` came from.
struct Triangulation {
    tris: Vec<[u32; 3]>,
    face_map: Vec<usize>,
}

/// Checks each face (simple when given, not overlapping another) and ear-clips it.
fn triangulate(faces: &Faces, uv: &[P2], tol: f64) -> Result<Triangulation, FoldError> {
    let face_err = |fi: usize| {
        move |why| FoldError::Face {
            at: faces.name(fi),
            why,
        }
    };
    let mut sides: HashMap<(usize, usize), usize> = HashMap::new();
    let mut out = Triangulation {
        tris: Vec::new(),
        face_map: Vec::new(),
    };
    for (fi, poly) in faces.polys.iter().enumerate() {
        if !faces.traced {
            check::simple_polygon(uv, poly, tol).map_err(face_err(fi))?;
        }
        claim_sides(&mut sides, faces, fi, uv)?;
        let idx: Vec<u32> = poly.iter().map(|&v| v as u32).collect();
        let t = ear_clip(uv, &idx).map_err(face_err(fi))?;
        out.face_map.extend(std::iter::repeat_n(fi, t.len()));
        out.tris.extend(t);
    }
    Ok(out)
}

/// Records the sides of face `fi`, each directed counter-clockwise around it; a side that
/// another face already has in the same direction means the two overlap.
fn claim_sides(
    sides: &mut HashMap<(usize, usize), usize>,
    faces: &Faces,
    fi: usize,
    uv: &[P2],
) -> Result<(), FoldError> {
    let poly = &faces.polys[fi];
    let pts: Vec<P2> = poly.iter().map(|&v| uv[v]).collect();
    let ccw = polygon_area(&pts) > 0.0;
    let n = poly.len();
    for k in 0..n {
        let (a, b) = (poly[k], poly[(k + 1) % n]);
        let side = if ccw { (a, b) } else { (b, a) };
        if let Some(other) = sides.insert(side, fi) {
            return Err(FoldError::Face {
                at: faces.name(fi),
                why: format!(
                    "it overlaps {}: both lie on the same side of their common side {}–{}",
                    faces.name(other),
                    side.0,
                    side.1
                ),
            });
        }
    }
    Ok(())
}

/// The triangle mesh of the sheet.
fn sheet(uv: Vec<P2>, tris: &Triangulation, faces: &Faces) -> Result<Mesh, FoldError> {
    if uv.len() > u32::MAX as usize / 2 || tris.tris.len() > u32::MAX as usize / 4 {
        return Err(FoldError::Pattern("the pattern is too large".into()));
    }
    Mesh::from_triangles(uv, &tris.tris).map_err(|e| FoldError::Mesh {
        context: format!(
            "the faces do not form one sheet ({} triangles from {} faces)",
            tris.tris.len(),
            faces.polys.len()
        ),
        source: e,
    })
}

/// Finds the mesh edge of every FOLD edge and gives it its kind; the FOLD-to-mesh edge map.
fn set_edge_kinds(mesh: &mut Mesh, raw: &Raw, traced: bool) -> Result<Vec<Vec<EdgeId>>, FoldError> {
    let mut edge_map = Vec::with_capacity(raw.edges.len());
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
        edge_map.push(vec![e]);
        let boundary = mesh.is_boundary_edge(e);
        let letter = edge_letter(raw, i, boundary);
        let place = format!("edges_vertices[{i}] (vertices {u}–{v})");
        let kind = edge_kind(raw, i, letter, boundary, &place)?;
        if let EdgeKind::Crease(_) = kind {
            mesh.set_edge_kind(e, kind).map_err(|err| FoldError::Mesh {
                context: place,
                source: err,
            })?;
        }
    }
    Ok(edge_map)
}

/// The assignment of FOLD edge `i`: from the file, else B on the outline, else from the sign
/// of its angle (U without one).
fn edge_letter(raw: &Raw, i: usize, boundary: bool) -> Letter {
    match &raw.assignment {
        Some(a) => a[i],
        None if boundary => Letter::B,
        None => match raw.angles[i] {
            Some(x) if x > 0.0 => Letter::V,
            Some(x) if x < 0.0 => Letter::M,
            Some(_) => Letter::F,
            None => Letter::U,
        },
    }
}

/// The mesh kind of FOLD edge `i` (named `place` in messages), checked against where it lies
/// and against `shellfold:edges_kind`.
fn edge_kind(
    raw: &Raw,
    i: usize,
    letter: Letter,
    boundary: bool,
    place: &str,
) -> Result<EdgeKind, FoldError> {
    let sf = raw.sf_kind.as_ref().and_then(|k| k[i]);
    Ok(match letter {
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
            _ => EdgeKind::Crease(crease(raw, i, letter, raw.angles[i])?),
        },
    })
}

/// Every outline edge of the mesh must be one of the file's edges.
fn check_outline_listed(mesh: &Mesh, edge_map: &[Vec<EdgeId>]) -> Result<(), FoldError> {
    let mut covered = vec![false; mesh.n_edges()];
    for &e in edge_map.iter().flatten() {
        covered[e.idx()] = true;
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
    Ok(())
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
