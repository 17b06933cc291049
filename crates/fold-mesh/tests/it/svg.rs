//! SVG crease patterns: every stroke type, opacity, transforms, multi-segment paths, lines
//! that cross or end on other lines, and bad input, each on a small hand-written file; the
//! result must also import as a FOLD pattern with its creases where they were drawn.

use fold_mesh::fold_format::read_fold_value;
use fold_mesh::fold_format::ImportOptions;
use fold_mesh::svg::{read_svg, svg_to_fold, Graph, Kind, SvgError, SvgOptions};
use fold_mesh::{Assignment, EdgeKind};

fn svg(body: &str) -> String {
    format!("<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 100 100\">\n{body}\n</svg>\n")
}

const SQUARE: &str = r##"<rect x="0" y="0" width="100" height="100" stroke="#000" fill="none"/>"##;

fn graph(body: &str) -> Graph {
    read_svg(&svg(&format!("{SQUARE}\n{body}")), &SvgOptions::default()).expect("reads")
}

fn err(text: &str) -> SvgError {
    read_svg(text, &SvgOptions::default()).expect_err("must be refused")
}

/// The edges of `kind` as sorted point pairs (rounded to 1e-9).
fn lines(g: &Graph, kind: Kind) -> Vec<[[i64; 2]; 2]> {
    let r = |p: [f64; 2]| [(p[0] * 1e9).round() as i64, (p[1] * 1e9).round() as i64];
    let mut v: Vec<_> = g
        .edges
        .iter()
        .filter(|e| e.kind == kind)
        .map(|e| {
            let (a, b) = (r(g.points[e.a]), r(g.points[e.b]));
            if a <= b {
                [a, b]
            } else {
                [b, a]
            }
        })
        .collect();
    v.sort();
    v
}

fn p(x: f64, y: f64) -> [i64; 2] {
    [(x * 1e9).round() as i64, (y * 1e9).round() as i64]
}

#[test]
fn every_stroke_colour_has_its_kind_and_opacity_sets_the_angle() {
    let g = graph(
        r##"
<line x1="10" y1="10" x2="90" y2="10" stroke="red"/>
<line x1="10" y1="20" x2="90" y2="20" stroke="#0000FF" opacity="0.5"/>
<line x1="10" y1="30" x2="90" y2="30" stroke="rgb(255, 255, 0)"/>
<line x1="10" y1="40" x2="90" y2="40" stroke="#0f0"/>
<line x1="10" y1="50" x2="90" y2="50" stroke="magenta"/>
<line x1="10" y1="60" x2="90" y2="60" style="stroke:#f00;stroke-opacity:0.25"/>
"##,
    );
    let by_y = |y: f64| {
        g.edges
            .iter()
            .find(|e| g.points[e.a][1] == y && g.points[e.b][1] == y)
            .unwrap_or_else(|| panic!("no edge at y = {y}"))
    };
    let expect = [
        (10.0, Kind::Mountain, -180.0),
        (20.0, Kind::Valley, 90.0),
        (30.0, Kind::Facet, 0.0),
        (40.0, Kind::Cut, 0.0),
        (50.0, Kind::Hinge, 0.0),
        (60.0, Kind::Mountain, -45.0),
    ];
    for (y, kind, angle) in expect {
        let e = by_y(y);
        assert_eq!((e.kind, e.angle), (kind, angle), "line at y = {y}");
    }
    assert_eq!(lines(&g, Kind::Boundary).len(), 4);
}

#[test]
fn a_stroke_on_the_root_element_is_inherited() {
    let text = "<svg xmlns=\"http://www.w3.org/2000/svg\" stroke=\"#000\">\n<rect x=\"0\" y=\"0\" width=\"10\" height=\"10\"/>\n<line x1=\"5\" y1=\"0\" x2=\"5\" y2=\"10\" stroke=\"red\"/>\n</svg>";
    let g = read_svg(text, &SvgOptions::default()).expect("reads");
    assert_eq!(lines(&g, Kind::Boundary).len(), 6);
    assert_eq!(lines(&g, Kind::Mountain).len(), 1);
}

#[test]
fn stroke_and_opacity_come_from_groups_and_transforms_compose() {
    // The group moves by (10, 0) then scales by 2 (SVG applies the rightmost first); the
    // line's own transform moves it by (0, 5) inside that.
    let g = graph(
        r##"
<g stroke="#0000ff" opacity="0.5" transform="translate(10,0) scale(2)">
  <line x1="0" y1="0" x2="10" y2="0" transform="translate(0,5)" stroke-opacity="0.5"/>
</g>
"##,
    );
    assert_eq!(
        lines(&g, Kind::Valley),
        vec![[p(10.0, 10.0), p(30.0, 10.0)]],
        "translate(10,0) scale(2) translate(0,5) of (0,0)-(10,0)"
    );
    let e = g.edges.iter().find(|e| e.kind == Kind::Valley).unwrap();
    assert_eq!(e.angle, 45.0, "0.5 × 0.5 × 180°");
}

#[test]
fn paths_polylines_and_polygons_give_their_straight_segments() {
    let g = graph(
        r##"
<path d="M10,10 h20 v20 l-20,0 z M60,10 L70,20" stroke="red"/>
<polyline points="10,60 20,70 30,60" stroke="blue"/>
<polygon points="60,60 80,60 70,80" stroke="yellow"/>
"##,
    );
    assert_eq!(
        lines(&g, Kind::Mountain),
        vec![
            [p(10.0, 10.0), p(10.0, 30.0)],
            [p(10.0, 10.0), p(30.0, 10.0)],
            [p(10.0, 30.0), p(30.0, 30.0)],
            [p(30.0, 10.0), p(30.0, 30.0)],
            [p(60.0, 10.0), p(70.0, 20.0)],
        ]
    );
    assert_eq!(lines(&g, Kind::Valley).len(), 2);
    assert_eq!(lines(&g, Kind::Facet).len(), 3, "a polygon is closed");
}

#[test]
fn crossing_lines_are_split_and_near_endpoints_snap() {
    // Two diagonals cross at the centre; a third line ends 0.035 (below the tolerance of
    // 0.2 % of 100) beside the first diagonal, which is split at its end point.
    let g = graph(
        r##"
<line x1="0" y1="0" x2="100" y2="100" stroke="red"/>
<line x1="0" y1="100" x2="100" y2="0" stroke="blue"/>
<line x1="0" y1="25" x2="24.95" y2="25" stroke="blue"/>
"##,
    );
    let m = lines(&g, Kind::Mountain);
    assert_eq!(
        m.len(),
        3,
        "the red diagonal splits at the centre and at (25, 25): {m:?}"
    );
    assert!(m.contains(&[p(0.0, 0.0), p(24.95, 25.0)]), "{m:?}");
    assert!(m.contains(&[p(24.95, 25.0), p(50.0, 50.0)]), "{m:?}");
    let v = lines(&g, Kind::Valley);
    assert!(v.contains(&[p(0.0, 25.0), p(24.95, 25.0)]), "{v:?}");
    assert!(v.contains(&[p(0.0, 100.0), p(50.0, 50.0)]), "{v:?}");
    // The outline is split where the third line starts on it (the diagonals end at its
    // corners).
    assert_eq!(lines(&g, Kind::Boundary).len(), 5);
    // No two edges cross, none repeats.
    for (i, a) in g.edges.iter().enumerate() {
        for b in &g.edges[..i] {
            let (x, y) = ((a.a.min(a.b), a.a.max(a.b)), (b.a.min(b.b), b.a.max(b.b)));
            assert_ne!(x, y, "a repeated edge");
        }
    }
}

#[test]
fn a_crease_drawn_over_the_outline_or_a_facet_wins() {
    let g = graph(
        r##"
<line x1="50" y1="0" x2="50" y2="100" stroke="yellow"/>
<line x1="50" y1="0" x2="50" y2="100" stroke="red"/>
"##,
    );
    assert!(lines(&g, Kind::Facet).is_empty());
    assert_eq!(lines(&g, Kind::Mountain).len(), 1);
}

#[test]
fn the_fold_document_imports_with_the_creases_where_drawn() {
    let text = svg(&format!(
        "{SQUARE}\n<line x1=\"0\" y1=\"0\" x2=\"100\" y2=\"100\" stroke=\"#00f\" opacity=\"0.5\"/>"
    ));
    let doc = svg_to_fold(&text, &SvgOptions::default()).expect("converts");
    let pat = read_fold_value(doc, &ImportOptions::default()).expect("imports");
    let m = &pat.mesh;
    m.validate().expect("valid mesh");
    assert!(
        (m.sheet_area() - 1e4).abs() < 1e-6,
        "area {}",
        m.sheet_area()
    );
    let creases: Vec<_> = m
        .edges()
        .filter_map(|e| match m.edge_kind(e) {
            EdgeKind::Crease(c) => Some((e, c)),
            _ => None,
        })
        .collect();
    assert_eq!(creases.len(), 1);
    let (e, c) = creases[0];
    assert_eq!((c.assignment, c.angle_deg), (Assignment::Valley, 90.0));
    // y is flipped: the SVG diagonal (0,0)-(100,100) runs from (0,0) to (100,-100).
    let [a, b] = m.edge_vertices(e);
    let (ua, ub) = (m.uv(a), m.uv(b));
    let ends = [ua, ub];
    assert!(
        ends.contains(&[0.0, 0.0]) && ends.contains(&[100.0, -100.0]),
        "{ends:?}"
    );
}

#[test]
fn bad_input_names_the_element_and_its_line() {
    let e = err("<svg><line x1='0'");
    assert!(
        e.message.contains("not well-formed XML") && e.line == Some(1),
        "{e}"
    );

    let e = err("<html/>");
    assert!(e.message.contains("root element must be <svg>"), "{e}");

    let e = err(&svg(&format!(
        "{SQUARE}\n<line x1=\"0\" y1=\"0\" x2=\"1\" y2=\"1\" stroke=\"#123456\"/>"
    )));
    assert_eq!(
        (e.line, e.element.as_deref()),
        (Some(3), Some("line")),
        "{e}"
    );
    assert!(e.message.contains("outside the conventions"), "{e}");
    assert!(e.to_string().starts_with("line 3, <line>: "), "{e}");

    let e = err(&svg(&format!(
        "{SQUARE}\n<line x1=\"0\" y1=\"0\" x2=\"1\" y2=\"1\"/>"
    )));
    assert!(e.message.contains("has no stroke"), "{e}");

    let e = err(&svg(&format!(
        "{SQUARE}\n<path d=\"M0,0 C10,10 20,10 30,0\" stroke=\"red\"/>"
    )));
    assert!(
        e.message.contains("curved path segments") && e.line == Some(3),
        "{e}"
    );

    let e = err(&svg(&format!(
        "{SQUARE}\n<circle cx=\"5\" cy=\"5\" r=\"2\" stroke=\"red\"/>"
    )));
    assert!(
        e.message.contains("curved shapes") && e.element.as_deref() == Some("circle"),
        "{e}"
    );

    let e = err(&svg(&format!("{SQUARE}\n<use href=\"#crease\"/>")));
    assert!(e.message.contains("<use>") && e.line == Some(3), "{e}");

    let e = err(&svg(
        "<line x1=\"0\" y1=\"0\" x2=\"1\" y2=\"1\" stroke=\"red\"/>",
    ));
    assert!(e.message.contains("no boundary"), "{e}");

    let e = err(&svg(&format!(
        "{SQUARE}\n<line x1=\"0\" y1=\"0\" x2=\"1cm\" y2=\"1\" stroke=\"red\"/>"
    )));
    assert!(e.message.contains("user units"), "{e}");

    let e = err(&svg(&format!(
        "{SQUARE}\n<line x1=\"50\" y1=\"0\" x2=\"50\" y2=\"100\" stroke=\"red\"/>\n<line x1=\"50\" y1=\"0\" x2=\"50\" y2=\"100\" stroke=\"blue\"/>"
    )));
    assert!(
        e.message
            .contains("valley line coincides with the mountain line at line 3"),
        "{e}"
    );
}

#[test]
fn reading_is_deterministic() {
    let text = svg(&format!(
        "{SQUARE}\n<line x1=\"0\" y1=\"0\" x2=\"100\" y2=\"100\" stroke=\"red\"/>\n<line x1=\"0\" y1=\"100\" x2=\"100\" y2=\"0\" stroke=\"blue\"/>"
    ));
    let a = svg_to_fold(&text, &SvgOptions::default()).unwrap();
    let b = svg_to_fold(&text, &SvgOptions::default()).unwrap();
    assert_eq!(a.to_string(), b.to_string());
}
