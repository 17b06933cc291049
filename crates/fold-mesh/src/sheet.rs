//! Building sheets: rectangles (minimal or near-equilateral) and polygons.

use crate::geom::{dist, lerp, polygon_area, P2};
use crate::{check_finite, triangulate::ear_clip, Mesh, MeshError};

/// How finely to triangulate a sheet.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Resolution {
    /// As few triangles as possible (2 for a rectangle).
    Minimal,
    /// Near-equilateral triangles of about this edge length (metres).
    EdgeLength(f64),
}

impl Mesh {
    /// A `width × height` rectangle with its lower-left corner at the origin.
    ///
    /// [`Resolution::EdgeLength`] gives rows of near-equilateral triangles (alternate rows
    /// offset by half a spacing, half-triangles along the sides), not a right-triangle grid:
    /// the discrete hinge energy is strongly direction-dependent on right-triangle grids.
    ///
    /// # Errors
    /// [`MeshError::Invalid`] when a size or the edge length is not positive and finite, or
    /// the mesh would exceed 2³¹ elements.
    pub fn rectangle(width: f64, height: f64, res: Resolution) -> Result<Mesh, MeshError> {
        if !(width.is_finite() && height.is_finite() && width > 0.0 && height > 0.0) {
            return Err(MeshError::Invalid(format!(
                "rectangle size {width} × {height} must be positive and finite"
            )));
        }
        match res {
            Resolution::Minimal => Mesh::from_triangles(
                vec![[0.0, 0.0], [width, 0.0], [width, height], [0.0, height]],
                &[[0, 1, 2], [0, 2, 3]],
            ),
            Resolution::EdgeLength(h) => {
                if !(h.is_finite() && h > 0.0) {
                    return Err(MeshError::Invalid(format!(
                        "edge length {h} must be positive and finite"
                    )));
                }
                let nx = (width / h).round().max(1.0);
                let ny = (height / (h * 3f64.sqrt() / 2.0)).round().max(1.0);
                if nx * ny > 5e8 {
                    return Err(MeshError::Invalid(format!(
                        "edge length {h} gives {} triangles, too many",
                        2.0 * nx * ny
                    )));
                }
                let (nx, ny) = (nx as usize, ny as usize);
                let (dx, dy) = (width / nx as f64, height / ny as f64);
                let mut uv = Vec::new();
                let mut rows: Vec<Vec<u32>> = Vec::with_capacity(ny + 1);
                for j in 0..=ny {
                    let y = if j == ny { height } else { j as f64 * dy };
                    let mut xs: Vec<f64> = Vec::new();
                    if j % 2 == 0 {
                        xs.extend((0..=nx).map(|i| if i == nx { width } else { i as f64 * dx }));
                    } else {
                        xs.push(0.0);
                        xs.extend((0..nx).map(|i| (i as f64 + 0.5) * dx));
                        xs.push(width);
                    }
                    let row: Vec<u32> = xs
                        .iter()
                        .map(|&x| {
                            uv.push([x, y]);
                            uv.len() as u32 - 1
                        })
                        .collect();
                    rows.push(row);
                }
                let mut tris = Vec::new();
                for j in 0..ny {
                    strip(&uv, &rows[j], &rows[j + 1], &mut tris);
                }
                let mut mesh = Mesh::from_triangles(uv, &tris)?;
                // The strips are Delaunay but for a few side triangles.
                mesh.make_delaunay_all();
                Ok(mesh)
            }
        }
    }

    /// A sheet bounded by the simple polygon `outline` (either orientation).
    ///
    /// [`Resolution::Minimal`] ear-clips the outline; [`Resolution::EdgeLength`] also divides
    /// the outline's sides and refines the interior by splitting long edges, with Delaunay flips
    /// after each round, until no edge is longer than 1.5 times the requested length.
    ///
    /// # Errors
    /// [`MeshError`] for fewer than three points, non-finite coordinates, zero area or a
    /// self-intersecting outline.
    pub fn polygon(outline: &[P2], res: Resolution) -> Result<Mesh, MeshError> {
        for (i, p) in outline.iter().enumerate() {
            check_finite(|| format!("outline point {i}"), *p)?;
        }
        let mut pts: Vec<P2> = outline.to_vec();
        if polygon_area(&pts) < 0.0 {
            pts.reverse();
        }
        if let Resolution::EdgeLength(h) = res {
            if !(h.is_finite() && h > 0.0) {
                return Err(MeshError::Invalid(format!(
                    "edge length {h} must be positive and finite"
                )));
            }
            let mut fine = Vec::new();
            for i in 0..pts.len() {
                let (a, b) = (pts[i], pts[(i + 1) % pts.len()]);
                let n = (dist(a, b) / h).round().max(1.0) as usize;
                fine.extend((0..n).map(|k| lerp(a, b, k as f64 / n as f64)));
            }
            pts = fine;
        }
        let poly: Vec<u32> = (0..pts.len() as u32).collect();
        let tris =
            ear_clip(&pts, &poly).map_err(|e| MeshError::Invalid(format!("outline: {e}")))?;
        let mut mesh = Mesh::from_triangles(pts, &tris)?;
        mesh.make_delaunay_all();
        if let Resolution::EdgeLength(h) = res {
            mesh.refine(1.5 * h);
        }
        Ok(mesh)
    }

    /// Splits interior edges longer than `max_len` at their midpoints (longest first), with
    /// Delaunay flips after each round.
    fn refine(&mut self, max_len: f64) {
        for _round in 0..64 {
            let mut long: Vec<(f64, crate::EdgeId)> = self
                .edges()
                .filter(|&e| !self.is_boundary_edge(e))
                .map(|e| (self.edge_length(e), e))
                .filter(|&(l, _)| l > max_len)
                .collect();
            if long.is_empty() {
                return;
            }
            long.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
            for (_, e) in long {
                if self.edge_length(e) > max_len {
                    let _ = self.split_edge(e, 0.5);
                }
            }
            self.make_delaunay_all();
        }
    }
}

/// Triangulates between two rows of vertices sorted by x (`lo` below `hi`).
fn strip(uv: &[P2], lo: &[u32], hi: &[u32], tris: &mut Vec<[u32; 3]>) {
    let (mut i, mut j) = (0, 0);
    while i + 1 < lo.len() || j + 1 < hi.len() {
        let adv_lo = if i + 1 >= lo.len() {
            false
        } else if j + 1 >= hi.len() {
            true
        } else {
            uv[lo[i + 1] as usize][0] <= uv[hi[j + 1] as usize][0]
        };
        if adv_lo {
            tris.push([lo[i], lo[i + 1], hi[j]]);
            i += 1;
        } else {
            tris.push([lo[i], hi[j + 1], hi[j]]);
            j += 1;
        }
    }
}
