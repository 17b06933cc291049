//! Random sequences of fold lines on random square sheets: every insertion either succeeds and
//! leaves a valid mesh, or fails with an input error and changes nothing. The decoding and the
//! checks are `fold_mesh::fuzz::insert_sequence`, which the test suite also runs.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Err(violation) = fold_mesh::fuzz::insert_sequence(data) {
        panic!("{violation}");
    }
});
