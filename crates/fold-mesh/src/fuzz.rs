//! Fuzzing entry points: a byte string decoded into a sheet and a sequence of fold lines,
//! inserted one by one with the invariants checked after each. The cargo-fuzz target
//! (`fuzz/fuzz_targets/insert_segment.rs`) and the test suite run this same code.

use crate::{Crease, EdgeKind, FoldId, InsertOptions, Insertion, Mesh, MeshError, Resolution};
use crate::{VertexId, P2};

/// The most folds decoded from one input; further bytes are ignored.
pub const MAX_FOLDS: usize = 12;

/// Bytes per fold: p.x, p.y, q.x, q.y, each a little-endian `u16`.
pub const FOLD_BYTES: usize = 8;

/// The coordinate code of the sheet's far side: a code `v` stands for `w · v / ON_SHEET_MAX`,
/// so codes up to this one lie on the sheet and larger ones beyond it.
pub const ON_SHEET_MAX: u16 = 60_000;

/// What one input did: folds cut into the sheet and folds refused as bad input.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub struct Outcome {
    /// Insertions that succeeded.
    pub inserted: usize,
    /// Insertions refused with an input error (zero length, off the sheet, along or off the
    /// outline), which left the mesh unchanged.
    pub rejected: usize,
}

/// Decodes `data` into a square sheet and up to [`MAX_FOLDS`] fold lines, inserts them in
/// order with [`Mesh::insert_segment`] and default options, and checks every insertion.
///
/// # Input
/// - bytes 0–1: the side `w = 0.05 + a`, bytes 2–3: `cells = 1 + 15 b`, where `a` and `b`
///   are little-endian `u16`s divided by 65535; the sheet is
///   `Mesh::rectangle(w, w, Resolution::EdgeLength(w / cells))`;
/// - then one fold per [`FOLD_BYTES`] bytes, `p.x, p.y, q.x, q.y`, each code `v` standing
///   for `w · v / ON_SHEET_MAX` (0 and [`ON_SHEET_MAX`] are the outline, larger codes lie
///   off the sheet). Fold `i` gets `FoldId(i)` and 90°. A shorter tail is ignored; an input
///   under 4 bytes decodes to no sheet.
///
/// # Invariants
/// A successful insertion leaves a mesh that validates with the sheet's area unchanged, and
/// a crease chain of `FoldId(i)` edges joining its listed vertices in order. An insertion
/// refused with [`MeshError::ZeroLength`], [`MeshError::BadSegment`] or
/// [`MeshError::OutsideSheet`] leaves every vertex, face and edge kind as it was. Any other
/// error breaks the contract.
///
/// # Errors
/// A message naming the fold, its end points and the invariant it broke.
pub fn insert_sequence(data: &[u8]) -> Result<Outcome, String> {
    let mut outcome = Outcome::default();
    let Some(mut mesh) = decode_sheet(data) else {
        return Ok(outcome);
    };
    let w = side(data);
    let area = mesh.sheet_area();
    for (i, chunk) in data[4..]
        .chunks_exact(FOLD_BYTES)
        .take(MAX_FOLDS)
        .enumerate()
    {
        let (p, q) = decode_fold(chunk, w);
        let fold = FoldId(i as u32);
        let place = format!("fold {i} from {p:?} to {q:?}");
        let before = Snapshot::of(&mesh);
        match mesh.insert_segment(p, q, Crease::new(fold, 90.0), &InsertOptions::default()) {
            Ok(ins) => {
                check_insertion(&mesh, &ins, fold, area)
                    .map_err(|why| format!("{place}: {why}"))?;
                outcome.inserted += 1;
            }
            Err(
                MeshError::ZeroLength { .. }
                | MeshError::BadSegment { .. }
                | MeshError::OutsideSheet { .. },
            ) => {
                if Snapshot::of(&mesh) != before {
                    return Err(format!("{place}: refused, but the mesh changed"));
                }
                outcome.rejected += 1;
            }
            Err(e) => return Err(format!("{place}: unexpected error: {e}")),
        }
    }
    Ok(outcome)
}

/// The sheet of an input's first 4 bytes, `None` when there are fewer or the rectangle is
/// refused.
fn decode_sheet(data: &[u8]) -> Option<Mesh> {
    if data.len() < 4 {
        return None;
    }
    let w = side(data);
    let cells = 1.0 + 15.0 * unit(code(&data[2..4]));
    Mesh::rectangle(w, w, Resolution::EdgeLength(w / cells)).ok()
}

/// The sheet's side, from bytes 0–1.
fn side(data: &[u8]) -> f64 {
    0.05 + unit(code(&data[0..2]))
}

/// The end points of one fold's [`FOLD_BYTES`] bytes on a sheet of side `w`.
fn decode_fold(chunk: &[u8], w: f64) -> (P2, P2) {
    let x = |k: usize| w * (code(&chunk[2 * k..2 * k + 2]) as f64 / ON_SHEET_MAX as f64);
    ([x(0), x(1)], [x(2), x(3)])
}

fn code(b: &[u8]) -> u16 {
    u16::from_le_bytes([b[0], b[1]])
}

fn unit(v: u16) -> f64 {
    v as f64 / u16::MAX as f64
}

/// The invariants of a successful insertion of `fold` into a sheet of area `area`.
fn check_insertion(mesh: &Mesh, ins: &Insertion, fold: FoldId, area: f64) -> Result<(), String> {
    mesh.validate()
        .map_err(|e| format!("invalid mesh after insertion: {e}"))?;
    if (mesh.sheet_area() - area).abs() > 1e-9 * area {
        return Err(format!(
            "sheet area changed from {area} to {}",
            mesh.sheet_area()
        ));
    }
    if ins.chain.is_empty() || ins.vertices.len() != ins.chain.len() + 1 {
        return Err(format!(
            "{} chain edges for {} chain vertices",
            ins.chain.len(),
            ins.vertices.len()
        ));
    }
    for (k, &e) in ins.chain.iter().enumerate() {
        let [a, b] = mesh.edge_vertices(e);
        let (u, v) = (ins.vertices[k], ins.vertices[k + 1]);
        if !((a, b) == (u, v) || (a, b) == (v, u)) {
            return Err(format!("chain edge {e} does not join {u} and {v}"));
        }
        match mesh.edge_kind(e) {
            EdgeKind::Crease(c) if c.fold == fold => {}
            kind => {
                return Err(format!(
                    "chain edge {e} is {kind:?}, not a crease of {fold:?}"
                ))
            }
        }
    }
    Ok(())
}

/// Everything a refused insertion must leave as it was.
#[derive(PartialEq)]
struct Snapshot {
    uvs: Vec<[u64; 2]>,
    faces: Vec<[VertexId; 3]>,
    edges: Vec<([VertexId; 2], EdgeKind)>,
}

impl Snapshot {
    fn of(mesh: &Mesh) -> Snapshot {
        Snapshot {
            uvs: mesh
                .uvs()
                .iter()
                .map(|p| [p[0].to_bits(), p[1].to_bits()])
                .collect(),
            faces: mesh.faces().map(|f| mesh.face_vertices(f)).collect(),
            edges: mesh
                .edges()
                .map(|e| (mesh.edge_vertices(e), mesh.edge_kind(e)))
                .collect(),
        }
    }
}
