//! The few vector and matrix operations the renderer needs, in f64 (converted to f32 only
//! when handed to the GPU).

pub(crate) type V3 = [f64; 3];

pub(crate) fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub(crate) fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

pub(crate) fn scale(a: V3, s: f64) -> V3 {
    [a[0] * s, a[1] * s, a[2] * s]
}

pub(crate) fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub(crate) fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub(crate) fn norm(a: V3) -> f64 {
    dot(a, a).sqrt()
}

/// `a / |a|`, or `None` for a (nearly) zero or non-finite vector.
pub(crate) fn normalize(a: V3) -> Option<V3> {
    let n = norm(a);
    (n.is_finite() && n > 1e-300).then(|| scale(a, 1.0 / n))
}

pub(crate) fn is_finite(a: V3) -> bool {
    a.iter().all(|c| c.is_finite())
}

pub(crate) fn to_f32(a: V3) -> [f32; 3] {
    a.map(|c| c as f32)
}

/// A 4×4 matrix stored as columns (WGSL's `mat4x4<f32>` layout once converted).
pub(crate) type M4 = [[f64; 4]; 4];

pub(crate) fn m4_to_f32(m: &M4) -> [[f32; 4]; 4] {
    m.map(|c| c.map(|x| x as f32))
}

/// The product `a b` (apply `b`, then `a`).
pub(crate) fn m4_mul(a: &M4, b: &M4) -> M4 {
    b.map(|col| {
        let mut out = [0.0; 4];
        for (k, ak) in a.iter().enumerate() {
            for r in 0..4 {
                out[r] += ak[r] * col[k];
            }
        }
        out
    })
}

/// The direction `v` given in the space of `m` (a rotation plus translation) back in the
/// space `m` maps from: the transposed rotation applied to `v`.
pub(crate) fn unrotate(m: &M4, v: V3) -> V3 {
    [0, 1, 2].map(|i| dot([m[i][0], m[i][1], m[i][2]], v))
}
