//! Stroke colour and opacity of an element, with CSS inheritance from its groups.

use std::str::FromStr;

use roxmltree::Node;
use svgtypes::Color;

use super::planar::Kind;
use super::SvgError;

/// The inherited style at an element.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Style {
    /// The stroke colour; `None` for `stroke="none"` or no stroke at all.
    pub stroke: Option<Color>,
    /// `stroke-opacity`, inherited.
    pub stroke_opacity: f64,
    /// The product of the `opacity` of the element and every group around it.
    pub opacity: f64,
}

impl Style {
    /// The style above the root: SVG's initial values (no stroke, opaque).
    pub fn root() -> Style {
        Style {
            stroke: None,
            stroke_opacity: 1.0,
            opacity: 1.0,
        }
    }

    /// The style of `node`, inside `parent`'s.
    pub fn of(node: &Node, parent: &Style) -> Result<Style, SvgError> {
        let mut s = parent.clone();
        if let Some(v) = property(node, "stroke") {
            s.stroke = match v.trim() {
                "none" => None,
                "inherit" => parent.stroke,
                text => Some(Color::from_str(text).map_err(|e| {
                    SvgError::at(node, format!("stroke \"{text}\" is not a colour: {e}"))
                })?),
            };
        }
        if let Some(v) = property(node, "stroke-opacity") {
            s.stroke_opacity = fraction(node, "stroke-opacity", &v)?;
        }
        if let Some(v) = property(node, "opacity") {
            s.opacity = parent.opacity * fraction(node, "opacity", &v)?;
        }
        Ok(s)
    }

    /// What a line drawn in this style is, and its opacity.
    pub fn kind(&self, node: &Node) -> Result<(Kind, f64), SvgError> {
        let Some(c) = self.stroke else {
            return Err(SvgError::at(
                node,
                format!("has no stroke; {}", CONVENTIONS),
            ));
        };
        let kind = match (c.red, c.green, c.blue) {
            (0, 0, 0) => Kind::Boundary,
            (255, 0, 0) => Kind::Mountain,
            (0, 0, 255) => Kind::Valley,
            (255, 255, 0) => Kind::Facet,
            (0, 255, 0) => Kind::Cut,
            (255, 0, 255) => Kind::Hinge,
            (r, g, b) => {
                return Err(SvgError::at(
                    node,
                    format!("stroke rgb({r}, {g}, {b}) is outside the conventions; {CONVENTIONS}"),
                ))
            }
        };
        Ok((
            kind,
            self.opacity * self.stroke_opacity * c.alpha as f64 / 255.0,
        ))
    }
}

const CONVENTIONS: &str = "lines must be black (boundary), red (mountain), blue (valley), yellow (facet), green (cut) or magenta (undriven hinge)";

/// A property from the `style` attribute (which wins) or the presentation attribute.
fn property(node: &Node, name: &str) -> Option<String> {
    let from_style = node.attribute("style").and_then(|style| {
        style.split(';').find_map(|decl| {
            let (k, v) = decl.split_once(':')?;
            (k.trim() == name).then(|| v.trim().to_string())
        })
    });
    from_style.or_else(|| node.attribute(name).map(str::to_string))
}

/// An opacity: a number, or a percentage, clamped to [0, 1] as CSS does.
fn fraction(node: &Node, name: &str, v: &str) -> Result<f64, SvgError> {
    let t = v.trim();
    let (num, scale) = match t.strip_suffix('%') {
        Some(p) => (p, 0.01),
        None => (t, 1.0),
    };
    let x: f64 = num
        .trim()
        .parse()
        .map_err(|_| SvgError::at(node, format!("{name} \"{v}\" is not a number")))?;
    if !x.is_finite() {
        return Err(SvgError::at(node, format!("{name} \"{v}\" is not finite")));
    }
    Ok((x * scale).clamp(0.0, 1.0))
}
