//! numpy arrays in and out. Out: fresh copies (C-contiguous). In: anything `numpy.asarray`
//! accepts, checked for shape (`ValueError`) and dtype (`TypeError`: float64 for
//! coordinates, any integer type for indices) before the values are copied.

use numpy::{
    PyArray1, PyArray2, PyArrayDescrMethods, PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

/// `numpy.asarray(obj)` as an untyped array; a `TypeError` naming `what` if numpy cannot.
fn as_array<'py>(obj: &Bound<'py, PyAny>, what: &str) -> PyResult<Bound<'py, PyUntypedArray>> {
    let py = obj.py();
    let arr = py
        .import("numpy")?
        .call_method1("asarray", (obj,))
        .map_err(|e| PyTypeError::new_err(format!("{what}: not convertible to an array: {e}")))?;
    arr.cast_into::<PyUntypedArray>()
        .map_err(|_| PyTypeError::new_err(format!("{what}: numpy.asarray did not give an array")))
}

/// Checks `arr` has shape `(rows, cols)` (`rows` None: any).
fn check_shape(
    arr: &Bound<'_, PyUntypedArray>,
    what: &str,
    rows: Option<usize>,
    cols: usize,
) -> PyResult<()> {
    let shape = arr.shape();
    let want_rows = rows.map_or_else(|| "N".to_string(), |r| r.to_string());
    if shape.len() != 2 || shape[1] != cols || rows.is_some_and(|r| r != shape[0]) {
        let got = shape
            .iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join(", ");
        let got = if shape.len() == 1 {
            format!("({got},)")
        } else {
            format!("({got})")
        };
        return Err(PyValueError::new_err(format!(
            "{what} must have shape ({want_rows}, {cols}), got {got}"
        )));
    }
    Ok(())
}

fn dtype_name(arr: &Bound<'_, PyUntypedArray>) -> String {
    arr.dtype()
        .str()
        .map_or_else(|_| "?".into(), |s| s.to_string())
}

/// A float64 array of shape `(rows, C)` as rows, every value finite.
pub(crate) fn float_rows<const C: usize>(
    obj: &Bound<'_, PyAny>,
    what: &str,
    rows: Option<usize>,
) -> PyResult<Vec<[f64; C]>> {
    let arr = as_array(obj, what)?;
    if !arr.dtype().is_equiv_to(&numpy::dtype::<f64>(obj.py())) {
        return Err(PyTypeError::new_err(format!(
            "{what} must be a float64 array, got dtype {} (convert with numpy.asarray(..., dtype=numpy.float64))",
            dtype_name(&arr)
        )));
    }
    check_shape(&arr, what, rows, C)?;
    convert_rows(arr.as_any(), what, "float64", "is not finite", |v: f64| {
        v.is_finite().then_some(v)
    })
}

/// An integer array of shape `(N, C)` as rows of u32 (any integer dtype; values must lie in
/// `0 ..= u32::MAX`).
pub(crate) fn index_rows<const C: usize>(
    obj: &Bound<'_, PyAny>,
    what: &str,
) -> PyResult<Vec<[u32; C]>> {
    let arr = as_array(obj, what)?;
    let kind = arr.dtype().kind();
    if kind != b'i' && kind != b'u' {
        return Err(PyTypeError::new_err(format!(
            "{what} must be an integer array, got dtype {}",
            dtype_name(&arr)
        )));
    }
    check_shape(&arr, what, None, C)?;
    // Read signed types as int64 and unsigned ones as uint64, so no value wraps.
    if kind == b'u' {
        read_indices::<u64, C>(&arr, what, "uint64")
    } else {
        read_indices::<i64, C>(&arr, what, "int64")
    }
}

fn read_indices<T, const C: usize>(
    arr: &Bound<'_, PyUntypedArray>,
    what: &str,
    dtype: &str,
) -> PyResult<Vec<[u32; C]>>
where
    T: numpy::Element + Copy + std::fmt::Display,
    u32: TryFrom<T>,
{
    let typed = arr.call_method1("astype", (dtype,))?;
    convert_rows(
        &typed,
        what,
        dtype,
        "is not a valid vertex index",
        |v: T| u32::try_from(v).ok(),
    )
}

/// Reads the `(N, C)` array `typed` of element type `T` (named `dtype`) row by row, each
/// value through `convert`; a value it rejects is a `ValueError` "`what`[i, k] = v `why`".
fn convert_rows<T, U, const C: usize>(
    typed: &Bound<'_, PyAny>,
    what: &str,
    dtype: &str,
    why: &str,
    convert: impl Fn(T) -> Option<U>,
) -> PyResult<Vec<[U; C]>>
where
    T: numpy::Element + Copy + std::fmt::Display,
    U: Copy + Default,
{
    let typed = typed
        .cast::<PyArray2<T>>()
        .map_err(|_| PyTypeError::new_err(format!("{what}: cannot read as {dtype}")))?;
    let ro = typed.try_readonly()?;
    let view = ro.as_array();
    let mut out = Vec::with_capacity(view.nrows());
    for (i, row) in view.rows().into_iter().enumerate() {
        let mut r = [U::default(); C];
        for (k, &v) in row.iter().enumerate() {
            r[k] = convert(v)
                .ok_or_else(|| PyValueError::new_err(format!("{what}[{i}, {k}] = {v} {why}")))?;
        }
        out.push(r);
    }
    Ok(out)
}

/// Rows as a fresh `(len, C)` array.
pub(crate) fn rows_to_array<'py, T: numpy::Element + Copy, const C: usize>(
    py: Python<'py>,
    rows: impl ExactSizeIterator<Item = [T; C]>,
) -> PyResult<Bound<'py, PyArray2<T>>> {
    let n = rows.len();
    let flat: Vec<T> = rows.flatten().collect();
    PyArray1::from_vec(py, flat).reshape([n, C])
}
