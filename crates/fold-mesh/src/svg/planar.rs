//! The lines of a pattern as a planar straight-line graph: endpoints snapped, lines split
//! where they cross or pass through a vertex, coinciding lines merged.

use std::collections::HashMap;

use super::SvgError;

/// What a line of the pattern is (by its stroke colour).
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Kind {
    /// Black: the sheet's outline.
    Boundary,
    /// Red.
    Mountain,
    /// Blue.
    Valley,
    /// Yellow: a line of the triangulation that stays flat.
    Facet,
    /// Green: a slit through the paper.
    Cut,
    /// Magenta: a hinge with no target angle in Origami Simulator.
    Hinge,
}

impl Kind {
    /// The FOLD assignment letter.
    pub fn letter(self) -> &'static str {
        match self {
            Kind::Boundary => "B",
            Kind::Mountain => "M",
            Kind::Valley => "V",
            Kind::Facet => "F",
            Kind::Cut => "C",
            Kind::Hinge => "U",
        }
    }

    /// The fold angle (degrees) of a line of this kind drawn at `opacity`.
    pub(super) fn angle(self, opacity: f64) -> f64 {
        match self {
            Kind::Mountain => -180.0 * opacity,
            Kind::Valley => 180.0 * opacity,
            _ => 0.0,
        }
    }

    /// Which of two coinciding lines is kept: creases over hinges and cuts over the
    /// outline over facets.
    fn rank(self) -> u8 {
        match self {
            Kind::Mountain | Kind::Valley => 3,
            Kind::Hinge | Kind::Cut => 2,
            Kind::Boundary => 1,
            Kind::Facet => 0,
        }
    }
}

/// A straight line of the drawing, in user units (y down), with its source line.
#[derive(Copy, Clone, Debug, PartialEq)]
pub(super) struct Segment {
    pub a: [f64; 2],
    pub b: [f64; 2],
    pub kind: Kind,
    /// Degrees.
    pub angle: f64,
    /// The 1-based line of the element it came from.
    pub line: u32,
}

/// An edge of the graph.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct GraphEdge {
    /// First vertex.
    pub a: usize,
    /// Second vertex.
    pub b: usize,
    /// What it is.
    pub kind: Kind,
    /// Fold angle in degrees (0 for everything but mountains and valleys).
    pub angle: f64,
    /// The source line of the element it came from.
    pub line: u32,
}

/// A crease pattern as a planar straight-line graph, in SVG user units (y down).
#[derive(Clone, Debug, PartialEq)]
pub struct Graph {
    /// Vertex positions.
    pub points: Vec<[f64; 2]>,
    /// Edges; no two cross, none passes through a vertex, none repeats.
    pub edges: Vec<GraphEdge>,
    /// The snap distance used (user units).
    pub tolerance: f64,
}

/// Vertices with a grid for finding the one within the tolerance of a point.
struct Snapper {
    points: Vec<[f64; 2]>,
    cells: HashMap<(i64, i64), Vec<usize>>,
    tol: f64,
}

impl Snapper {
    fn cell(&self, p: [f64; 2]) -> (i64, i64) {
        (
            (p[0] / self.tol).floor() as i64,
            (p[1] / self.tol).floor() as i64,
        )
    }

    /// The vertex within the tolerance of `p` (the nearest), or a new one at `p`.
    fn vertex(&mut self, p: [f64; 2]) -> usize {
        let (cx, cy) = self.cell(p);
        let mut best: Option<(f64, usize)> = None;
        for dx in -1..=1 {
            for dy in -1..=1 {
                for &i in self.cells.get(&(cx + dx, cy + dy)).into_iter().flatten() {
                    let d = dist(self.points[i], p);
                    if d <= self.tol && best.is_none_or(|(bd, _)| d < bd) {
                        best = Some((d, i));
                    }
                }
            }
        }
        if let Some((_, i)) = best {
            return i;
        }
        let i = self.points.len();
        self.points.push(p);
        self.cells.entry((cx, cy)).or_default().push(i);
        i
    }
}

fn dist(p: [f64; 2], q: [f64; 2]) -> f64 {
    (p[0] - q[0]).hypot(p[1] - q[1])
}

fn cross(u: [f64; 2], v: [f64; 2]) -> f64 {
    u[0] * v[1] - u[1] * v[0]
}

fn sub(p: [f64; 2], q: [f64; 2]) -> [f64; 2] {
    [p[0] - q[0], p[1] - q[1]]
}

/// Where segments `p0 p1` and `q0 q1` cross with both crossings farther than `tol` from
/// every endpoint; `None` for parallel lines and crossings at or near an end.
fn crossing(p0: [f64; 2], p1: [f64; 2], q0: [f64; 2], q1: [f64; 2], tol: f64) -> Option<[f64; 2]> {
    let r = sub(p1, p0);
    let s = sub(q1, q0);
    let den = cross(r, s);
    let (lr, ls) = (dist(p0, p1), dist(q0, q1));
    if den.abs() <= 1e-12 * lr * ls {
        return None;
    }
    let qp = sub(q0, p0);
    let t = cross(qp, s) / den;
    let u = cross(qp, r) / den;
    let inside = |f: f64, len: f64| f * len > tol && f * len < len - tol;
    (inside(t, lr) && inside(u, ls)).then(|| [p0[0] + t * r[0], p0[1] + t * r[1]])
}

/// The parameter along `a b` of the point `p` when `p` lies within `tol` of the segment's
/// interior (farther than `tol` from both ends).
fn on_interior(a: [f64; 2], b: [f64; 2], p: [f64; 2], tol: f64) -> Option<f64> {
    let d = sub(b, a);
    let len2 = d[0] * d[0] + d[1] * d[1];
    let t = ((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / len2;
    let len = len2.sqrt();
    if t * len <= tol || t * len >= len - tol {
        return None;
    }
    let foot = [a[0] + t * d[0], a[1] + t * d[1]];
    (dist(foot, p) <= tol).then_some(t)
}

impl Graph {
    /// Builds the graph of `segments`, merging points closer than `snap` × the drawing's
    /// longer side.
    pub(super) fn build(segments: &[Segment], snap: f64) -> Result<Graph, SvgError> {
        let (lo, hi) = segments.iter().flat_map(|s| [s.a, s.b]).fold(
            ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]),
            |(lo, hi), p| {
                (
                    [lo[0].min(p[0]), lo[1].min(p[1])],
                    [hi[0].max(p[0]), hi[1].max(p[1])],
                )
            },
        );
        let size = (hi[0] - lo[0]).max(hi[1] - lo[1]);
        if !(size.is_finite() && size > 0.0) {
            return Err(SvgError::whole("the lines span no area"));
        }
        let tol = snap * size;
        let mut snapper = Snapper {
            points: Vec::new(),
            cells: HashMap::new(),
            tol,
        };
        let lines: Vec<(usize, usize, &Segment)> = segments
            .iter()
            .map(|s| (snapper.vertex(s.a), snapper.vertex(s.b), s))
            .filter(|(a, b, _)| a != b)
            .collect();
        // Crossings become vertices of both lines.
        for i in 0..lines.len() {
            for j in 0..i {
                let p = &snapper.points;
                let (a0, a1) = (p[lines[i].0], p[lines[i].1]);
                let (b0, b1) = (p[lines[j].0], p[lines[j].1]);
                if let Some(x) = crossing(a0, a1, b0, b1, tol) {
                    snapper.vertex(x);
                }
            }
        }
        // Split every line at the vertices on its interior.
        let points = snapper.points;
        let mut merged: HashMap<(usize, usize), GraphEdge> = HashMap::new();
        let mut order: Vec<(usize, usize)> = Vec::new();
        for &(a, b, s) in &lines {
            let mut cuts: Vec<(f64, usize)> = (0..points.len())
                .filter(|&v| v != a && v != b)
                .filter_map(|v| on_interior(points[a], points[b], points[v], tol).map(|t| (t, v)))
                .collect();
            cuts.sort_by(|x, y| x.0.total_cmp(&y.0));
            let chain: Vec<usize> = std::iter::once(a)
                .chain(cuts.iter().map(|c| c.1))
                .chain(std::iter::once(b))
                .collect();
            for w in chain.windows(2) {
                let key = (w[0].min(w[1]), w[0].max(w[1]));
                let edge = GraphEdge {
                    a: w[0],
                    b: w[1],
                    kind: s.kind,
                    angle: s.angle,
                    line: s.line,
                };
                match merged.get(&key) {
                    None => {
                        order.push(key);
                        merged.insert(key, edge);
                    }
                    Some(old) => {
                        let keep = coincide(old, &edge)?;
                        merged.insert(key, keep);
                    }
                }
            }
        }
        let edges = order.iter().map(|k| merged[k]).collect();
        Ok(Graph {
            points,
            edges,
            tolerance: tol,
        }
        .without_redundant_vertices())
    }

    /// Joins the two edges at every vertex where exactly two edges of one kind and angle
    /// meet within the tolerance of the straight line between their far ends (a line drawn
    /// in pieces), as Origami Simulator does, and drops the vertices left without edges.
    fn without_redundant_vertices(mut self) -> Graph {
        // Each vertex's edges, by index, kept sorted so that a joint keeps its lower edge.
        let mut at: Vec<Vec<usize>> = vec![Vec::new(); self.points.len()];
        for (i, e) in self.edges.iter().enumerate() {
            at[e.a].push(i);
            at[e.b].push(i);
        }
        let mut alive = vec![true; self.edges.len()];
        // A join lengthens the joined edge, which can make an earlier vertex a joint: sweep
        // until a pass joins nothing.
        let mut joined = true;
        while joined {
            joined = false;
            for v in 0..self.points.len() {
                let [i, j] = at[v][..] else { continue };
                let other = |g: &GraphEdge| if g.a == v { g.b } else { g.a };
                let (e, f) = (self.edges[i], self.edges[j]);
                let (u, w) = (other(&e), other(&f));
                let (p, q, r) = (self.points[u], self.points[v], self.points[w]);
                if !(e.kind == f.kind
                    && e.angle == f.angle
                    && u != w
                    && on_interior(p, r, q, self.tolerance).is_some())
                {
                    continue;
                }
                self.edges[i] = GraphEdge { a: u, b: w, ..e };
                alive[j] = false;
                at[v].clear();
                let ends = &mut at[w];
                ends.retain(|&k| k != j);
                ends.push(i);
                ends.sort_unstable();
                joined = true;
            }
        }
        let mut k = 0;
        self.edges.retain(|_| {
            k += 1;
            alive[k - 1]
        });
        // Renumber the vertices still in use, in their order.
        let mut used = vec![false; self.points.len()];
        for e in &self.edges {
            used[e.a] = true;
            used[e.b] = true;
        }
        let mut new = vec![usize::MAX; self.points.len()];
        let mut points = Vec::new();
        for (v, p) in self.points.iter().enumerate() {
            if used[v] {
                new[v] = points.len();
                points.push(*p);
            }
        }
        for e in &mut self.edges {
            e.a = new[e.a];
            e.b = new[e.b];
        }
        self.points = points;
        self
    }
}

/// Which of two coinciding edges stays.
fn coincide(old: &GraphEdge, new: &GraphEdge) -> Result<GraphEdge, SvgError> {
    if old.kind == new.kind {
        if old.angle != new.angle {
            return Err(SvgError {
                line: Some(new.line),
                element: None,
                message: format!(
                    "a {} line over the one at line {} folds to {}° there, not {}°",
                    old.kind.letter(),
                    old.line,
                    new.angle,
                    old.angle
                ),
            });
        }
        return Ok(*old);
    }
    if old.kind.rank() == new.kind.rank() {
        return Err(SvgError {
            line: Some(new.line),
            element: None,
            message: format!(
                "a {} line coincides with the {} line at line {}",
                name(new.kind),
                name(old.kind),
                old.line
            ),
        });
    }
    Ok(if new.kind.rank() > old.kind.rank() {
        *new
    } else {
        *old
    })
}

fn name(k: Kind) -> &'static str {
    match k {
        Kind::Boundary => "boundary",
        Kind::Mountain => "mountain",
        Kind::Valley => "valley",
        Kind::Facet => "facet",
        Kind::Cut => "cut",
        Kind::Hinge => "hinge",
    }
}
