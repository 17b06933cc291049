//! Geometric checks of a crease pattern in 2D: coincident vertices, duplicate edges, edges that
//! cross, overlap or touch, faces that are not simple polygons.

use std::collections::HashMap;

use crate::geom::{dist, lerp, orient, point_segment, polygon_area, P2};

use super::error::FoldError;

/// The length below which two points count as one: `tol_rel` × the bounding box's diagonal.
pub(crate) fn tolerance(uv: &[P2], tol_rel: f64) -> f64 {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for p in uv {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    tol_rel * dist(lo, hi)
}

/// Two vertices within `tol` of each other.
pub(crate) fn coincident_vertices(uv: &[P2], tol: f64) -> Result<(), FoldError> {
    let mut order: Vec<usize> = (0..uv.len()).collect();
    order.sort_by(|&a, &b| uv[a][0].total_cmp(&uv[b][0]));
    for (k, &a) in order.iter().enumerate() {
        for &b in &order[k + 1..] {
            if uv[b][0] - uv[a][0] > tol {
                break;
            }
            if dist(uv[a], uv[b]) <= tol {
                let (a, b) = (a.min(b), a.max(b));
                return Err(FoldError::CoincidentVertices {
                    a,
                    b,
                    x: uv[a][0],
                    y: uv[a][1],
                });
            }
        }
    }
    Ok(())
}

/// The same two vertices joined twice.
pub(crate) fn duplicate_edges(edges: &[[usize; 2]]) -> Result<(), FoldError> {
    let mut seen: HashMap<(usize, usize), usize> = HashMap::with_capacity(edges.len());
    for (i, &[u, v]) in edges.iter().enumerate() {
        if let Some(&first) = seen.get(&(u.min(v), u.max(v))) {
            return Err(FoldError::DuplicateEdge {
                first,
                second: i,
                u: u.min(v),
                v: u.max(v),
            });
        }
        seen.insert((u.min(v), u.max(v)), i);
    }
    Ok(())
}

/// How two segments meet, if other than at a shared end.
enum Meet {
    Cross(P2),
    /// An end of one lies on the other (vertex index, where).
    Touch(usize, P2),
    Overlap(P2),
}

/// Segments `a` and `b` given by vertex indices; `tol` is a length.
fn meet(uv: &[P2], a: [usize; 2], b: [usize; 2], tol: f64) -> Option<Meet> {
    let shared: Vec<usize> = a.iter().copied().filter(|x| b.contains(x)).collect();
    match shared.len() {
        0 => {
            // An end of one within tol of the other's interior.
            for (s, t) in [(a, b), (b, a)] {
                for &v in &t {
                    let (d, _) = point_segment(uv[v], uv[s[0]], uv[s[1]]);
                    if d <= tol {
                        return Some(Meet::Touch(v, uv[v]));
                    }
                }
            }
            let (p, q) = (uv[a[0]], uv[a[1]]);
            let (r, s) = (uv[b[0]], uv[b[1]]);
            let o1 = orient(p, q, r);
            let o2 = orient(p, q, s);
            let o3 = orient(r, s, p);
            let o4 = orient(r, s, q);
            if o1 * o2 < 0.0 && o3 * o4 < 0.0 {
                let t = o3 / (o3 - o4);
                return Some(Meet::Cross(lerp(p, q, t)));
            }
            None
        }
        1 => {
            // Collinear and pointing the same way: one runs along the other.
            let c = shared[0];
            let x = if a[0] == c { a[1] } else { a[0] };
            let y = if b[0] == c { b[1] } else { b[0] };
            for (s, v) in [(x, y), (y, x)] {
                let (d, t) = point_segment(uv[v], uv[c], uv[s]);
                if d <= tol && t > 0.0 && t < 1.0 {
                    return Some(Meet::Overlap(uv[v]));
                }
            }
            None
        }
        _ => None,
    }
}

/// Every pair of edges that meet other than at a shared end vertex (a sweep over x; quadratic
/// only where many edges overlap in x).
pub(crate) fn intersections(uv: &[P2], edges: &[[usize; 2]], tol: f64) -> Result<(), FoldError> {
    let bbox = |e: [usize; 2]| {
        let (p, q) = (uv[e[0]], uv[e[1]]);
        (
            [p[0].min(q[0]) - tol, p[1].min(q[1]) - tol],
            [p[0].max(q[0]) + tol, p[1].max(q[1]) + tol],
        )
    };
    let boxes: Vec<(P2, P2)> = edges.iter().map(|&e| bbox(e)).collect();
    let mut order: Vec<usize> = (0..edges.len()).collect();
    order.sort_by(|&a, &b| boxes[a].0[0].total_cmp(&boxes[b].0[0]));
    for (k, &i) in order.iter().enumerate() {
        let (lo, hi) = boxes[i];
        for &j in &order[k + 1..] {
            let (lo2, hi2) = boxes[j];
            if lo2[0] > hi[0] {
                break;
            }
            if lo2[1] > hi[1] || hi2[1] < lo[1] {
                continue;
            }
            if let Some(m) = meet(uv, edges[i], edges[j], tol) {
                let (a, b) = (i.min(j), i.max(j));
                let (how, at) = match m {
                    Meet::Cross(p) => ("cross".to_string(), p),
                    Meet::Touch(v, p) => (
                        format!(
                            "touch (vertex {v} lies on the other edge, which does not end there)"
                        ),
                        p,
                    ),
                    Meet::Overlap(p) => ("overlap (they run along each other)".to_string(), p),
                };
                return Err(FoldError::Intersection {
                    a,
                    b,
                    how,
                    x: at[0],
                    y: at[1],
                });
            }
        }
    }
    Ok(())
}

/// A face polygon (vertex indices) must be a simple polygon of non-zero area.
pub(crate) fn simple_polygon(uv: &[P2], poly: &[usize], tol: f64) -> Result<(), String> {
    let n = poly.len();
    if n < 3 {
        return Err(format!("it has {n} vertices"));
    }
    let mut seen = HashMap::with_capacity(n);
    for (k, &v) in poly.iter().enumerate() {
        if let Some(first) = seen.insert(v, k) {
            return Err(format!(
                "it visits vertex {v} twice (positions {first} and {k})"
            ));
        }
    }
    let side = |k: usize| [poly[k], poly[(k + 1) % n]];
    for k in 0..n {
        for l in k + 1..n {
            if let Some(m) = meet(uv, side(k), side(l), tol) {
                let why = match m {
                    Meet::Cross(_) => "cross",
                    Meet::Touch(..) => "touch",
                    Meet::Overlap(_) => "overlap",
                };
                return Err(format!(
                    "its sides {}–{} and {}–{} {why}",
                    side(k)[0],
                    side(k)[1],
                    side(l)[0],
                    side(l)[1]
                ));
            }
        }
    }
    let pts: Vec<P2> = poly.iter().map(|&v| uv[v]).collect();
    let area = polygon_area(&pts).abs();
    let perimeter: f64 = (0..n).map(|k| dist(pts[k], pts[(k + 1) % n])).sum();
    if area <= tol * perimeter {
        return Err(format!("its area is {area:e}"));
    }
    Ok(())
}
