//! Folds through layers: a fold given on the folded paper, as origami instructions give it
//! ("fold the flap up, through both layers"), turned into creases of the flat sheet.
//!
//! The fold is a line on the folded model through two material points `from` and `to` (where
//! they are now), and its cutting plane holds that line and the normal of the layer they
//! lie on (taken at their material midpoint, or at `from` where that is off the sheet): the
//! plane cuts straight down through a stack of layers. An edge lying in the plane is part of
//! the cut only where the paper crosses the plane there (its two faces on opposite sides),
//! not at a folded ridge or along the outline. Every face the plane crosses contributes the segment where it cuts the face,
//! mapped back to material coordinates by linear interpolation along the face's edges, so
//! the pieces of neighbouring faces meet exactly (they share the point on their common
//! edge). The pieces are chained, and a chain is split where the paper's orientation
//! changes (a layer facing the other way across an existing crease) and where it bends in
//! material space (at existing creases); each straight run becomes one [`CreaseLine`].
//!
//! Signs: a crease folds the paper's front (the +z side of the flat sheet) onto itself when
//! valley (positive). Folding a stack together, layers facing the same way as the reference
//! layer (their front normal has a positive component along the reference normal) fold by
//! `angle`, the others by `−angle`: a valley on the top layer is a mountain on a layer
//! lying face down under it.

use std::collections::{BTreeMap, HashMap};

use crate::{CreaseLine, SimError, Simulation, Vec3};

/// A fold on the folded paper (see the module documentation).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct LayerFold {
    /// A point of the fold line, in material coordinates (m).
    pub from: [f64; 2],
    /// Another point of the fold line, in material coordinates (m).
    pub to: [f64; 2],
    /// Fold angle in degrees for layers facing as the layer of `from` and `to` does
    /// (+ valley, − mountain, |angle| ≤ 180); layers facing the other way get its negative.
    pub angle_deg: f64,
    /// Fold only this many layers: the layer of `from` and `to` and those next under it
    /// (it must be an outer layer of the stack there). `None`: every layer.
    pub layers: Option<usize>,
}

/// Where the cutting plane meets a face's boundary: at a vertex on the plane, or inside an
/// edge (its vertices in increasing order).
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
enum CutPoint {
    Vertex(usize),
    Edge(usize, usize),
}

/// A face's piece of the cut: its two ends and the face's orientation against the reference
/// layer (+1 facing the same way, −1 the other).
#[derive(Copy, Clone, Debug)]
struct Piece {
    ends: [CutPoint; 2],
    facing: i8,
}

/// The plane of a fold: through `point`, normal `normal` (unit); `reference` is the front
/// normal of the layer the fold was given on, which the plane holds; `scale` the sheet's
/// mean edge length, the length scale of the cut's tolerances.
#[derive(Copy, Clone, Debug)]
struct Plane {
    point: Vec3,
    normal: Vec3,
    reference: Vec3,
    scale: f64,
}

impl Simulation {
    /// The creases of the flat sheet that fold `fold` through every layer its plane meets
    /// (see the module documentation), with their signs.
    ///
    /// # Errors
    /// [`SimError::Invalid`] for a point off the sheet, coinciding points, a line along the
    /// layer's normal, an angle outside [−180°, 180°], or a plane that meets no layer.
    pub fn layer_creases(&self, fold: &LayerFold) -> Result<Vec<CreaseLine>, SimError> {
        if !(fold.angle_deg.is_finite() && fold.angle_deg.abs() <= 180.0) {
            return Err(SimError::Invalid(format!(
                "fold angle {}° is outside [−180°, 180°]",
                fold.angle_deg
            )));
        }
        let plane = self.fold_plane(fold)?;
        let pieces = self.cut_pieces(&plane);
        if pieces.is_empty() {
            return Err(SimError::Invalid(format!(
                "the fold line from ({}, {}) to ({}, {}) meets no layer of the paper",
                fold.from[0], fold.from[1], fold.to[0], fold.to[1]
            )));
        }
        let uv_of = |p: CutPoint| self.material_point(p, &plane);
        let tolerance = 0.02 * plane.scale;
        let mut runs: Vec<Run> = chains(&pieces)
            .iter()
            .flat_map(|chain| split_by_facing(chain, &pieces))
            .collect();
        if let Some(n) = fold.layers {
            runs = self.outer_layers(runs, n, &plane)?;
        }
        let mut lines = Vec::new();
        for run in runs {
            let points: Vec<[f64; 2]> = run.points.iter().map(|&p| uv_of(p)).collect();
            let angle_deg = fold.angle_deg * f64::from(run.facing);
            for [from, to] in straight_runs(&points, tolerance) {
                lines.push(CreaseLine {
                    from,
                    to,
                    angle_deg,
                });
            }
        }
        Ok(lines)
    }

    /// The runs of the cut in the `n` layers nearest the layer the fold was given on,
    /// counted from it into the stack: each run's height is the median, over its cut points,
    /// of their distance along the reference normal from the fold line, and runs within half
    /// a thickness of each other in height are one layer; the reference layer is at height
    /// 0 and must have the others on one side only.
    fn outer_layers(&self, runs: Vec<Run>, n: usize, plane: &Plane) -> Result<Vec<Run>, SimError> {
        if n == 0 {
            return Err(SimError::Invalid(
                "fold-through layers must be at least 1".into(),
            ));
        }
        let half_t = 0.5 * self.model().material().thickness();
        let mut by_height: Vec<(f64, Run)> = runs
            .into_iter()
            .map(|r| {
                let mut h: Vec<f64> = r
                    .points
                    .iter()
                    .map(|&p| {
                        plane
                            .reference
                            .dot(&(self.cut_position(p, plane) - plane.point))
                    })
                    .collect();
                h.sort_by(f64::total_cmp);
                (h[h.len() / 2], r)
            })
            .collect();
        let above = by_height.iter().filter(|(h, _)| *h > half_t).count();
        let below = by_height.iter().filter(|(h, _)| *h < -half_t).count();
        if above > 0 && below > 0 {
            return Err(SimError::Invalid(format!(
                "the fold line lies on an inner layer ({above} layers cut on its front side, \
                 {below} behind): to fold only some layers, give it on an outer one"
            )));
        }
        by_height.sort_by(|a, b| a.0.abs().total_cmp(&b.0.abs()));
        // Runs at heights within half a thickness of the last one belong to its layer
        // (pieces of one layer side by side, or split where it turns); layers lie at least
        // a thickness apart.
        let mut layer = 0;
        let mut last = by_height.first().map_or(0.0, |(h, _)| h.abs());
        let mut keep = Vec::new();
        for (h, r) in by_height {
            if h.abs() - last > half_t {
                layer += 1;
            }
            last = h.abs();
            if layer >= n {
                break;
            }
            keep.push(r);
        }
        Ok(keep)
    }

    /// The current position of a cut point.
    fn cut_position(&self, p: CutPoint, plane: &Plane) -> Vec3 {
        let x = &self.state().x;
        match p {
            CutPoint::Vertex(v) => x[v],
            CutPoint::Edge(a, b) => x[a] + (x[b] - x[a]) * self.edge_parameter(a, b, plane),
        }
    }

    /// Cuts the creases of `fold` through every layer its plane meets and ramps them over
    /// `duration` as [`Simulation::fold`] does; returns their fold ids.
    ///
    /// # Errors
    /// As [`Simulation::layer_creases`] and [`Simulation::fold`].
    pub fn fold_through(
        &mut self,
        fold: &LayerFold,
        duration: f64,
        ramp: crate::Ramp,
        param: crate::AngleParam,
    ) -> Result<Vec<fold_mesh::FoldId>, SimError> {
        let lines = self.layer_creases(fold)?;
        self.fold(&lines, duration, ramp, param)
    }

    /// The current position of material point `p` and the front normal of a face holding
    /// it ([`fold_mesh::Mesh::locate`], no snapping).
    fn placed(&self, p: [f64; 2], name: &str) -> Result<(Vec3, Vec3), SimError> {
        use fold_mesh::Location;
        let mesh = self.mesh();
        let not_on = |_| {
            SimError::Invalid(format!(
                "fold line {name} ({}, {}) is not on the sheet",
                p[0], p[1]
            ))
        };
        let (face, w) = match mesh.locate(p, 0.0).map_err(not_on)? {
            Location::Face(f, w) => (f, w),
            Location::Edge(e, t) => {
                let h = e.halfedge();
                let f = mesh.face_of(h).or_else(|| mesh.face_of(h.twin()));
                let f = f.expect("an edge has a face");
                let [a, b] = mesh.edge_vertices(e);
                let w = mesh.face_vertices(f).map(|v| {
                    if v == a {
                        1.0 - t
                    } else if v == b {
                        t
                    } else {
                        0.0
                    }
                });
                (f, w)
            }
            Location::Vertex(v) => {
                let f = mesh
                    .outgoing(v)
                    .find_map(|h| mesh.face_of(h))
                    .expect("a vertex has a face");
                (
                    f,
                    mesh.face_vertices(f).map(|u| f64::from(u8::from(u == v))),
                )
            }
        };
        let x = &self.state().x;
        let vs = mesh.face_vertices(face).map(|v| v.idx());
        let at = vs
            .iter()
            .zip(w)
            .fold(Vec3::zeros(), |s, (&v, w)| s + x[v] * w);
        let n = (x[vs[1]] - x[vs[0]]).cross(&(x[vs[2]] - x[vs[0]]));
        Ok((at, n.normalize()))
    }

    fn fold_plane(&self, fold: &LayerFold) -> Result<Plane, SimError> {
        let (a, n_from) = self.placed(fold.from, "start")?;
        let (b, _) = self.placed(fold.to, "end")?;
        let mid = [
            0.5 * (fold.from[0] + fold.to[0]),
            0.5 * (fold.from[1] + fold.to[1]),
        ];
        // The layer's normal away from the ends, which often lie on an edge or a crease; at
        // `from` where the midpoint is off the sheet (a sheet that is not convex).
        let n = self.placed(mid, "midpoint").map_or(n_from, |(_, n)| n);
        let along = b - a;
        let scale = crate::integrate::mean_rest_edge(self.model());
        if along.norm() < 1e-3 * scale {
            return Err(SimError::Invalid(format!(
                "the fold line's points ({}, {}) and ({}, {}) lie at the same place of the \
                 folded paper",
                fold.from[0], fold.from[1], fold.to[0], fold.to[1]
            )));
        }
        let normal = along.cross(&n);
        if normal.norm() < 1e-6 * along.norm() {
            return Err(SimError::Invalid(
                "the fold line runs along the layer's normal, not across the paper".into(),
            ));
        }
        Ok(Plane {
            point: a,
            normal: normal.normalize(),
            reference: n,
            scale,
        })
    }

    /// Every face's piece of the cut by `plane`.
    fn cut_pieces(&self, plane: &Plane) -> Vec<Piece> {
        let x = &self.state().x;
        let zero = 1e-9 * plane.scale;
        let side = |v: usize| {
            let s = plane.normal.dot(&(x[v] - plane.point));
            if s.abs() <= zero {
                0.0
            } else {
                s
            }
        };
        let mut pieces = Vec::new();
        // Edges lying in the plane, with the facing and the far vertex's side of each face
        // holding them: the paper crosses the plane there only if those faces lie on
        // opposite sides (not at a folded ridge, nor along the outline).
        let mut in_plane: BTreeMap<[CutPoint; 2], Vec<(i8, f64)>> = BTreeMap::new();
        for f in self.model().faces() {
            let s = f.map(side);
            let mut ends = Vec::new();
            for k in 0..3 {
                let (a, b) = (f[k], f[(k + 1) % 3]);
                if s[k] == 0.0 {
                    ends.push(CutPoint::Vertex(a));
                } else if s[(k + 1) % 3] != 0.0 && (s[k] < 0.0) != (s[(k + 1) % 3] < 0.0) {
                    ends.push(CutPoint::Edge(a.min(b), a.max(b)));
                }
            }
            if ends.len() != 2 {
                continue;
            }
            ends.sort();
            let n = (x[f[1]] - x[f[0]]).cross(&(x[f[2]] - x[f[0]]));
            let facing = if n.dot(&plane.reference) >= 0.0 {
                1
            } else {
                -1
            };
            let ends = [ends[0], ends[1]];
            if let [CutPoint::Vertex(_), CutPoint::Vertex(_)] = ends {
                let far = s.iter().copied().find(|&v| v != 0.0).unwrap_or(0.0);
                in_plane.entry(ends).or_default().push((facing, far));
            } else {
                pieces.push(Piece { ends, facing });
            }
        }
        for (ends, faces) in in_plane {
            if let [(fa, sa), (fb, sb)] = faces[..] {
                if sa * sb < 0.0 && fa == fb {
                    pieces.push(Piece { ends, facing: fa });
                }
            }
        }
        pieces
    }

    /// The material point of a cut point.
    fn material_point(&self, p: CutPoint, plane: &Plane) -> [f64; 2] {
        let uv = self.mesh().uvs();
        match p {
            CutPoint::Vertex(v) => uv[v],
            CutPoint::Edge(a, b) => {
                let t = self.edge_parameter(a, b, plane);
                [
                    uv[a][0] + t * (uv[b][0] - uv[a][0]),
                    uv[a][1] + t * (uv[b][1] - uv[a][1]),
                ]
            }
        }
    }

    /// Where along the edge `a`–`b` (which crosses it) the plane cuts it, from 0 at `a`.
    fn edge_parameter(&self, a: usize, b: usize, plane: &Plane) -> f64 {
        let x = &self.state().x;
        let sa = plane.normal.dot(&(x[a] - plane.point));
        let sb = plane.normal.dot(&(x[b] - plane.point));
        sa / (sa - sb)
    }
}

/// A run of a chain facing one way: its cut points in order.
struct Run {
    points: Vec<CutPoint>,
    facing: i8,
}

/// The pieces joined end to end into chains: each chain lists its pieces in order, with the
/// cut point it starts from. Open chains start at an end (a cut point of one piece); closed
/// ones anywhere. Deterministic: chains start from the smallest free end.
fn chains(pieces: &[Piece]) -> Vec<Vec<(CutPoint, usize)>> {
    let mut at: HashMap<CutPoint, Vec<usize>> = HashMap::new();
    for (i, p) in pieces.iter().enumerate() {
        for e in p.ends {
            at.entry(e).or_default().push(i);
        }
    }
    let mut ends: Vec<CutPoint> = at
        .iter()
        .filter(|(_, v)| v.len() == 1)
        .map(|(k, _)| *k)
        .collect();
    ends.sort();
    let mut used = vec![false; pieces.len()];
    let mut out = Vec::new();
    let walk = |start: CutPoint, used: &mut Vec<bool>| {
        let mut chain = Vec::new();
        let mut here = start;
        while let Some(&i) = at[&here].iter().find(|&&i| !used[i]) {
            used[i] = true;
            chain.push((here, i));
            let [a, b] = pieces[i].ends;
            here = if a == here { b } else { a };
        }
        chain.push((here, usize::MAX));
        chain
    };
    for e in ends {
        if at[&e].iter().any(|&i| !used[i]) {
            out.push(walk(e, &mut used));
        }
    }
    for i in 0..pieces.len() {
        if !used[i] {
            let start = pieces[i].ends[0];
            out.push(walk(start, &mut used));
        }
    }
    out
}

/// A chain split where the facing of its pieces changes.
fn split_by_facing(chain: &[(CutPoint, usize)], pieces: &[Piece]) -> Vec<Run> {
    let mut runs: Vec<Run> = Vec::new();
    for w in chain.windows(2) {
        let ((from, i), (to, _)) = (w[0], w[1]);
        let facing = pieces[i].facing;
        match runs.last_mut() {
            Some(r) if r.facing == facing => r.points.push(to),
            _ => runs.push(Run {
                points: vec![from, to],
                facing,
            }),
        }
    }
    runs
}

/// The straight pieces of a polyline (Douglas–Peucker: a piece is split at its farthest
/// point while that lies more than `tolerance` off it); pieces shorter than `tolerance` are
/// dropped.
fn straight_runs(points: &[[f64; 2]], tolerance: f64) -> Vec<[[f64; 2]; 2]> {
    fn split(points: &[[f64; 2]], tolerance: f64, out: &mut Vec<usize>, lo: usize, hi: usize) {
        let (a, b) = (points[lo], points[hi]);
        let far = (lo + 1..hi)
            .map(|k| (k, fold_mesh::point_segment(points[k], a, b).0))
            .max_by(|x, y| x.1.total_cmp(&y.1));
        if let Some((k, d)) = far {
            if d > tolerance {
                split(points, tolerance, out, lo, k);
                out.push(k);
                split(points, tolerance, out, k, hi);
            }
        }
    }
    if points.len() < 2 {
        return Vec::new();
    }
    let mut breaks = vec![0];
    split(points, tolerance, &mut breaks, 0, points.len() - 1);
    breaks.push(points.len() - 1);
    breaks
        .windows(2)
        .map(|w| [points[w[0]], points[w[1]]])
        .filter(|[a, b]| (a[0] - b[0]).hypot(a[1] - b[1]) > tolerance)
        .collect()
}
