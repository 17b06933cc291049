//! Ear clipping of simple polygons (sheet outlines, FOLD faces with more than three sides).

use crate::geom::{orient, polygon_area, P2};

/// Triangulates the simple polygon `poly` (indices into `pts`, either orientation) into
/// counter-clockwise triangles. Collinear vertices are kept (they become vertices of thin but
/// valid triangles only where unavoidable).
///
/// # Errors
/// A message when the polygon has fewer than three vertices, zero area, or no ear can be found
/// (self-intersecting).
pub fn ear_clip(pts: &[P2], poly: &[u32]) -> Result<Vec<[u32; 3]>, String> {
    if poly.len() < 3 {
        return Err(format!("polygon with {} vertices", poly.len()));
    }
    let coords: Vec<P2> = poly.iter().map(|&i| pts[i as usize]).collect();
    let area = polygon_area(&coords);
    if area == 0.0 {
        return Err("polygon has zero area".into());
    }
    let mut idx: Vec<u32> = poly.to_vec();
    if area < 0.0 {
        idx.reverse();
    }
    let p = |i: u32| pts[i as usize];
    let scale = area.abs();
    let mut out = Vec::with_capacity(idx.len() - 2);
    while idx.len() > 3 {
        let n = idx.len();
        // The best ear: convex, no other vertex inside, largest smallest angle-ish measure
        // (area over longest edge squared) so fans of slivers are avoided where possible.
        let mut best: Option<(f64, usize)> = None;
        for i in 0..n {
            let (a, b, c) = (idx[(i + n - 1) % n], idx[i], idx[(i + 1) % n]);
            let o = orient(p(a), p(b), p(c));
            if o <= 1e-14 * scale {
                continue;
            }
            let blocked = idx.iter().any(|&j| {
                j != a && j != b && j != c && {
                    let x = p(j);
                    orient(p(a), p(b), x) >= 0.0
                        && orient(p(b), p(c), x) >= 0.0
                        && orient(p(c), p(a), x) >= 0.0
                }
            });
            if blocked {
                continue;
            }
            let l = [(a, b), (b, c), (c, a)]
                .iter()
                .map(|&(u, v)| {
                    let d = [p(u)[0] - p(v)[0], p(u)[1] - p(v)[1]];
                    d[0] * d[0] + d[1] * d[1]
                })
                .fold(0.0, f64::max);
            let q = o / l;
            if best.is_none_or(|(bq, _)| q > bq) {
                best = Some((q, i));
            }
        }
        let Some((_, i)) = best else {
            return Err("polygon is self-intersecting (no ear found)".into());
        };
        let n = idx.len();
        out.push([idx[(i + n - 1) % n], idx[i], idx[(i + 1) % n]]);
        idx.remove(i);
    }
    if orient(p(idx[0]), p(idx[1]), p(idx[2])) <= 0.0 {
        return Err("polygon is degenerate".into());
    }
    out.push([idx[0], idx[1], idx[2]]);
    Ok(out)
}
