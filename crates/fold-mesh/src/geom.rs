//! Small 2D helpers in material coordinates.

/// A point or vector in material coordinates (metres on the flat sheet).
pub type P2 = [f64; 2];

#[inline]
pub(crate) fn sub(a: P2, b: P2) -> P2 {
    [a[0] - b[0], a[1] - b[1]]
}

#[inline]
pub(crate) fn cross(a: P2, b: P2) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

#[inline]
pub(crate) fn dot(a: P2, b: P2) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

#[inline]
pub(crate) fn norm(a: P2) -> f64 {
    dot(a, a).sqrt()
}

#[inline]
pub(crate) fn dist(a: P2, b: P2) -> f64 {
    norm(sub(a, b))
}

#[inline]
pub(crate) fn lerp(a: P2, b: P2, t: f64) -> P2 {
    [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t]
}

/// Twice the signed area of triangle (a, b, c): positive when counter-clockwise.
#[inline]
pub fn orient(a: P2, b: P2, c: P2) -> f64 {
    cross(sub(b, a), sub(c, a))
}

/// Signed area of a closed polygon (shoelace), positive when counter-clockwise.
pub fn polygon_area(pts: &[P2]) -> f64 {
    let n = pts.len();
    (0..n).map(|i| cross(pts[i], pts[(i + 1) % n])).sum::<f64>() * 0.5
}

/// Distance from `p` to the segment `a`–`b`, and the parameter of the closest point.
pub fn point_segment(p: P2, a: P2, b: P2) -> (f64, f64) {
    let ab = sub(b, a);
    let l2 = dot(ab, ab);
    let t = if l2 > 0.0 {
        (dot(sub(p, a), ab) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (dist(p, lerp(a, b, t)), t)
}

/// The interior angle at `b` of the corner a–b–c, in radians.
pub(crate) fn angle_at(a: P2, b: P2, c: P2) -> f64 {
    let u = sub(a, b);
    let v = sub(c, b);
    cross(u, v).abs().atan2(dot(u, v))
}
