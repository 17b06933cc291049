//! Per-corner normals: smooth inside panels, sharp across creases.

use std::collections::HashMap;

use super::math::{add, cross, dot, normalize, sub, V3};

/// Faces meeting at a steeper angle than this are never smoothed together, marked sharp or
/// not: a flat-folded flap must not average away with the layer it lies on.
const MAX_SMOOTH_ANGLE_DEG: f64 = 60.0;

/// Union-find over corners (`3 * face + k`).
struct Groups(Vec<usize>);

impl Groups {
    fn find(&mut self, mut i: usize) -> usize {
        while self.0[i] != i {
            self.0[i] = self.0[self.0[i]];
            i = self.0[i];
        }
        i
    }

    fn union(&mut self, a: usize, b: usize) {
        let (ra, rb) = (self.find(a), self.find(b));
        // The smaller root wins, so the grouping does not depend on the order of unions.
        if ra != rb {
            let (lo, hi) = (ra.min(rb), ra.max(rb));
            self.0[hi] = lo;
        }
    }
}

fn key(a: u32, b: u32) -> (u32, u32) {
    (a.min(b), a.max(b))
}

/// One normal per triangle corner (`3 * face + k`), pointing to the front side. At each
/// vertex the area-weighted face normals are averaged over the faces around it that are
/// connected through edges which are neither `sharp` nor on the boundary (nor shared by
/// more than two faces, nor folded steeper than 60°).
///
/// Indices must be in range (checked by the caller).
pub(crate) fn corner_normals(
    positions: &[V3],
    triangles: &[[u32; 3]],
    sharp: &[[u32; 2]],
) -> Vec<[f32; 3]> {
    // Twice the area times the unit normal: area weighting for free.
    let face: Vec<V3> = triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| positions[i as usize]);
            cross(sub(b, a), sub(c, a))
        })
        .collect();
    let unit: Vec<Option<V3>> = face.iter().map(|&n| normalize(n)).collect();

    let mut edges: HashMap<(u32, u32), Vec<usize>> = HashMap::with_capacity(3 * triangles.len());
    for (f, t) in triangles.iter().enumerate() {
        for k in 0..3 {
            edges.entry(key(t[k], t[(k + 1) % 3])).or_default().push(f);
        }
    }
    for s in sharp {
        edges.remove(&key(s[0], s[1]));
    }

    let cos_limit = MAX_SMOOTH_ANGLE_DEG.to_radians().cos();
    let mut groups = Groups((0..3 * triangles.len()).collect());
    let corner = |f: usize, v: u32| triangles[f].iter().position(|&w| w == v).map(|k| 3 * f + k);
    for (&(v, w), faces) in &edges {
        let &[f, g] = faces.as_slice() else { continue };
        let smooth = match (unit[f], unit[g]) {
            (Some(a), Some(b)) => dot(a, b) >= cos_limit,
            // A degenerate face takes its neighbour's normal.
            _ => true,
        };
        if !smooth {
            continue;
        }
        for x in [v, w] {
            if let (Some(a), Some(b)) = (corner(f, x), corner(g, x)) {
                groups.union(a, b);
            }
        }
    }

    let n = 3 * triangles.len();
    let mut sum = vec![[0.0; 3]; n];
    for c in 0..n {
        let r = groups.find(c);
        sum[r] = add(sum[r], face[c / 3]);
    }
    (0..n)
        .map(|c| {
            let r = groups.find(c);
            let n = normalize(sum[r]).or(unit[c / 3]).unwrap_or([0.0, 0.0, 1.0]);
            n.map(|x| x as f32)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two triangles sharing the edge 1–2, the second bent up about it.
    fn hinge() -> (Vec<V3>, Vec<[u32; 3]>) {
        let p = vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [1.0, 1.0, 0.5],
        ];
        (p, vec![[0, 1, 2], [1, 3, 2]])
    }

    #[test]
    fn smooth_edge_averages_and_sharp_edge_keeps_faces() {
        let (p, t) = hinge();
        let smooth = corner_normals(&p, &t, &[]);
        // Corners on the shared edge agree; the far corners keep their face's normal.
        assert_eq!(smooth[1], smooth[3]);
        assert_eq!(smooth[2], smooth[5]);
        assert_eq!(smooth[0], [0.0, 0.0, 1.0]);
        let sharp = corner_normals(&p, &t, &[[2, 1]]);
        assert_eq!(sharp[1], [0.0, 0.0, 1.0]);
        assert_ne!(sharp[3], sharp[1]);
    }

    #[test]
    fn degenerate_triangle_gets_a_finite_normal() {
        let p = vec![[0.0; 3], [0.0; 3], [0.0; 3]];
        let n = corner_normals(&p, &[[0, 1, 2]], &[]);
        assert!(n.iter().flatten().all(|x| x.is_finite()));
    }
}
