//! Faces of a planar straight-line graph traced from its edges (for files without
//! `faces_vertices`).

use crate::geom::{polygon_area, P2};

use super::error::FoldError;

/// Traces the bounded faces of the planar graph (`uv`, `edges`), which must be connected and
/// free of crossings. `is_outline[i]` marks B/C edges: a bounded face enclosed only by outline
/// edges that has material on all its other sides is a hole and is dropped.
///
/// Returns the faces as counter-clockwise vertex cycles.
pub(crate) fn trace(
    uv: &[P2],
    edges: &[[usize; 2]],
    is_outline: &[bool],
) -> Result<Vec<Vec<usize>>, FoldError> {
    let nv = uv.len();
    // Connectivity.
    let mut parent: Vec<usize> = (0..nv).collect();
    fn find(p: &mut [usize], mut x: usize) -> usize {
        while p[x] != x {
            p[x] = p[p[x]];
            x = p[x];
        }
        x
    }
    let mut degree = vec![0usize; nv];
    for &[u, v] in edges {
        degree[u] += 1;
        degree[v] += 1;
        let (a, b) = (find(&mut parent, u), find(&mut parent, v));
        parent[a] = b;
    }
    if let Some(v) = degree.iter().position(|&d| d == 0) {
        return Err(FoldError::Pattern(format!(
            "vertex {v} is not used by any edge"
        )));
    }
    let root = find(&mut parent, 0);
    if let Some(v) = (0..nv).find(|&v| find(&mut parent, v) != root) {
        return Err(FoldError::Pattern(format!(
            "the pattern's edges are not connected: vertex {v} is not linked to vertex 0 (without faces_vertices, the edges must form one connected graph)"
        )));
    }

    // Half-edge 2i runs edges[i][0] → edges[i][1], 2i + 1 back. Outgoing half-edges around
    // each vertex sorted by angle.
    let origin = |h: usize| edges[h / 2][h % 2];
    let head = |h: usize| edges[h / 2][1 - h % 2];
    let mut out: Vec<Vec<usize>> = vec![Vec::new(); nv];
    for h in 0..2 * edges.len() {
        out[origin(h)].push(h);
    }
    let angle = |h: usize| {
        let (p, q) = (uv[origin(h)], uv[head(h)]);
        (q[1] - p[1]).atan2(q[0] - p[0])
    };
    let mut pos = vec![0usize; 2 * edges.len()];
    for hs in &mut out {
        hs.sort_by(|&a, &b| angle(a).total_cmp(&angle(b)));
        for (k, &h) in hs.iter().enumerate() {
            pos[h] = k;
        }
    }
    // With the face on the left: at the head, take the first outgoing half-edge clockwise
    // from the way back.
    let next = |h: usize| {
        let t = h ^ 1;
        let hs = &out[origin(t)];
        hs[(pos[t] + hs.len() - 1) % hs.len()]
    };
    let mut cycle_of = vec![usize::MAX; 2 * edges.len()];
    let mut cycles: Vec<Vec<usize>> = Vec::new();
    for start in 0..2 * edges.len() {
        if cycle_of[start] != usize::MAX {
            continue;
        }
        let id = cycles.len();
        let mut c = Vec::new();
        let mut h = start;
        while cycle_of[h] == usize::MAX {
            cycle_of[h] = id;
            c.push(h);
            h = next(h);
        }
        cycles.push(c);
    }
    let area: Vec<f64> = cycles
        .iter()
        .map(|c| polygon_area(&c.iter().map(|&h| uv[origin(h)]).collect::<Vec<_>>()))
        .collect();
    let mut faces = Vec::new();
    for (id, c) in cycles.iter().enumerate() {
        if area[id] <= 0.0 {
            // The unbounded outer face (the graph is connected: there is exactly one).
            continue;
        }
        // A hole: enclosed by outline edges only, with faces on their other sides.
        let hole = c
            .iter()
            .all(|&h| is_outline[h / 2] && area[cycle_of[h ^ 1]] > 0.0);
        if hole {
            continue;
        }
        let mut seen = vec![false; nv];
        for &h in c {
            if cycle_of[h ^ 1] == id {
                return Err(FoldError::Face {
                    at: format!("the face traced along edges_vertices[{}]", h / 2),
                    why: format!(
                        "edges_vertices[{}] has this face on both sides (it ends inside the face); without faces_vertices every edge must separate two faces or lie on the outline",
                        h / 2
                    ),
                });
            }
            let v = origin(h);
            if seen[v] {
                return Err(FoldError::Face {
                    at: format!("the face traced along edges_vertices[{}]", h / 2),
                    why: format!("it passes through vertex {v} twice"),
                });
            }
            seen[v] = true;
        }
        faces.push(c.iter().map(|&h| origin(h)).collect());
    }
    Ok(faces)
}
