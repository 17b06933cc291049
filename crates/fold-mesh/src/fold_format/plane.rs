//! The map between a FOLD file's coordinates (2D, or 3D in some plane) and the sheet's 2D
//! material coordinates.

use crate::P2;

use super::error::FoldError;

type V3 = [f64; 3];

fn sub3(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot3(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross3(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn norm3(a: V3) -> f64 {
    dot3(a, a).sqrt()
}
fn scale3(a: V3, s: f64) -> V3 {
    [a[0] * s, a[1] * s, a[2] * s]
}

/// The affine map from FOLD coordinates to the sheet's material coordinates:
/// `uv = scale · ((p − origin)·u_axis, (p − origin)·v_axis)`.
///
/// For a 2D file it is the identity (times `scale`). For a 3D file whose vertices lie in one
/// plane, `normal` is that plane's normal, oriented so that the file's faces are
/// counter-clockwise seen from its tip (the front side of the paper), and `u_axis`, `v_axis`
/// span the plane with `u_axis × v_axis = normal`; `u_axis` is the world axis closest to the
/// plane, projected onto it. A file in the x–z plane whose faces turn clockwise in (x, z)
/// (Origami Simulator's) gets `normal = +y` and `(u, v) = (x, −z)`.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct PlaneMap {
    /// 2 or 3: the dimension of the file's `vertices_coords`.
    pub source_dim: usize,
    /// A point of the plane (the point closest to the world origin).
    pub origin: [f64; 3],
    /// Unit vector of the plane mapped to +u.
    pub u_axis: [f64; 3],
    /// Unit vector of the plane mapped to +v.
    pub v_axis: [f64; 3],
    /// Unit normal `u_axis × v_axis`: the front side of the sheet.
    pub normal: [f64; 3],
    /// Material length per file length.
    pub scale: f64,
}

impl PlaneMap {
    /// The identity map of a 2D file, times `scale`.
    pub fn identity_2d(scale: f64) -> PlaneMap {
        PlaneMap {
            source_dim: 2,
            origin: [0.0; 3],
            u_axis: [1.0, 0.0, 0.0],
            v_axis: [0.0, 1.0, 0.0],
            normal: [0.0, 0.0, 1.0],
            scale,
        }
    }

    /// Material coordinates of a point given in the file's coordinates (2D points with z = 0).
    pub fn to_uv(&self, p: [f64; 3]) -> P2 {
        let d = sub3(p, self.origin);
        [
            self.scale * dot3(d, self.u_axis),
            self.scale * dot3(d, self.v_axis),
        ]
    }

    /// The file's coordinates of a material point (z = 0 for a 2D file).
    pub fn to_fold(&self, uv: P2) -> [f64; 3] {
        let (u, v) = (uv[0] / self.scale, uv[1] / self.scale);
        [
            self.origin[0] + u * self.u_axis[0] + v * self.v_axis[0],
            self.origin[1] + u * self.u_axis[1] + v * self.v_axis[1],
            self.origin[2] + u * self.u_axis[2] + v * self.v_axis[2],
        ]
    }

    /// The map for 3D `coords`: fits their plane, checks that every vertex lies within
    /// `tol_rel` × (the bounding box's diagonal) of it, and orients it by `faces` (by the
    /// dominant axis of the normal when there are none).
    pub(crate) fn fit(
        coords: &[[f64; 3]],
        faces: Option<&[Vec<usize>]>,
        tol_rel: f64,
        scale: f64,
    ) -> Result<PlaneMap, FoldError> {
        let n = coords.len() as f64;
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        let mut c = [0.0; 3];
        for p in coords {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
                c[k] += p[k] / n;
            }
        }
        let diam = norm3(sub3(hi, lo));
        if !diam.is_finite() {
            return Err(FoldError::Value {
                at: "vertices_coords".into(),
                why: "has coordinates too large to handle".into(),
            });
        }
        let tol = tol_rel * diam;
        // Three well-spread points: the farthest from the centroid, then the one spanning the
        // largest triangle with it.
        let a = coords
            .iter()
            .map(|&p| sub3(p, c))
            .max_by(|x, y| norm3(*x).total_cmp(&norm3(*y)))
            .unwrap_or([0.0; 3]);
        let best = coords
            .iter()
            .map(|&p| cross3(a, sub3(p, c)))
            .max_by(|x, y| norm3(*x).total_cmp(&norm3(*y)))
            .unwrap_or([0.0; 3]);
        let len = norm3(best);
        if diam == 0.0 || len.is_nan() || len <= tol * norm3(a) {
            return Err(FoldError::Value {
                at: "vertices_coords".into(),
                why: "are all on one line: the sheet has no area".into(),
            });
        }
        let mut nrm = scale3(best, 1.0 / len);
        // Exact axis-aligned planes stay exact.
        for x in &mut nrm {
            if x.abs() < 1e-12 {
                *x = 0.0;
            }
        }
        let l = norm3(nrm);
        nrm = scale3(nrm, 1.0 / l);
        let d = dot3(nrm, c);
        let (worst, dist) = coords
            .iter()
            .enumerate()
            .map(|(i, &p)| (i, (dot3(nrm, p) - d).abs()))
            .max_by(|x, y| x.1.total_cmp(&y.1))
            .unwrap_or((0, 0.0));
        if dist > tol {
            return Err(FoldError::NotFlat {
                vertex: worst,
                distance: dist,
                tol,
            });
        }
        // Front side: the faces' orientation (Newell normals), else the dominant axis positive.
        let flip = match faces {
            Some(faces) => {
                let mut s = 0.0;
                for f in faces {
                    for k in 0..f.len() {
                        let p = sub3(coords[f[k]], c);
                        let q = sub3(coords[f[(k + 1) % f.len()]], c);
                        s += dot3(cross3(p, q), nrm);
                    }
                }
                s < 0.0
            }
            None => {
                let k = (0..3)
                    .max_by(|&i, &j| nrm[i].abs().total_cmp(&nrm[j].abs()))
                    .unwrap_or(2);
                nrm[k] < 0.0
            }
        };
        if flip {
            nrm = scale3(nrm, -1.0);
        }
        let d = dot3(nrm, c);
        let origin = scale3(nrm, d);
        // u: the world axis most parallel to the plane, projected onto it.
        let k = (0..3)
            .min_by(|&i, &j| nrm[i].abs().total_cmp(&nrm[j].abs()))
            .unwrap_or(0);
        let mut axis = [0.0; 3];
        axis[k] = 1.0;
        let u = sub3(axis, scale3(nrm, nrm[k]));
        let u = scale3(u, 1.0 / norm3(u));
        let v = cross3(nrm, u);
        Ok(PlaneMap {
            source_dim: 3,
            origin,
            u_axis: u,
            v_axis: v,
            normal: nrm,
            scale,
        })
    }
}
