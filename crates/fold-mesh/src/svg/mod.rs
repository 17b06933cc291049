//! SVG crease patterns in Origami Simulator's conventions, read into a FOLD document.
//!
//! The stroke colour of each line says what it is, its opacity how far it folds:
//!
//! | stroke | FOLD assignment | fold angle |
//! | --- | --- | --- |
//! | black | `B` boundary | — |
//! | red | `M` mountain | −opacity × 180° |
//! | blue | `V` valley | +opacity × 180° |
//! | yellow | `F` facet (a flat line of the triangulation) | 0 |
//! | green | `C` cut | — |
//! | magenta | `U` undriven hinge (free to turn) | — |
//!
//! Colours are matched exactly after parsing (`#f00`, `#FF0000`, `red` and `rgb(255,0,0)`
//! are one colour); any other stroke, or none, on a line is an error naming the element and
//! its line. The opacity is `opacity × stroke-opacity`, each from the element's `style`
//! attribute, else its presentation attribute, else 1; `stroke` and `stroke-opacity` are
//! inherited from enclosing groups as in CSS, and a group's `opacity` multiplies its
//! children's.
//!
//! Geometry: `<line>`, `<polyline>`, `<polygon>`, `<rect>` (its four sides) and `<path>`
//! with straight segments (`M L H V Z`, absolute or relative); curved path segments, circles
//! and ellipses are errors (they are not crease lines), and so is `<use>` (expand references
//! before export). `transform` attributes of the element and every enclosing group are
//! applied. `<defs>`, `<clipPath>`, `<mask>`, `<symbol>`,
//! `<marker>`, `<pattern>`, text and metadata are skipped. Lengths are user units (a `px`
//! suffix is accepted; other units are errors); the `viewBox` is ignored, as the FOLD reader
//! scales the sheet anyway.
//!
//! The lines become a planar straight-line graph: endpoints closer than the snap tolerance
//! ([`SvgOptions::snap`], a fraction of the pattern's longer side) are merged, every pair of
//! lines that cross is split at the crossing, and a line that passes within the tolerance of
//! another's endpoint is split there. Lines that then coincide are one edge: a crease over a
//! boundary or facet line wins; a mountain over a valley is an error. SVG's y axis points
//! down; the FOLD document's points up (y negated), so that the pattern seen from +z looks as
//! drawn and a valley folds towards the viewer.

mod planar;
mod shapes;
mod style;

use roxmltree::{Document, Node, ParsingOptions};
use serde_json::{json, Value};

use planar::Segment;
pub use planar::{Graph, GraphEdge, Kind};

/// How SVG crease patterns are read.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct SvgOptions {
    /// Points closer than this fraction of the pattern's longer side are one vertex, and a
    /// line passing that close to a vertex is split there. Default 0.2 %: Origami
    /// Simulator's 3 user units are 0.15 % of its 2016-unit squares and 0.5 % of its
    /// traditional crane's 589-unit square, whose drawing has lines crossing 0.12 % of the
    /// side away from the vertex they were meant to meet.
    pub snap: f64,
}

impl Default for SvgOptions {
    fn default() -> Self {
        SvgOptions { snap: 2e-3 }
    }
}

/// What is wrong with an SVG crease pattern, and where.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{}{message}", location(.line, .element))]
pub struct SvgError {
    /// The 1-based line of the element, when one is to blame.
    pub line: Option<u32>,
    /// The element's tag (`line`, `path`, ...).
    pub element: Option<String>,
    /// What is wrong.
    pub message: String,
}

fn location(line: &Option<u32>, element: &Option<String>) -> String {
    match (line, element) {
        (Some(l), Some(e)) => format!("line {l}, <{e}>: "),
        (Some(l), None) => format!("line {l}: "),
        (None, Some(e)) => format!("<{e}>: "),
        (None, None) => String::new(),
    }
}

impl SvgError {
    fn at(node: &Node, message: impl Into<String>) -> SvgError {
        let pos = node.document().text_pos_at(node.range().start);
        SvgError {
            line: Some(pos.row),
            element: Some(node.tag_name().name().to_string()),
            message: message.into(),
        }
    }

    fn whole(message: impl Into<String>) -> SvgError {
        SvgError {
            line: None,
            element: None,
            message: message.into(),
        }
    }
}

/// Reads an SVG crease pattern into its planar graph (see the [module](self) docs).
///
/// # Errors
/// [`SvgError`]: text that is not XML (with its line), a root that is not `<svg>`, an
/// element with a stroke outside the conventions, an unsupported shape or unit, malformed
/// attributes, coinciding mountain and valley lines, or no boundary line.
pub fn read_svg(text: &str, opts: &SvgOptions) -> Result<Graph, SvgError> {
    if !(opts.snap.is_finite() && opts.snap > 0.0 && opts.snap < 0.5) {
        return Err(SvgError::whole(format!(
            "snap tolerance {} must be in (0, 0.5) (a fraction of the pattern's size)",
            opts.snap
        )));
    }
    // Illustrator's exports carry the SVG 1.1 DOCTYPE; entities declared there are expanded.
    let parsing = ParsingOptions {
        allow_dtd: true,
        ..ParsingOptions::default()
    };
    let doc = Document::parse_with_options(text, parsing).map_err(|e| {
        let pos = e.pos();
        SvgError {
            line: Some(pos.row),
            element: None,
            message: format!("not well-formed XML: {e}"),
        }
    })?;
    let root = doc.root_element();
    if root.tag_name().name() != "svg" {
        return Err(SvgError::at(
            &root,
            "the document's root element must be <svg>",
        ));
    }
    let mut segments = Vec::new();
    let top = style::Style::of(&root, &style::Style::root())?;
    shapes::collect(root, &top, &shapes::Affine::IDENTITY, &mut segments)?;
    if !segments
        .iter()
        .any(|s: &Segment| s.kind == planar::Kind::Boundary)
    {
        return Err(SvgError::whole(
            "no boundary: the sheet's outline must be drawn in black",
        ));
    }
    planar::Graph::build(&segments, opts.snap)
}

/// Reads an SVG crease pattern into a FOLD 1.1 document that [`crate::fold_format`] reads.
///
/// # Errors
/// As [`read_svg`].
pub fn svg_to_fold(text: &str, opts: &SvgOptions) -> Result<Value, SvgError> {
    Ok(read_svg(text, opts)?.to_fold())
}

impl Graph {
    /// The graph as a FOLD document: `vertices_coords` (y up), `edges_vertices`,
    /// `edges_assignment`, `edges_foldAngle` (degrees, `null` for boundary, cut and
    /// undriven edges).
    pub fn to_fold(&self) -> Value {
        let coords: Vec<Value> = self.points.iter().map(|p| json!([p[0], -p[1]])).collect();
        let edges: Vec<Value> = self.edges.iter().map(|e| json!([e.a, e.b])).collect();
        let letters: Vec<Value> = self.edges.iter().map(|e| json!(e.kind.letter())).collect();
        let angles: Vec<Value> = self
            .edges
            .iter()
            .map(|e| match e.kind {
                planar::Kind::Mountain | planar::Kind::Valley | planar::Kind::Facet => {
                    json!(e.angle)
                }
                _ => Value::Null,
            })
            .collect();
        json!({
            "file_spec": 1.1,
            "file_creator": "shellfold (SVG crease pattern, Origami Simulator conventions)",
            "file_classes": ["singleModel"],
            "frame_classes": ["creasePattern"],
            "vertices_coords": coords,
            "edges_vertices": edges,
            "edges_assignment": letters,
            "edges_foldAngle": angles,
        })
    }
}
