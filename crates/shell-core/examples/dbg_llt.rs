use shell_core::assembly::*;
fn main() {
    // Build a Pattern by hand is private; emulate with faer directly.
    use faer::dyn_stack::{MemBuffer, MemStack};
    use faer::sparse::linalg::cholesky::*;
    use faer::sparse::*;
    use faer::*;
    let n = 4usize;
    // lower triangle of tridiagonal [4 -1; -1 4 -1; ...]
    let col_ptr = vec![0usize, 2, 4, 6, 7];
    let row_idx = vec![0usize, 1, 1, 2, 2, 3, 3];
    let vals = vec![4.0, -1.0, 4.0, -1.0, 4.0, -1.0, 4.0];
    let sym = SymbolicSparseColMatRef::new_checked(n, n, &col_ptr, None, &row_idx);
    let s = factorize_symbolic_cholesky(sym, Side::Lower, SymmetricOrdering::Amd, Default::default()).unwrap();
    let scratch = s.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default()).or(s.solve_in_place_scratch::<f64>(1, Par::Seq));
    let mut mem = MemBuffer::new(scratch);
    let mut l = vec![0.0; s.len_val()];
    let mat = SparseColMatRef::new(sym, &vals[..]);
    s.factorize_numeric_llt::<f64>(&mut l, mat, Side::Lower, Default::default(), Par::Seq, MemStack::new(&mut mem), Default::default()).unwrap();
    let mut b = vec![1.0, 2.0, 3.0, 4.0];
    LltRef::<usize, f64>::new(&s, &l).solve_in_place_with_conj(Conj::No, MatMut::from_column_major_slice_mut(&mut b, n, 1), Par::Seq, MemStack::new(&mut mem));
    println!("x = {b:?}");
    let _ = sym_matvec;
}
