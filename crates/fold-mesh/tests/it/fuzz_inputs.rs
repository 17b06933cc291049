//! The fuzz target's body, `fold_mesh::fuzz::insert_sequence`, on stable: seeded random byte
//! strings, and the committed corpus in `corpus/insert_segment/` beside this file.
//!
//! The corpus (one input per file; `cargo fuzz run insert_segment` can start from it):
//! - `crossing-folds`: both diagonals and both midlines of a fine sheet, all through the
//!   centre, then two off-centre folds across them;
//! - `along-outline-and-crease`: a fold along the bottom edge (refused), the vertical midline,
//!   the same midline again, then its lower half (along existing creases);
//! - `zero-length`: a fold from a point to itself, one shorter than the snap distance, and a
//!   real fold after them;
//! - `off-sheet`: folds with one end, then both, beyond the far sides, between valid ones;
//! - `corner-cuts`: folds from corner to corner and outline to outline that cut tiny corners
//!   off or end at a corner;
//! - `near-parallel`: folds one code apart (a few micrometres), parallel and crossing;
//! - `coarse-sheet`: the coarsest sheet (one cell across) of the smallest side, folded often;
//! - `many-folds`: twelve pseudo-random folds on a fine sheet, and trailing bytes that are
//!   ignored.

use std::path::{Path, PathBuf};

use fold_mesh::fuzz::{insert_sequence, Outcome, FOLD_BYTES, MAX_FOLDS};
use proptest::prelude::*;
use proptest::test_runner::{RngAlgorithm, TestRng, TestRunner};

const CORPUS: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/it/corpus/insert_segment"
);

/// Random inputs up to a sheet, the most folds and a partial tail.
const MAX_LEN: usize = 4 + FOLD_BYTES * MAX_FOLDS + FOLD_BYTES / 2;

#[test]
fn random_byte_strings_keep_the_invariants() {
    let config = ProptestConfig {
        cases: 256,
        failure_persistence: None,
        ..ProptestConfig::default()
    };
    let rng = TestRng::deterministic_rng(RngAlgorithm::ChaCha);
    let mut runner = TestRunner::new_with_rng(config, rng);
    let inputs = proptest::collection::vec(any::<u8>(), 0..=MAX_LEN);
    let result = runner.run(&inputs, |data| {
        insert_sequence(&data).map_err(TestCaseError::fail)?;
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
}

/// The named corpus inputs and what each does: folds inserted, folds refused.
const NAMED: &[(&str, usize, usize)] = &[
    ("along-outline-and-crease", 4, 2),
    ("coarse-sheet", 7, 0),
    ("corner-cuts", 5, 2),
    ("crossing-folds", 6, 0),
    ("many-folds", 12, 0),
    ("near-parallel", 6, 0),
    ("off-sheet", 2, 3),
    ("zero-length", 1, 3),
];

fn replay(path: &Path) -> Result<Outcome, String> {
    let data = std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    insert_sequence(&data).map_err(|why| format!("{}: {why}", path.display()))
}

#[test]
fn corpus_replays_clean() {
    let dir = Path::new(CORPUS);
    let entries = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("cannot read the corpus {}: {e}", dir.display()));
    let mut files: Vec<PathBuf> = entries.map(|e| e.unwrap().path()).collect();
    files.sort();
    assert!(
        files.len() >= NAMED.len(),
        "only {} corpus files in {CORPUS}",
        files.len()
    );
    let failures: Vec<String> = files.iter().filter_map(|f| replay(f).err()).collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn named_corpus_inputs_do_what_they_say() {
    for &(name, inserted, rejected) in NAMED {
        let got = replay(&Path::new(CORPUS).join(name)).unwrap();
        assert_eq!(got, Outcome { inserted, rejected }, "corpus input {name}");
    }
}
