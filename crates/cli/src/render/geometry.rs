//! Vertex data for the GPU: paper triangles with per-corner normals and contact
//! darkening, and lines as quads that the vertex shader widens to a width in pixels.

use bytemuck::{Pod, Zeroable};

/// A paper corner.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub(crate) struct MeshVertex {
    pub pos: [f32; 3],
    pub normal: [f32; 3],
    /// Brightness kept by contact darkening: 1 away from other layers.
    pub occlusion: f32,
}

/// One of a line segment's six quad corners: both ends, which corner this is, colour and
/// width. The shader projects both ends and offsets the corner in screen space.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub(crate) struct LineVertex {
    pub a: [f32; 3],
    pub b: [f32; 3],
    /// x: 0 at `a`, 1 at `b`; y: −1 or +1, the side.
    pub corner: [f32; 2],
    pub color: [f32; 4],
    /// x: width in pixels; y: cap, how far past each end the quad reaches in half-widths
    /// (1: square caps that close corners; 0: butt ends for exact dash lengths).
    pub width_cap: [f32; 2],
}

/// The uniform block of `shader.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub(crate) struct Uniforms {
    pub view: [[f32; 4]; 4],
    pub proj: [[f32; 4]; 4],
    /// Model coordinates to the key light's shadow-map clip space.
    pub light_view_proj: [[f32; 4]; 4],
    pub front: [f32; 4],
    pub back: [f32; 4],
    /// xyz: unit direction towards the key light in view space; w: its strength.
    pub light: [f32; 4],
    /// The fill light, likewise.
    pub fill: [f32; 4],
    /// x: ambient; y: line offset towards the eye (world units); z: 1 for perspective.
    pub params: [f32; 4],
    /// xy: image size in pixels.
    pub viewport: [f32; 4],
    /// x: 1 to shadow the key light; y: lookup offset along the normal (model units);
    /// z: depth bias (light clip depth); w: one shadow-map texel in texture coordinates.
    pub shadow: [f32; 4],
}

/// Appends the quad of segment `a`–`b` (two triangles).
pub(crate) fn push_segment(
    out: &mut Vec<LineVertex>,
    a: [f32; 3],
    b: [f32; 3],
    color: [f32; 4],
    width: f32,
    cap: f32,
) {
    const CORNERS: [[f32; 2]; 6] = [
        [0.0, -1.0],
        [1.0, -1.0],
        [1.0, 1.0],
        [0.0, -1.0],
        [1.0, 1.0],
        [0.0, 1.0],
    ];
    out.extend(CORNERS.iter().map(|&corner| LineVertex {
        a,
        b,
        corner,
        color,
        width_cap: [width, cap],
    }));
}

/// An sRGB byte colour as the unorm floats the shaders take.
pub(crate) fn rgba(c: [u8; 3], alpha: f32) -> [f32; 4] {
    [
        f32::from(c[0]) / 255.0,
        f32::from(c[1]) / 255.0,
        f32::from(c[2]) / 255.0,
        alpha,
    ]
}

/// The pieces (as parameter ranges `t0..t1` along a segment of `length`) of a line drawn
/// with `pattern`: alternating on/off lengths starting with "on". The pattern is stretched
/// a little so that the segment begins and ends with a whole first piece.
pub(crate) fn dash_pieces(length: f64, pattern: &[f64]) -> Vec<(f64, f64)> {
    let period: f64 = pattern.iter().sum();
    let first = pattern.first().copied().unwrap_or(0.0);
    if !length.is_finite() || !period.is_finite() || period <= 0.0 || length <= first * 1.5 {
        return vec![(0.0, 1.0)];
    }
    let n = ((length - first) / period).round().max(1.0);
    let k = length / (n * period + first);
    let mut pieces = Vec::new();
    let mut s = 0.0;
    // `n` whole periods and the closing first piece; whole numbers, so no drift.
    for _ in 0..n as usize {
        for (i, &len) in pattern.iter().enumerate() {
            if i % 2 == 0 {
                pieces.push((s / length, (s + len * k) / length));
            }
            s += len * k;
        }
    }
    pieces.push((s / length, 1.0));
    pieces
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dashes_start_and_end_with_a_dash() {
        let p = dash_pieces(100.0, &[10.0, 5.0]);
        assert_eq!(p.first().map(|p| p.0), Some(0.0));
        assert_eq!(p.last().map(|p| p.1), Some(1.0));
        assert!(p.len() >= 6);
        for w in p.windows(2) {
            assert!(w[0].1 < w[1].0);
        }
        // Too short for a pattern: one solid piece.
        assert_eq!(dash_pieces(3.0, &[10.0, 5.0]), vec![(0.0, 1.0)]);
    }
}
