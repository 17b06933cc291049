//! FOLD import and export: the real Origami Simulator files, faces traced from edges, legacy
//! and derived angles, every malformed-input error, and the export/import round trip.

use std::collections::{BTreeMap, HashMap, HashSet};
use std::path::{Path, PathBuf};

use fold_mesh::fold_format::{
    read_fold, read_fold_file, read_fold_value, to_string_pretty, write_fold, ExportOptions,
    FoldError, FoldPattern, ImportOptions,
};
use fold_mesh::{
    polygon_area, Assignment, Crease, EdgeKind, InsertOptions, Mesh, Resolution, VertexId,
};
use serde_json::{json, Value};

// ---------------------------------------------------------------------------------------------
// Helpers

/// The Origami Simulator patterns committed under `assets/patterns/origami-simulator`.
const PATTERNS: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../assets/patterns/origami-simulator"
);

fn pattern_path(name: &str) -> PathBuf {
    let p = Path::new(PATTERNS).join(name);
    assert!(p.exists(), "{} not found in the repository", p.display());
    p
}

fn load_json(name: &str) -> Value {
    let text = std::fs::read_to_string(pattern_path(name)).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn read(doc: &Value) -> Result<FoldPattern, FoldError> {
    read_fold_value(doc.clone(), &ImportOptions::default())
}

fn err(doc: &Value) -> String {
    match read(doc) {
        Ok(_) => panic!("expected an error for {doc}"),
        Err(e) => e.to_string(),
    }
}

fn assert_names(msg: &str, parts: &[&str]) {
    for p in parts {
        assert!(msg.contains(p), "error {msg:?} does not mention {p:?}");
    }
}

/// The file's B edges chained into the outline polygon, in (x, z) for 3D files.
fn outline_area(doc: &Value) -> f64 {
    let coords = doc["vertices_coords"].as_array().unwrap();
    let pt = |v: usize| {
        let c = coords[v].as_array().unwrap();
        let x = c[0].as_f64().unwrap();
        let y = c[c.len() - 1].as_f64().unwrap();
        [x, y]
    };
    let edges = doc["edges_vertices"].as_array().unwrap();
    let asg = doc["edges_assignment"].as_array().unwrap();
    let mut adj: HashMap<usize, Vec<usize>> = HashMap::new();
    for (e, a) in edges.iter().zip(asg) {
        if a == "B" {
            let u = e[0].as_u64().unwrap() as usize;
            let v = e[1].as_u64().unwrap() as usize;
            adj.entry(u).or_default().push(v);
            adj.entry(v).or_default().push(u);
        }
    }
    assert!(adj.values().all(|n| n.len() == 2), "outline is one loop");
    let start = *adj.keys().min().unwrap();
    let (mut prev, mut cur) = (start, adj[&start][0]);
    let mut poly = vec![pt(start)];
    while cur != start {
        poly.push(pt(cur));
        let n = &adj[&cur];
        let nx = if n[0] == prev { n[1] } else { n[0] };
        prev = cur;
        cur = nx;
    }
    assert_eq!(poly.len(), adj.len(), "outline visits every B vertex once");
    polygon_area(&poly).abs()
}

fn letters(doc: &Value) -> Vec<String> {
    doc["edges_assignment"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a.as_str().unwrap().to_string())
        .collect()
}

fn count_kinds(m: &Mesh) -> BTreeMap<&'static str, usize> {
    let mut c = BTreeMap::new();
    for e in m.edges() {
        let k = match m.edge_kind(e) {
            EdgeKind::Plain => "plain",
            EdgeKind::Boundary => "B",
            EdgeKind::Crease(c) => match c.assignment {
                Assignment::Mountain => "M",
                Assignment::Valley => "V",
                Assignment::Flat => "F",
                Assignment::Unassigned => "U",
            },
        };
        *c.entry(k).or_insert(0) += 1;
    }
    c
}

fn face_area_sum(m: &Mesh) -> f64 {
    m.faces().map(|f| m.face_area(f)).sum()
}

/// Crease edges keyed by their (sorted) vertex pair.
fn creases(m: &Mesh) -> BTreeMap<(u32, u32), (char, i64, u32)> {
    m.edges()
        .filter_map(|e| {
            let c = *m.edge_kind(e).crease()?;
            let [a, b] = m.edge_vertices(e);
            Some((
                (a.0.min(b.0), a.0.max(b.0)),
                (
                    c.assignment.letter(),
                    (c.angle_deg * 1e6).round() as i64,
                    c.fold.0,
                ),
            ))
        })
        .collect()
}

/// Checks one Origami Simulator file against its own arrays.
fn check_real_pattern(name: &str, nv: usize, ne: usize, nf: usize) -> (Value, FoldPattern) {
    let doc = load_json(name);
    let p = read_fold_file(pattern_path(name)).unwrap();
    let m = &p.mesh;
    m.validate().unwrap();
    assert_eq!(m.n_vertices(), nv);
    assert_eq!(p.edge_map.len(), ne);
    let file_faces = doc["faces_vertices"].as_array().unwrap();
    assert_eq!(file_faces.len(), nf);
    let n_tris: usize = file_faces
        .iter()
        .map(|f| f.as_array().unwrap().len() - 2)
        .sum();
    assert_eq!(m.n_faces(), n_tris);

    // Coordinates: the x–z plane seen from +y, (u, v) = (x, −z), and back.
    assert_eq!(p.plane.normal, [0.0, 1.0, 0.0]);
    let coords = doc["vertices_coords"].as_array().unwrap();
    for (i, c) in coords.iter().enumerate() {
        let c: Vec<f64> = c
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        let uv = m.uv(VertexId(i as u32));
        // `doc` was parsed by serde_json, which may be one ulp off; the import reads exactly.
        let ulp = |x: f64| 2.0 * f64::EPSILON * x.abs();
        assert!(
            (uv[0] - c[0]).abs() <= ulp(c[0]) && (uv[1] + c[2]).abs() <= ulp(c[2]),
            "vertex {i}: {uv:?} is not (x, -z) of {c:?}"
        );
        let back = p.plane.to_fold(uv);
        for k in 0..3 {
            assert!((back[k] - c[k]).abs() < 1e-15, "vertex {i} maps back");
        }
    }
    // The file's triangles are already counter-clockwise in (x, −z): they appear unchanged.
    let tris: HashSet<[u32; 3]> = m.faces().map(|f| m.face_vertices(f).map(|v| v.0)).collect();
    for f in file_faces {
        let f: Vec<u32> = f
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_u64().unwrap() as u32)
            .collect();
        if f.len() == 3 {
            assert!(
                tris.contains(&[f[0], f[1], f[2]]),
                "face {f:?} kept as given"
            );
        }
    }

    // Every FOLD edge is one mesh edge of the right kind; fold id = FOLD edge index.
    let asg = letters(&doc);
    let angles = doc["edges_foldAngle"].as_array().unwrap();
    let mut seen = HashSet::new();
    for (i, es) in p.edge_map.iter().enumerate() {
        assert_eq!(es.len(), 1, "edge {i}");
        let e = es[0];
        assert!(seen.insert(e), "mesh edge {e} used twice");
        let [a, b] = m.edge_vertices(e);
        let fe = doc["edges_vertices"][i].as_array().unwrap();
        let fe: HashSet<u32> = fe.iter().map(|x| x.as_u64().unwrap() as u32).collect();
        assert_eq!(
            fe,
            HashSet::from([a.0, b.0]),
            "edge {i} joins the file's vertices"
        );
        match (asg[i].as_str(), m.edge_kind(e)) {
            ("B", EdgeKind::Boundary) => assert!(angles[i].is_null()),
            (l, EdgeKind::Crease(c)) if l != "B" => {
                assert_eq!(c.assignment.letter().to_string(), l, "edge {i}");
                assert_eq!(c.fold.0 as usize, i);
                assert_eq!(c.angle_deg, angles[i].as_f64().unwrap(), "edge {i} angle");
            }
            (l, k) => panic!("edge {i} is {l} in the file but {k:?} in the mesh"),
        }
    }
    // Counts: M/V/F as in the file, B edges exactly the mesh outline, plain only diagonals.
    let kinds = count_kinds(m);
    for l in ["M", "V", "F", "B"] {
        let in_file = asg.iter().filter(|a| *a == l).count();
        assert_eq!(kinds.get(l).copied().unwrap_or(0), in_file, "{l} edges");
    }
    let n_boundary = m.edges().filter(|&e| m.is_boundary_edge(e)).count();
    assert_eq!(n_boundary, asg.iter().filter(|a| *a == "B").count());
    assert_eq!(kinds.get("plain").copied().unwrap_or(0), n_tris - nf);

    // Area: the file's outline polygon.
    let area = outline_area(&doc);
    assert!(
        (m.sheet_area() - area).abs() < 1e-12 * area,
        "{} vs {area}",
        m.sheet_area()
    );
    assert!((face_area_sum(m) - area).abs() < 1e-12 * area);

    assert_eq!(p.meta.frame_unit.as_deref(), Some("unit"));
    assert_eq!(p.meta.file_spec, Some(1.1));
    assert_eq!(p.meta.unit_in_metres(), None);
    assert!(!p.faces_traced);
    (doc, p)
}

/// A 2D unit square with a centre vertex and four creases to it (edges 0–3 outline, 4–7
/// creases), no faces.
fn square_x() -> Value {
    json!({
        "file_spec": 1.1,
        "vertices_coords": [[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0.5]],
        "edges_vertices": [[0, 1], [1, 2], [2, 3], [3, 0], [0, 4], [1, 4], [2, 4], [3, 4]],
        "edges_assignment": ["B", "B", "B", "B", "V", "M", "V", "M"],
        "edges_foldAngle": [null, null, null, null, 90, -90, 90, -90]
    })
}

// ---------------------------------------------------------------------------------------------
// Real files

#[test]
fn traditional_crane_imports() {
    let (doc, p) = check_real_pattern("traditional-crane.fold", 60, 135, 76);
    assert_eq!(p.mesh.n_edges(), 135 + 28, "one plain diagonal per quad");
    assert_eq!(p.meta.frame_title.as_deref(), Some("crane_flat"));
    // The angles of the file: ±180, ±135, ±90, ±45.
    let mut set: Vec<i64> = p
        .mesh
        .edges()
        .filter_map(|e| p.mesh.edge_kind(e).crease().map(|c| c.angle_deg as i64))
        .collect::<HashSet<_>>()
        .into_iter()
        .collect();
    set.sort();
    assert_eq!(set, vec![-180, -135, -45, 0, 45, 90, 135, 180]);
    let k = count_kinds(&p.mesh);
    assert_eq!((k["M"], k["V"], k["F"], k["B"]), (64, 47, 10, 14));
    // Every key of the file is a known one.
    assert!(
        p.extra.is_empty(),
        "{:?}",
        p.extra.keys().collect::<Vec<_>>()
    );
    assert_eq!(p.meta.file_author.as_deref(), Some(""));
    assert_eq!(doc["frame_classes"], json!(["foldedForm"]));
}

#[test]
fn bird_base_imports() {
    let (_, p) = check_real_pattern("bird-base.fold", 13, 28, 16);
    assert_eq!(
        p.mesh.n_edges(),
        28,
        "all faces are triangles: no diagonals"
    );
    let k = count_kinds(&p.mesh);
    assert_eq!((k["M"], k["V"], k["B"]), (12, 8, 8));
    assert_eq!(p.meta.title(), Some("birdBase_flat"));
}

#[test]
fn crane_faces_rebuilt_from_edges() {
    let mut doc = load_json("traditional-crane.fold");
    let given = read(&doc).unwrap();
    doc.as_object_mut().unwrap().remove("faces_vertices");
    let traced = read(&doc).unwrap();
    traced.mesh.validate().unwrap();
    assert!(traced.faces_traced);
    assert_eq!(
        traced.face_map.iter().max().unwrap() + 1,
        76,
        "76 traced faces"
    );
    assert_eq!(traced.mesh.n_faces(), given.mesh.n_faces());
    let (a, b) = (traced.mesh.sheet_area(), given.mesh.sheet_area());
    assert!((a - b).abs() < 1e-12 * b, "{a} vs {b}");
    assert!((face_area_sum(&traced.mesh) - b).abs() < 1e-12 * b);
    assert_eq!(creases(&traced.mesh), creases(&given.mesh));
    assert_eq!(creases(&traced.mesh).len(), 121);
    // Without faces the front side comes from the dominant axis: still (x, −z).
    assert_eq!(traced.plane.normal, [0.0, 1.0, 0.0]);
    assert_eq!(traced.mesh.uvs(), given.mesh.uvs());
}

#[test]
fn square_faces_traced_in_2d() {
    let p = read(&square_x()).unwrap();
    p.mesh.validate().unwrap();
    assert_eq!(p.mesh.n_faces(), 4);
    assert_eq!(p.mesh.n_edges(), 8);
    assert!((p.mesh.sheet_area() - 1.0).abs() < 1e-15);
    let c = p.mesh.edge_kind(p.edge_map[5][0]);
    assert_eq!(
        c,
        EdgeKind::Crease(Crease {
            fold: fold_mesh::FoldId(5),
            assignment: Assignment::Mountain,
            angle_deg: -90.0
        })
    );
    // Identity map for 2D.
    assert_eq!(p.mesh.uv(VertexId(4)), [0.5, 0.5]);
    assert_eq!(p.plane.normal, [0.0, 0.0, 1.0]);
}

#[test]
fn sheet_with_a_hole() {
    // A square with a square hole, joined by four creases; faces traced, then given.
    let mut doc = json!({
        "vertices_coords": [[0, 0], [1, 0], [1, 1], [0, 1],
                            [0.25, 0.25], [0.75, 0.25], [0.75, 0.75], [0.25, 0.75]],
        "edges_vertices": [[0, 1], [1, 2], [2, 3], [3, 0], [4, 5], [5, 6], [6, 7], [7, 4],
                           [0, 4], [1, 5], [2, 6], [3, 7]],
        "edges_assignment": ["B", "B", "B", "B", "B", "B", "B", "B", "M", "V", "M", "V"]
    });
    let traced = read(&doc).unwrap();
    traced.mesh.validate().unwrap();
    assert_eq!(traced.mesh.boundary_loops().len(), 2);
    assert!((traced.mesh.sheet_area() - 0.75).abs() < 1e-15);
    assert_eq!(count_kinds(&traced.mesh)["B"], 8);
    doc["faces_vertices"] = json!([[0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6], [3, 0, 4, 7]]);
    let given = read(&doc).unwrap();
    assert_eq!(creases(&given.mesh), creases(&traced.mesh));
    // Listing the hole as a face makes its B edges interior: an error.
    doc["faces_vertices"]
        .as_array_mut()
        .unwrap()
        .push(json!([4, 5, 6, 7]));
    assert_names(&err(&doc), &["assigned B", "both sides"]);
}

#[test]
fn clockwise_2d_faces_and_scale() {
    // Faces listed clockwise (against the spec) still import, counter-clockwise.
    let mut doc = square_x();
    doc["faces_vertices"] = json!([[0, 4, 1], [1, 4, 2], [2, 4, 3], [3, 4, 0]]);
    let p = read_fold_value(
        doc,
        &ImportOptions {
            scale: 0.2,
            ..ImportOptions::default()
        },
    )
    .unwrap();
    p.mesh.validate().unwrap();
    assert!((p.mesh.sheet_area() - 0.04).abs() < 1e-15);
    assert_eq!(p.mesh.uv(VertexId(2)), [0.2, 0.2]);
    assert_eq!(p.plane.to_fold([0.2, 0.2]), [1.0, 1.0, 0.0]);
}

// ---------------------------------------------------------------------------------------------
// Angles

#[test]
fn legacy_radians_key() {
    let mut doc = load_json("bird-base.fold");
    let deg = read(&doc).unwrap();
    let obj = doc.as_object_mut().unwrap();
    let a = obj.remove("edges_foldAngle").unwrap();
    let rad: Vec<Value> = a
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().map_or(Value::Null, |d| json!(d.to_radians())))
        .collect();
    obj.insert("edges_foldAngles".into(), Value::Array(rad));
    let p = read(&doc).unwrap();
    let (a, b) = (creases(&p.mesh), creases(&deg.mesh));
    assert_eq!(a, b);
    assert!(a.values().any(|c| c.1 == 90_000_000), "a 90 degree valley");
    // Degrees under the legacy key are out of range for radians: an error, not a misreading.
    doc["edges_foldAngles"][9] = json!(180);
    assert_names(&err(&doc), &["edges_foldAngles[9]", "radians"]);
}

#[test]
fn missing_angles_are_derived_from_assignment() {
    let mut doc = load_json("traditional-crane.fold");
    doc.as_object_mut().unwrap().remove("edges_foldAngle");
    let p = read(&doc).unwrap();
    let asg = letters(&doc);
    for (i, es) in p.edge_map.iter().enumerate() {
        let want = match asg[i].as_str() {
            "M" => -180.0,
            "V" => 180.0,
            "F" => 0.0,
            _ => continue,
        };
        assert_eq!(p.mesh.edge_kind(es[0]).crease().unwrap().angle_deg, want);
    }
    // A single null among numbers is derived too.
    let mut doc = square_x();
    doc["edges_foldAngle"][5] = Value::Null;
    let p = read(&doc).unwrap();
    assert_eq!(
        p.mesh
            .edge_kind(p.edge_map[5][0])
            .crease()
            .unwrap()
            .angle_deg,
        -180.0
    );
    assert_eq!(
        p.mesh
            .edge_kind(p.edge_map[4][0])
            .crease()
            .unwrap()
            .angle_deg,
        90.0
    );
}

#[test]
fn missing_assignment_is_inferred() {
    let mut doc = square_x();
    doc.as_object_mut().unwrap().remove("edges_assignment");
    let p = read(&doc).unwrap();
    let k = count_kinds(&p.mesh);
    assert_eq!((k["B"], k["M"], k["V"]), (4, 2, 2));
}

#[test]
fn join_edges_are_plain() {
    let mut doc = square_x();
    doc["edges_assignment"][6] = json!("J");
    doc["edges_foldAngle"][6] = Value::Null;
    let p = read(&doc).unwrap();
    assert_eq!(p.mesh.edge_kind(p.edge_map[6][0]), EdgeKind::Plain);
}

#[test]
fn outline_cut_is_boundary() {
    let mut doc = square_x();
    doc["edges_assignment"][2] = json!("C");
    let p = read(&doc).unwrap();
    assert_eq!(p.mesh.edge_kind(p.edge_map[2][0]), EdgeKind::Boundary);
}

// ---------------------------------------------------------------------------------------------
// Malformed input

#[test]
fn json_syntax_error_has_line_and_column() {
    let text = "{\n  \"vertices_coords\": [[0, 0], [1, 0]],\n  \"edges_vertices\": [[0, 1]\n  \"edges_assignment\": [\"B\"]\n}";
    let e = read_fold(text).unwrap_err();
    match &e {
        FoldError::Json { line, column, .. } => assert_eq!((*line, *column), (4, 3)),
        other => panic!("{other:?}"),
    }
    assert_names(&e.to_string(), &["line 4", "column 3"]);
}

#[test]
fn strings_and_unknown_keys_parse_like_serde_json() {
    let text = r#"{
        "frame_title": "a\"b\\ \u00e9 \ud83d\ude00 \/ \t ü",
        "vertices_coords": [[0, 0], [1.0, 0e0], [1E0, 1], [-0, 1], [0.5, 5e-1]],
        "edges_vertices": [[0, 1], [1, 2], [2, 3], [3, 0], [0, 4], [1, 4], [2, 4], [3, 4]],
        "edges_assignment": ["B", "B", "B", "B", "V", "M", "V", "M"],
        "my:custom": {"list": [true, false, null, -12, 18446744073709551615, 1.5e300, "x"]}
    }"#;
    let p = read_fold(text).unwrap();
    let doc: Value = serde_json::from_str(text).unwrap();
    assert_eq!(p.meta.frame_title.as_deref(), doc["frame_title"].as_str());
    assert_eq!(p.meta.frame_title.as_deref(), Some("a\"b\\ é 😀 / \t ü"));
    assert_eq!(p.extra["my:custom"], doc["my:custom"]);
    assert_eq!(p.mesh.n_faces(), 4);
}

#[test]
fn not_an_object() {
    assert_names(
        &read_fold("[1, 2]").unwrap_err().to_string(),
        &["JSON object", "array"],
    );
}

#[test]
fn missing_keys() {
    for key in ["vertices_coords", "edges_vertices"] {
        let mut doc = square_x();
        doc.as_object_mut().unwrap().remove(key);
        assert_names(&err(&doc), &["missing key", key]);
    }
    // Geometry only inside file_frames is not read.
    let mut doc = json!({ "file_frames": [square_x()] });
    doc["file_spec"] = json!(1.1);
    assert_names(&err(&doc), &["vertices_coords", "file_frames"]);
}

#[test]
fn wrong_types() {
    let cases: Vec<(&str, Value, &str)> = vec![
        (
            "vertices_coords",
            json!({"a": 1}),
            "vertices_coords must be an array",
        ),
        (
            "vertices_coords",
            json!([[0, 0], [1, 0], "x", [0, 1], [0.5, 0.5]]),
            "vertices_coords[2]",
        ),
        (
            "vertices_coords",
            json!([[0, 0], [1, 0], [1, null], [0, 1], [0.5, 0.5]]),
            "vertices_coords[2][1]",
        ),
        (
            "vertices_coords",
            json!([[0, 0], [1, 0, 0], [1, 1], [0, 1], [0.5, 0.5]]),
            "vertices_coords[1] has 3 coordinates, but vertices_coords[0] has 2",
        ),
        (
            "edges_vertices",
            json!([[0, 1], [1, "a"]]),
            "edges_vertices[1]",
        ),
        (
            "edges_vertices",
            json!([[0, 1], [1, 2, 3]]),
            "edges_vertices[1] has 3 vertices",
        ),
        (
            "edges_vertices",
            json!([[0, 1], [1, -2]]),
            "edges_vertices[1]",
        ),
        (
            "edges_vertices",
            json!([[0, 1], [2, 2]]),
            "edges_vertices[1] joins vertex 2 to itself",
        ),
        (
            "edges_foldAngle",
            json!([null, null, null, null, 90, "big", 90, -90]),
            "edges_foldAngle[5]",
        ),
        (
            "edges_assignment",
            json!(["B", "B", "B", "B", "V", 7, "V", "M"]),
            "edges_assignment[5]",
        ),
        ("frame_title", json!(3), "frame_title must be a string"),
        ("faces_vertices", json!([[0, 1, "q"]]), "faces_vertices[0]"),
    ];
    for (key, val, want) in cases {
        let mut doc = square_x();
        doc[key] = val;
        assert_names(&err(&doc), &[want]);
    }
}

#[test]
fn wrong_lengths() {
    let mut doc = load_json("bird-base.fold");
    doc["edges_assignment"].as_array_mut().unwrap().pop();
    assert_names(
        &err(&doc),
        &["edges_assignment has 27 entries but edges_vertices has 28"],
    );
    let mut doc = load_json("bird-base.fold");
    doc["edges_foldAngle"]
        .as_array_mut()
        .unwrap()
        .push(json!(0));
    assert_names(
        &err(&doc),
        &["edges_foldAngle has 29 entries but edges_vertices has 28"],
    );
}

#[test]
fn indices_out_of_range() {
    let mut doc = load_json("bird-base.fold");
    doc["edges_vertices"][7] = json!([3, 99]);
    assert_names(
        &err(&doc),
        &["edges_vertices[7] refers to vertex 99, but there are 13 vertices"],
    );
    let mut doc = load_json("bird-base.fold");
    doc["faces_vertices"][2] = json!([0, 1, 13]);
    assert_names(
        &err(&doc),
        &["faces_vertices[2] refers to vertex 13, but there are 13 vertices"],
    );
}

#[test]
fn unknown_assignment_letter() {
    let mut doc = square_x();
    doc["edges_assignment"][5] = json!("X");
    let e = err(&doc);
    assert_names(&e, &["edges_assignment[5]", "\"X\""]);
}

#[test]
fn non_planar_coordinates() {
    let mut doc = load_json("traditional-crane.fold");
    doc["vertices_coords"][4][1] = json!(0.05);
    let e = read(&doc).unwrap_err();
    assert!(matches!(e, FoldError::NotFlat { vertex: 4, .. }), "{e:?}");
    assert_names(&e.to_string(), &["not flat", "vertex 4"]);
    // Tilted but planar is fine, and maps back.
    let mut doc = load_json("bird-base.fold");
    let (s, c) = (0.3f64.sin(), 0.3f64.cos());
    for p in doc["vertices_coords"].as_array_mut().unwrap() {
        let (x, z) = (p[0].as_f64().unwrap(), p[2].as_f64().unwrap());
        *p = json!([x, s * z + 1.0, c * z]);
    }
    let p = read(&doc).unwrap();
    p.mesh.validate().unwrap();
    assert!((p.mesh.sheet_area() - 2.0).abs() < 1e-6);
    let q = p.plane.to_fold(p.mesh.uv(VertexId(3)));
    let want = &doc["vertices_coords"][3];
    for k in 0..3 {
        assert!((q[k] - want[k].as_f64().unwrap()).abs() < 1e-12);
    }
}

#[test]
fn crossing_edges() {
    // The square's diagonals without a vertex where they cross.
    let doc = json!({
        "vertices_coords": [[0, 0], [1, 0], [1, 1], [0, 1]],
        "edges_vertices": [[0, 1], [1, 2], [2, 3], [3, 0], [0, 2], [1, 3]],
        "edges_assignment": ["B", "B", "B", "B", "V", "M"]
    });
    let e = err(&doc);
    assert_names(
        &e,
        &[
            "edges_vertices[4]",
            "edges_vertices[5]",
            "cross",
            "(0.5, 0.5)",
        ],
    );
    // A crease ending on another one's interior (T-junction without a vertex).
    let mut doc = square_x();
    doc["vertices_coords"]
        .as_array_mut()
        .unwrap()
        .push(json!([0.25, 0.25]));
    doc["edges_vertices"]
        .as_array_mut()
        .unwrap()
        .push(json!([5, 3]));
    doc["edges_assignment"]
        .as_array_mut()
        .unwrap()
        .push(json!("F"));
    doc["edges_foldAngle"]
        .as_array_mut()
        .unwrap()
        .push(json!(0));
    assert_names(
        &err(&doc),
        &[
            "edges_vertices[4]",
            "edges_vertices[8]",
            "touch",
            "vertex 5",
        ],
    );
    // Collinear edges running along each other.
    let mut doc = square_x();
    doc["edges_vertices"]
        .as_array_mut()
        .unwrap()
        .push(json!([0, 2]));
    doc["edges_assignment"]
        .as_array_mut()
        .unwrap()
        .push(json!("F"));
    doc["edges_foldAngle"]
        .as_array_mut()
        .unwrap()
        .push(json!(0));
    assert_names(&err(&doc), &["edges_vertices[", "overlap"]);
}

#[test]
fn duplicate_edges() {
    let mut doc = square_x();
    doc["edges_vertices"]
        .as_array_mut()
        .unwrap()
        .push(json!([4, 0]));
    doc["edges_assignment"]
        .as_array_mut()
        .unwrap()
        .push(json!("V"));
    doc["edges_foldAngle"]
        .as_array_mut()
        .unwrap()
        .push(json!(90));
    assert_names(
        &err(&doc),
        &["edges_vertices[4] and edges_vertices[8]", "duplicate"],
    );
}

#[test]
fn coincident_vertices() {
    let mut doc = square_x();
    doc["vertices_coords"]
        .as_array_mut()
        .unwrap()
        .push(json!([1, 1]));
    assert_names(&err(&doc), &["vertices 2 and 5 coincide"]);
}

#[test]
fn faces_that_are_not_simple_polygons() {
    let square = json!({
        "vertices_coords": [[0, 0], [1, 0], [1, 1], [0, 1]],
        "edges_vertices": [[0, 1], [1, 2], [2, 3], [3, 0]],
        "edges_assignment": ["B", "B", "B", "B"]
    });
    let cases: Vec<(Value, &[&str])> = vec![
        (
            json!([[0, 1, 3, 2]]),
            &["faces_vertices[0] is not a simple polygon", "cross"],
        ),
        (
            json!([[0, 1, 2, 0, 3]]),
            &["faces_vertices[0]", "vertex 0 twice"],
        ),
        (json!([[0, 1]]), &["faces_vertices[0]", "2 vertices"]),
        (
            json!([[0, 1, 2], [0, 1, 2], [0, 2, 3]]),
            &["faces_vertices[1]", "overlaps faces_vertices[0]"],
        ),
    ];
    for (faces, want) in cases {
        let mut doc = square.clone();
        doc["faces_vertices"] = faces;
        assert_names(&err(&doc), want);
    }
    // Traced faces: an edge that ends inside a face.
    let mut doc = square_x();
    let o = doc.as_object_mut().unwrap();
    o.insert(
        "edges_vertices".into(),
        json!([[0, 1], [1, 2], [2, 3], [3, 0], [0, 4]]),
    );
    o.insert("edges_assignment".into(), json!(["B", "B", "B", "B", "V"]));
    o.remove("edges_foldAngle");
    assert_names(&err(&doc), &["edges_vertices[4]", "both sides"]);
}

#[test]
fn assignments_that_contradict_the_sheet() {
    // B inside the sheet.
    let mut doc = square_x();
    doc["edges_assignment"][4] = json!("B");
    assert_names(
        &err(&doc),
        &["edges_vertices[4]", "assigned B", "both sides"],
    );
    // A crease on the outline.
    let mut doc = square_x();
    doc["edges_assignment"][0] = json!("M");
    assert_names(&err(&doc), &["edges_vertices[0]", "outline", "must be B"]);
    // A cut through the sheet.
    let mut doc = square_x();
    doc["edges_assignment"][4] = json!("C");
    assert_names(&err(&doc), &["edges_vertices[4]", "cut", "not supported"]);
    // An angle whose sign contradicts the letter.
    let mut doc = square_x();
    doc["edges_foldAngle"][5] = json!(90);
    assert_names(
        &err(&doc),
        &[
            "edges_foldAngle[5]",
            "contradicts",
            "edges_assignment[5] = M",
        ],
    );
    // Out of range.
    let mut doc = square_x();
    doc["edges_foldAngle"][4] = json!(270);
    assert_names(&err(&doc), &["edges_foldAngle[4]", "outside [-180, 180]"]);
    // An edge that no face has as a side.
    let doc = json!({
        "vertices_coords": [[0, 0], [1, 0], [1, 1], [0, 1]],
        "edges_vertices": [[0, 1], [1, 2], [2, 3], [3, 0], [1, 3]],
        "edges_assignment": ["B", "B", "B", "B", "V"],
        "faces_vertices": [[0, 1, 2], [0, 2, 3]]
    });
    assert_names(
        &err(&doc),
        &["edges_vertices[4] (vertices 1–3) is not a side of any face"],
    );
    // An outline side missing from the edges.
    let doc = json!({
        "vertices_coords": [[0, 0], [1, 0], [1, 1], [0, 1]],
        "edges_vertices": [[0, 1], [1, 2], [2, 3], [0, 2]],
        "edges_assignment": ["B", "B", "B", "V"],
        "faces_vertices": [[0, 1, 2], [0, 2, 3]]
    });
    assert_names(&err(&doc), &["outline runs along vertices 3–0"]);
}

// ---------------------------------------------------------------------------------------------
// Export and round trip

fn creased_rectangle() -> Mesh {
    let mut m = Mesh::rectangle(0.3, 0.2, Resolution::EdgeLength(0.04)).unwrap();
    let o = InsertOptions::default();
    let f = m.new_fold_id();
    m.insert_segment([0.0, 0.0], [0.3, 0.2], Crease::new(f, 180.0), &o)
        .unwrap();
    let f = m.new_fold_id();
    m.insert_segment([0.0, 0.13], [0.3, 0.07], Crease::new(f, -135.0), &o)
        .unwrap();
    let f = m.new_fold_id();
    m.insert_segment([0.1, 0.0], [0.1, 0.2], Crease::new(f, -90.0), &o)
        .unwrap();
    m.validate().unwrap();
    m
}

type Tri = [u32; 3];
fn tri_set(m: &Mesh) -> HashSet<Tri> {
    m.faces()
        .map(|f| {
            let t = m.face_vertices(f).map(|v| v.0);
            let k = (0..3).min_by_key(|&k| t[k]).unwrap();
            [t[k], t[(k + 1) % 3], t[(k + 2) % 3]]
        })
        .collect()
}
fn kinds_by_pair(m: &Mesh) -> HashMap<(u32, u32), EdgeKind> {
    m.edges()
        .map(|e| {
            let [a, b] = m.edge_vertices(e);
            ((a.0.min(b.0), a.0.max(b.0)), m.edge_kind(e))
        })
        .collect()
}

#[test]
fn round_trip_keeps_the_mesh() {
    let m = creased_rectangle();
    let text = to_string_pretty(
        &m,
        &ExportOptions {
            title: Some("test".into()),
            ..ExportOptions::default()
        },
    )
    .unwrap();
    let p = read_fold(&text).unwrap();
    let r = &p.mesh;
    r.validate().unwrap();
    assert_eq!(r.n_vertices(), m.n_vertices());
    for v in m.vertices() {
        assert_eq!(r.uv(v), m.uv(v), "{v}");
    }
    assert_eq!(tri_set(r), tri_set(&m));
    assert_eq!(kinds_by_pair(r), kinds_by_pair(&m));
    assert!((r.sheet_area() - m.sheet_area()).abs() < 1e-15);
    assert_eq!(p.meta.title(), Some("test"));
    assert_eq!(p.meta.frame_unit.as_deref(), Some("m"));
    assert_eq!(p.meta.file_creator.as_deref(), Some("shellfold"));
    // The three folds keep their ids, so new ones stay distinct.
    let folds: HashSet<u32> = kinds_by_pair(r)
        .values()
        .filter_map(|k| k.crease().map(|c| c.fold.0))
        .collect();
    assert_eq!(folds, HashSet::from([0, 1, 2]));
    let mut r2 = p.mesh.clone();
    assert_eq!(r2.new_fold_id().0, 3);
}

#[test]
fn exported_document_follows_the_spec() {
    let m = creased_rectangle();
    let doc = write_fold(&m, &ExportOptions::default()).unwrap();
    assert_eq!(doc["file_spec"], json!(1.1));
    assert_eq!(doc["file_creator"], json!("shellfold"));
    assert_eq!(doc["frame_classes"], json!(["creasePattern"]));
    let ne = m.n_edges();
    for key in [
        "edges_vertices",
        "edges_assignment",
        "edges_foldAngle",
        "shellfold:edges_fold",
        "shellfold:edges_kind",
    ] {
        assert_eq!(doc[key].as_array().unwrap().len(), ne, "{key}");
    }
    assert_eq!(doc["vertices_coords"][0].as_array().unwrap().len(), 2);
    assert!(doc["edges_foldAngle"]
        .as_array()
        .unwrap()
        .iter()
        .all(Value::is_number));
    assert_eq!(doc["faces_vertices"].as_array().unwrap().len(), m.n_faces());
    let asg: HashSet<&str> = doc["edges_assignment"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a.as_str().unwrap())
        .collect();
    assert_eq!(asg, HashSet::from(["B", "M", "V", "F"]));
    for (e, kind) in m
        .edges()
        .zip(doc["shellfold:edges_kind"].as_array().unwrap())
    {
        let want = match m.edge_kind(e) {
            EdgeKind::Plain => "plain",
            EdgeKind::Boundary => "boundary",
            EdgeKind::Crease(_) => "crease",
        };
        assert_eq!(kind, want);
    }
    // Faces counter-clockwise in the written coordinates.
    let c = doc["vertices_coords"].as_array().unwrap();
    let pt = |v: &Value| {
        let p = &c[v.as_u64().unwrap() as usize];
        [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()]
    };
    for f in doc["faces_vertices"].as_array().unwrap() {
        let f = f.as_array().unwrap();
        assert!(polygon_area(&[pt(&f[0]), pt(&f[1]), pt(&f[2])]) > 0.0);
    }
    assert!(doc.get("file_frames").is_none());
}

#[test]
fn join_export_without_our_keys_still_round_trips_kinds() {
    let m = creased_rectangle();
    let mut doc = write_fold(
        &m,
        &ExportOptions {
            triangulation_as_join: true,
            ..ExportOptions::default()
        },
    )
    .unwrap();
    let o = doc.as_object_mut().unwrap();
    o.remove("shellfold:edges_fold");
    o.remove("shellfold:edges_kind");
    let p = read(&doc).unwrap();
    let want = kinds_by_pair(&m);
    for (pair, k) in kinds_by_pair(&p.mesh) {
        match (want[&pair], k) {
            (EdgeKind::Crease(a), EdgeKind::Crease(b)) => {
                assert_eq!((a.assignment, a.angle_deg), (b.assignment, b.angle_deg));
            }
            (a, b) => assert_eq!(a, b),
        }
    }
    // With "F" for the triangulation and no shellfold keys, a reader sees flat creases.
    let mut doc = write_fold(&m, &ExportOptions::default()).unwrap();
    doc.as_object_mut().unwrap().remove("shellfold:edges_kind");
    doc.as_object_mut().unwrap().remove("shellfold:edges_fold");
    let p = read(&doc).unwrap();
    let plain = want.values().filter(|k| **k == EdgeKind::Plain).count();
    assert_eq!(count_kinds(&p.mesh)["F"], plain);
}

#[test]
fn folded_frame_is_written_and_ignored_on_import() {
    let m = creased_rectangle();
    let pos: Vec<[f64; 3]> = m.uvs().iter().map(|p| [p[0], p[1], 0.01 * p[0]]).collect();
    let ang: Vec<f64> = m.edges().map(|e| e.0 as f64 * 0.5).collect();
    let doc = write_fold(
        &m,
        &ExportOptions {
            folded_positions: Some(pos.clone()),
            folded_angles_deg: Some(ang.clone()),
            ..ExportOptions::default()
        },
    )
    .unwrap();
    let fr = &doc["file_frames"][0];
    assert_eq!(fr["frame_classes"], json!(["foldedForm"]));
    assert_eq!(fr["frame_parent"], json!(0));
    assert_eq!(fr["frame_inherit"], json!(true));
    assert_eq!(fr["vertices_coords"][5], json!(pos[5]));
    assert_eq!(fr["edges_foldAngle"].as_array().unwrap().len(), m.n_edges());
    assert_eq!(fr["edges_foldAngle"][7], json!(3.5));
    let p = read(&doc).unwrap();
    assert_eq!(tri_set(&p.mesh), tri_set(&m));
    assert!(
        p.extra.contains_key("file_frames"),
        "kept as an unknown key"
    );
    // Export options from a pattern drop per-element keys.
    let mut doc = doc;
    doc["my:note"] = json!("hello");
    doc["edges_custom"] = json!([1]);
    let p = read(&doc).unwrap();
    let o = p.export_options();
    assert_eq!(o.extra.get("my:note"), Some(&json!("hello")));
    assert!(!o.extra.contains_key("edges_custom"));
    assert!(!o.extra.contains_key("file_frames"));
    let again = write_fold(&p.mesh, &o).unwrap();
    assert_eq!(again["my:note"], json!("hello"));
}
