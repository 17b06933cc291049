//! Geometry for checking contact, written independently of `shell_core::contact`:
//!
//! - triangle–triangle crossing: two triangles meet when one of the six edges of the pair
//!   meets the other triangle (signs of tetrahedron volumes, zero within 1e-10 of the pair's
//!   size; a touch counts as a crossing); an edge in the other's plane by a 2-D test; faces
//!   that share a vertex are never counted (they meet at that vertex by construction).
//!   Unit-tested in `contact_fold` on hand-made pairs (also rotated, where coplanar becomes
//!   coplanar only to within rounding) and against a second segment–triangle test
//!   (Möller–Trumbore) on random pairs;
//! - point–triangle and segment–segment distances (closest points, Ericson's *Real-Time
//!   Collision Detection* §5.1.5 and §5.1.9), unit-tested there on pairs with known distances;
//! - [`PairSet`]: the pairs of one sheet that contact must keep apart;
//! - [`layers_at`]: where a line meets the faces, for counting the layers of a stack.

use shell_core::Vec3;

// ---------------------------------------------------------------------------------------
// Independent geometry
// ---------------------------------------------------------------------------------------

/// Six times the signed volume of the tetrahedron (a, b, c, d).
pub(crate) fn orient(a: &Vec3, b: &Vec3, c: &Vec3, d: &Vec3) -> f64 {
    (b - a).cross(&(c - a)).dot(&(d - a))
}

/// Relative size below which a length counts as zero: far above the rounding of
/// coordinates (~1e-16 of the sheet, ~1e-14 of a pair of faces), far below any gap of paper
/// (1e-2 of a 5 mm face).
pub(crate) const TOL: f64 = 1e-10;

/// Sign of `v` with values of at most `zero` counted as 0.
pub(crate) fn sign(v: f64, zero: f64) -> f64 {
    if v.abs() <= zero {
        0.0
    } else {
        v.signum()
    }
}

pub(crate) fn mixed(s: [f64; 3]) -> bool {
    s.iter().any(|&v| v > 0.0) && s.iter().any(|&v| v < 0.0)
}

/// The segment pq meets triangle abc (touching counts); `size` is the length scale of the
/// pair (zero tests are relative to it).
pub(crate) fn segment_meets_triangle(
    p: &Vec3,
    q: &Vec3,
    a: &Vec3,
    b: &Vec3,
    c: &Vec3,
    size: f64,
) -> bool {
    let n = (b - a).cross(&(c - a)).norm();
    // Sides of the plane, zero within TOL·size of it.
    let zero = TOL * size * n;
    let (sp, sq) = (
        sign(orient(a, b, c, p), zero),
        sign(orient(a, b, c, q), zero),
    );
    if sp == 0.0 && sq == 0.0 {
        // In the plane: a 2-D problem.
        let (i, j) = plane_axes(a, b, c);
        let t = [a, b, c].map(|v| [v[i], v[j]]);
        let (p2, q2) = ([p[i], p[j]], [q[i], q[j]]);
        let z2 = TOL * size * size;
        return (0..3).any(|e| segments_meet_2d(p2, q2, t[e], t[(e + 1) % 3], z2))
            || inside_2d(p2, t, z2);
    }
    if sp * sq > 0.0 {
        return false;
    }
    // The line pq passes through the triangle iff the three volumes have one sign.
    let z3 = TOL * size * size * size;
    !mixed([
        sign(orient(p, q, a, b), z3),
        sign(orient(p, q, b, c), z3),
        sign(orient(p, q, c, a), z3),
    ])
}

/// The two coordinate axes to keep when projecting the plane of abc (the normal's largest
/// component dropped).
pub(crate) fn plane_axes(a: &Vec3, b: &Vec3, c: &Vec3) -> (usize, usize) {
    let n = (b - a).cross(&(c - a));
    let k = (0..3)
        .max_by(|&i, &j| n[i].abs().total_cmp(&n[j].abs()))
        .unwrap();
    ((k + 1) % 3, (k + 2) % 3)
}

/// 2-D orientation.
pub(crate) fn orient2(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// Segments pq and ab meet (touching counts), orientations within `zero` counted as 0.
pub(crate) fn segments_meet_2d(
    p: [f64; 2],
    q: [f64; 2],
    a: [f64; 2],
    b: [f64; 2],
    zero: f64,
) -> bool {
    let d1 = sign(orient2(a, b, p), zero);
    let d2 = sign(orient2(a, b, q), zero);
    let d3 = sign(orient2(p, q, a), zero);
    let d4 = sign(orient2(p, q, b), zero);
    if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
        return true;
    }
    let on = |a: [f64; 2], b: [f64; 2], p: [f64; 2]| {
        (0..2).all(|k| p[k] >= a[k].min(b[k]) && p[k] <= a[k].max(b[k]))
    };
    (d1 == 0.0 && on(a, b, p))
        || (d2 == 0.0 && on(a, b, q))
        || (d3 == 0.0 && on(p, q, a))
        || (d4 == 0.0 && on(p, q, b))
}

pub(crate) fn inside_2d(p: [f64; 2], t: [[f64; 2]; 3], zero: f64) -> bool {
    !mixed([
        sign(orient2(t[0], t[1], p), zero),
        sign(orient2(t[1], t[2], p), zero),
        sign(orient2(t[2], t[0], p), zero),
    ])
}

/// The largest distance between two of the points: the length scale of a pair.
pub(crate) fn size_of(points: &[Vec3]) -> f64 {
    let mut s: f64 = 0.0;
    for p in points {
        for q in points {
            s = s.max((p - q).norm());
        }
    }
    s
}

/// Two triangles meet (touching counts): an edge of one meets the other. (Two triangles
/// that meet, coplanar or not, have a point of their intersection on an edge of one.)
pub(crate) fn triangles_cross(a: &[Vec3; 3], b: &[Vec3; 3]) -> bool {
    let size = size_of(&[a[0], a[1], a[2], b[0], b[1], b[2]]);
    (0..3).any(|e| segment_meets_triangle(&a[e], &a[(e + 1) % 3], &b[0], &b[1], &b[2], size))
        || (0..3).any(|e| segment_meets_triangle(&b[e], &b[(e + 1) % 3], &a[0], &a[1], &a[2], size))
}

/// A second segment–triangle test, by the intersection point's barycentric coordinates
/// (Möller–Trumbore), for cross-checking [`segment_meets_triangle`].
pub(crate) fn segment_meets_triangle_mt(p: &Vec3, q: &Vec3, a: &Vec3, b: &Vec3, c: &Vec3) -> bool {
    let d = q - p;
    let (e1, e2) = (b - a, c - a);
    let h = d.cross(&e2);
    let det = e1.dot(&h);
    if det == 0.0 {
        return false;
    }
    let s = p - a;
    let u = s.dot(&h) / det;
    let qv = s.cross(&e1);
    let v = d.dot(&qv) / det;
    let t = e2.dot(&qv) / det;
    (0.0..=1.0).contains(&t) && u >= 0.0 && v >= 0.0 && u + v <= 1.0
}

/// Closest point of triangle abc to p (Ericson §5.1.5).
pub(crate) fn closest_on_triangle(p: &Vec3, a: &Vec3, b: &Vec3, c: &Vec3) -> Vec3 {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(&ap), ac.dot(&ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return *a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(&bp), ac.dot(&bp));
    if d3 >= 0.0 && d4 <= d3 {
        return *b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(&cp), ac.dot(&cp));
    if d6 >= 0.0 && d5 <= d6 {
        return *c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = 1.0 / (va + vb + vc);
    a + ab * (vb * denom) + ac * (vc * denom)
}

pub(crate) fn point_triangle_distance(p: &Vec3, a: &Vec3, b: &Vec3, c: &Vec3) -> f64 {
    (p - closest_on_triangle(p, a, b, c)).norm()
}

/// Distance between segments p1q1 and p2q2 (Ericson §5.1.9).
pub(crate) fn segment_distance(p1: &Vec3, q1: &Vec3, p2: &Vec3, q2: &Vec3) -> f64 {
    let (d1, d2, r) = (q1 - p1, q2 - p2, p1 - p2);
    let (a, e, f) = (d1.norm_squared(), d2.norm_squared(), d2.dot(&r));
    let (s, t);
    if a == 0.0 && e == 0.0 {
        return r.norm();
    }
    if a == 0.0 {
        s = 0.0;
        t = (f / e).clamp(0.0, 1.0);
    } else {
        let c = d1.dot(&r);
        if e == 0.0 {
            t = 0.0;
            s = (-c / a).clamp(0.0, 1.0);
        } else {
            let b = d1.dot(&d2);
            let denom = a * e - b * b;
            let mut s0 = if denom > 0.0 {
                ((b * f - c * e) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let mut t0 = (b * s0 + f) / e;
            if t0 < 0.0 {
                t0 = 0.0;
                s0 = (-c / a).clamp(0.0, 1.0);
            } else if t0 > 1.0 {
                t0 = 1.0;
                s0 = ((b - c) / a).clamp(0.0, 1.0);
            }
            s = s0;
            t = t0;
        }
    }
    ((p1 + d1 * s) - (p2 + d2 * t)).norm()
}

// ---------------------------------------------------------------------------------------
// Sheet-level checks
// ---------------------------------------------------------------------------------------

pub(crate) fn edges_of(faces: &[[usize; 3]]) -> Vec<[usize; 2]> {
    let mut e: Vec<[usize; 2]> = faces
        .iter()
        .flat_map(|f| (0..3).map(move |i| [f[i].min(f[(i + 1) % 3]), f[i].max(f[(i + 1) % 3])]))
        .collect();
    e.sort_unstable();
    e.dedup();
    e
}

pub(crate) fn shares_vertex(a: &[usize], b: &[usize]) -> bool {
    a.iter().any(|v| b.contains(v))
}

#[derive(Copy, Clone)]
pub(crate) struct Aabb {
    pub(crate) lo: Vec3,
    pub(crate) hi: Vec3,
}

pub(crate) fn aabb(x: &[Vec3], verts: &[usize]) -> Aabb {
    let mut lo = x[verts[0]];
    let mut hi = lo;
    for &v in &verts[1..] {
        lo = lo.inf(&x[v]);
        hi = hi.sup(&x[v]);
    }
    Aabb { lo, hi }
}

/// Lower bound of the distance between the boxes' contents.
pub(crate) fn box_gap(a: &Aabb, b: &Aabb) -> f64 {
    let mut s = 0.0;
    for k in 0..3 {
        let d = (a.lo[k] - b.hi[k]).max(b.lo[k] - a.hi[k]).max(0.0);
        s += d * d;
    }
    s.sqrt()
}

/// The pairs of primitives of one sheet that contact must keep apart.
pub(crate) struct PairSet {
    pub(crate) faces: Vec<[usize; 3]>,
    pub(crate) edges: Vec<[usize; 2]>,
    /// (vertex, face) pairs left out: closer than the reach in the flat sheet.
    pub(crate) excluded_pt: Vec<(usize, usize)>,
    /// (edge, edge) pairs left out likewise.
    pub(crate) excluded_ee: Vec<(usize, usize)>,
}

impl PairSet {
    pub(crate) fn new(faces: &[[usize; 3]], rest: &[Vec3], reach: f64) -> PairSet {
        let edges = edges_of(faces);
        let mut s = PairSet {
            faces: faces.to_vec(),
            edges,
            excluded_pt: Vec::new(),
            excluded_ee: Vec::new(),
        };
        let (mut pt, mut ee) = (Vec::new(), Vec::new());
        s.for_each_pair(rest, reach, |pair, d| {
            if d < reach {
                match pair {
                    PairRef::PointTriangle(v, f) => pt.push((v, f)),
                    PairRef::EdgeEdge(a, b) => ee.push((a, b)),
                }
            }
        });
        s.excluded_pt = pt;
        s.excluded_ee = ee;
        s
    }

    /// Calls `f` with every pair (vertex–face with the vertex not in the face, edge–edge
    /// sharing no vertex) whose boxes come within `cutoff`, and its distance at `x`.
    pub(crate) fn for_each_pair(&self, x: &[Vec3], cutoff: f64, mut f: impl FnMut(PairRef, f64)) {
        let fb: Vec<Aabb> = self.faces.iter().map(|t| aabb(x, t)).collect();
        let eb: Vec<Aabb> = self.edges.iter().map(|e| aabb(x, e)).collect();
        for (v, p) in x.iter().enumerate() {
            let pb = Aabb { lo: *p, hi: *p };
            for (fi, t) in self.faces.iter().enumerate() {
                if t.contains(&v) || box_gap(&pb, &fb[fi]) > cutoff {
                    continue;
                }
                f(
                    PairRef::PointTriangle(v, fi),
                    point_triangle_distance(p, &x[t[0]], &x[t[1]], &x[t[2]]),
                );
            }
        }
        for (i, a) in self.edges.iter().enumerate() {
            for (j, b) in self.edges.iter().enumerate().skip(i + 1) {
                if shares_vertex(a, b) || box_gap(&eb[i], &eb[j]) > cutoff {
                    continue;
                }
                f(
                    PairRef::EdgeEdge(i, j),
                    segment_distance(&x[a[0]], &x[a[1]], &x[b[0]], &x[b[1]]),
                );
            }
        }
    }

    /// Leaves out every pair closer than `d` at `x` as well: the pairs a cut brings within
    /// the thickness beside a folded crease, which `shell_core::contact` leaves out
    /// (`ContactSet::exempt_close_pairs`).
    pub(crate) fn exclude_within(&mut self, x: &[Vec3], d: f64) {
        let (mut pt, mut ee) = (Vec::new(), Vec::new());
        self.for_each_pair(x, d, |pair, dist| {
            if dist <= d {
                match pair {
                    PairRef::PointTriangle(v, f) => pt.push((v, f)),
                    PairRef::EdgeEdge(a, b) => ee.push((a, b)),
                }
            }
        });
        self.excluded_pt.extend(pt);
        self.excluded_ee.extend(ee);
    }

    pub(crate) fn excluded(&self, pair: PairRef) -> bool {
        match pair {
            PairRef::PointTriangle(v, f) => self.excluded_pt.contains(&(v, f)),
            PairRef::EdgeEdge(a, b) => self.excluded_ee.contains(&(a, b)),
        }
    }

    /// The closest pair that contact must keep apart, if any is within `cutoff`.
    pub(crate) fn closest(&self, x: &[Vec3], cutoff: f64) -> Option<(PairRef, f64)> {
        let mut best: Option<(PairRef, f64)> = None;
        self.for_each_pair(x, cutoff, |pair, d| {
            if d <= cutoff && !self.excluded(pair) && best.is_none_or(|(_, b)| d < b) {
                best = Some((pair, d));
            }
        });
        best
    }

    pub(crate) fn describe(&self, pair: PairRef) -> String {
        match pair {
            PairRef::PointTriangle(v, f) => format!("vertex {v} and face {f} {:?}", self.faces[f]),
            PairRef::EdgeEdge(a, b) => {
                format!("edges {:?} and {:?}", self.edges[a], self.edges[b])
            }
        }
    }
}

#[derive(Copy, Clone, Debug, PartialEq)]
pub(crate) enum PairRef {
    PointTriangle(usize, usize),
    EdgeEdge(usize, usize),
}

/// Face pairs (sharing no vertex) that cross at `x`.
pub(crate) fn crossing_faces(faces: &[[usize; 3]], x: &[Vec3]) -> Vec<(usize, usize)> {
    let boxes: Vec<Aabb> = faces.iter().map(|t| aabb(x, t)).collect();
    let mut out = Vec::new();
    for i in 0..faces.len() {
        for j in i + 1..faces.len() {
            if shares_vertex(&faces[i], &faces[j]) || box_gap(&boxes[i], &boxes[j]) > 0.0 {
                continue;
            }
            let a = faces[i].map(|v| x[v]);
            let b = faces[j].map(|v| x[v]);
            if triangles_cross(&a, &b) {
                out.push((i, j));
            }
        }
    }
    out
}

/// The centroid of the points and the unit normal of the plane that fits them best (least
/// squares).
pub(crate) fn best_plane(x: &[Vec3]) -> (Vec3, Vec3) {
    let c = x.iter().fold(Vec3::zeros(), |s, p| s + p) / x.len() as f64;
    let mut m = nalgebra::Matrix3::<f64>::zeros();
    for p in x {
        let d = p - c;
        m += d * d.transpose();
    }
    let e = m.symmetric_eigen();
    (c, e.eigenvectors.column(e.eigenvalues.imin()).into_owned())
}

/// A face met by a line: where along the line, and which face.
pub(crate) struct Hit {
    pub(crate) height: f64,
    pub(crate) face: usize,
}

/// Where the line through `p` along the unit vector `n` meets the faces, in order along
/// `n`; hits closer than 0.1 t along the line are one layer (a shared edge or vertex).
pub(crate) fn layers_at(p: &Vec3, n: &Vec3, faces: &[[usize; 3]], x: &[Vec3], t: f64) -> Vec<Hit> {
    let e1 = n
        .cross(&if n.x.abs() < 0.9 {
            Vec3::x()
        } else {
            Vec3::y()
        })
        .normalize();
    let e2 = n.cross(&e1);
    let flat = |q: &Vec3| [(q - p).dot(&e1), (q - p).dot(&e2)];
    let mut hits = Vec::new();
    for (fi, f) in faces.iter().enumerate() {
        let [a, b, c] = f.map(|v| flat(&x[v]));
        let area = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
        if area.abs() < 1e-16 {
            continue;
        }
        // Barycentric coordinates of the line (the origin of the plane) in the projection.
        let lb = (a[1] * c[0] - a[0] * c[1]) / area;
        let lc = (a[0] * b[1] - a[1] * b[0]) / area;
        let la = 1.0 - lb - lc;
        if la >= 0.0 && lb >= 0.0 && lc >= 0.0 {
            let height = [la, lb, lc]
                .iter()
                .zip(f)
                .map(|(l, &v)| l * (x[v] - p).dot(n))
                .sum();
            hits.push(Hit { height, face: fi });
        }
    }
    hits.sort_by(|a, b| a.height.total_cmp(&b.height));
    hits.dedup_by(|b, a| b.height - a.height < 0.1 * t);
    hits
}
