//! Straight segments from SVG elements, in the root's user units, transforms applied.

use std::str::FromStr;

use roxmltree::Node;
use svgtypes::{Length, LengthUnit, PathParser, PathSegment, PointsParser, Transform};

use super::planar::Segment;
use super::style::Style;
use super::SvgError;

/// A 2D affine map `(x, y) ↦ (a x + c y + e, b x + d y + f)`, SVG's matrix order.
#[derive(Copy, Clone, Debug, PartialEq)]
pub(super) struct Affine {
    m: [f64; 6],
}

impl Affine {
    pub const IDENTITY: Affine = Affine {
        m: [1.0, 0.0, 0.0, 1.0, 0.0, 0.0],
    };

    fn apply(&self, [x, y]: [f64; 2]) -> [f64; 2] {
        let [a, b, c, d, e, f] = self.m;
        [a * x + c * y + e, b * x + d * y + f]
    }

    /// `self ∘ t`: `t` first (an element's own transform inside its parent's).
    fn then_inner(&self, t: &Transform) -> Affine {
        let [a, b, c, d, e, f] = self.m;
        Affine {
            m: [
                a * t.a + c * t.b,
                b * t.a + d * t.b,
                a * t.c + c * t.d,
                b * t.c + d * t.d,
                a * t.e + c * t.f + e,
                b * t.e + d * t.f + f,
            ],
        }
    }
}

/// Elements whose content is never drawn where it stands.
const SKIPPED: &[&str] = &[
    "defs",
    "clipPath",
    "mask",
    "symbol",
    "marker",
    "pattern",
    "metadata",
    "title",
    "desc",
    "style",
    "script",
    "text",
    "namedview",
    "linearGradient",
    "radialGradient",
    "filter",
];

/// Walks `node`'s subtree, appending the segments of every shape.
pub(super) fn collect(
    node: Node,
    parent: &Style,
    at: &Affine,
    out: &mut Vec<Segment>,
) -> Result<(), SvgError> {
    for child in node.children().filter(Node::is_element) {
        let name = child.tag_name().name();
        if SKIPPED.contains(&name) {
            continue;
        }
        let style = Style::of(&child, parent)?;
        let map = match child.attribute("transform") {
            Some(t) => at.then_inner(&Transform::from_str(t).map_err(|e| {
                SvgError::at(&child, format!("transform \"{t}\" is malformed: {e}"))
            })?),
            None => *at,
        };
        match name {
            "g" | "a" | "switch" | "svg" => collect(child, &style, &map, out)?,
            "line" | "polyline" | "polygon" | "rect" | "path" => {
                let pts = outline(&child)?;
                let (kind, opacity) = style.kind(&child)?;
                let line = child.document().text_pos_at(child.range().start).row;
                for [p, q] in pts {
                    out.push(Segment {
                        a: map.apply(p),
                        b: map.apply(q),
                        kind,
                        angle: kind.angle(opacity),
                        line,
                    });
                }
            }
            "use" => {
                return Err(SvgError::at(
                    &child,
                    "references (<use>) are not read: expand them into the drawing before export",
                ))
            }
            "circle" | "ellipse" => {
                return Err(SvgError::at(
                    &child,
                    "curved shapes are not crease lines (draw creases as straight lines)",
                ))
            }
            _ => {}
        }
    }
    Ok(())
}

/// The straight segments of a shape element, in its own coordinates.
fn outline(node: &Node) -> Result<Vec<[[f64; 2]; 2]>, SvgError> {
    let num = |name: &str| number(node, name);
    Ok(match node.tag_name().name() {
        "line" => vec![[[num("x1")?, num("y1")?], [num("x2")?, num("y2")?]]],
        "rect" => {
            let (x, y, w, h) = (num("x")?, num("y")?, num("width")?, num("height")?);
            if !(w > 0.0 && h > 0.0) {
                return Err(SvgError::at(
                    node,
                    "a rect needs a positive width and height",
                ));
            }
            let c = [[x, y], [x + w, y], [x + w, y + h], [x, y + h]];
            (0..4).map(|i| [c[i], c[(i + 1) % 4]]).collect()
        }
        tag @ ("polyline" | "polygon") => {
            let pts: Vec<[f64; 2]> = PointsParser::from(node.attribute("points").unwrap_or(""))
                .map(|(x, y)| [x, y])
                .collect();
            if pts.len() < 2 {
                return Err(SvgError::at(node, "needs at least two points"));
            }
            let mut segs: Vec<_> = pts.windows(2).map(|w| [w[0], w[1]]).collect();
            if tag == "polygon" && pts.len() > 2 {
                segs.push([pts[pts.len() - 1], pts[0]]);
            }
            segs
        }
        _ => path(node)?,
    })
}

/// A `<path>`'s straight segments: `M L H V Z`, absolute and relative.
fn path(node: &Node) -> Result<Vec<[[f64; 2]; 2]>, SvgError> {
    let d = node.attribute("d").unwrap_or("");
    let mut segs = Vec::new();
    let (mut cur, mut start) = ([0.0, 0.0], [0.0, 0.0]);
    let line_to = |segs: &mut Vec<[[f64; 2]; 2]>, cur: &mut [f64; 2], p: [f64; 2]| {
        segs.push([*cur, p]);
        *cur = p;
    };
    for seg in PathParser::from(d) {
        let seg = seg.map_err(|e| SvgError::at(node, format!("path data is malformed: {e}")))?;
        let rel = |abs: bool, x: f64, y: f64, cur: [f64; 2]| {
            if abs {
                [x, y]
            } else {
                [cur[0] + x, cur[1] + y]
            }
        };
        match seg {
            PathSegment::MoveTo { abs, x, y } => {
                cur = rel(abs, x, y, cur);
                start = cur;
            }
            PathSegment::LineTo { abs, x, y } => {
                let p = rel(abs, x, y, cur);
                line_to(&mut segs, &mut cur, p);
            }
            PathSegment::HorizontalLineTo { abs, x } => {
                let p = [if abs { x } else { cur[0] + x }, cur[1]];
                line_to(&mut segs, &mut cur, p);
            }
            PathSegment::VerticalLineTo { abs, y } => {
                let p = [cur[0], if abs { y } else { cur[1] + y }];
                line_to(&mut segs, &mut cur, p);
            }
            PathSegment::ClosePath { .. } => {
                if cur != start {
                    line_to(&mut segs, &mut cur, start);
                }
                cur = start;
            }
            _ => {
                return Err(SvgError::at(
                    node,
                    "curved path segments (C, S, Q, T, A) are not crease lines; only M, L, H, V and Z are read",
                ))
            }
        }
    }
    Ok(segs)
}

/// A length attribute in user units (absent: 0, as SVG's initial value).
fn number(node: &Node, name: &str) -> Result<f64, SvgError> {
    let Some(v) = node.attribute(name) else {
        return Ok(0.0);
    };
    let len = Length::from_str(v)
        .map_err(|e| SvgError::at(node, format!("{name} \"{v}\" is not a length: {e}")))?;
    match len.unit {
        LengthUnit::None | LengthUnit::Px if len.number.is_finite() => Ok(len.number),
        LengthUnit::None | LengthUnit::Px => {
            Err(SvgError::at(node, format!("{name} \"{v}\" is not finite")))
        }
        _ => Err(SvgError::at(
            node,
            format!("{name} \"{v}\": only user units (plain numbers or px) are read"),
        )),
    }
}
