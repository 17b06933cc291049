//! The key light's shadow frame: an orthographic view along the light, fitted to the
//! model's bounding sphere, and the biases that keep lit paper from shadowing itself.
//!
//! The light is directional, so its projection is parallel. The sphere the camera frames
//! (radius `r` around the origin, the model already centred there) is what the shadow map
//! covers: `2r` across, depth `0` at the sphere's side facing the light and `1` at the far
//! side. Tighter would need the model's shape seen from the light; the sphere is exact for
//! a sheet seen edge-on and never clips. The camera frames the same sphere, so a map with
//! as many texels a side as the image has pixels (see [`shadow_map_size`]) gives about one
//! texel per pixel whatever the image's size.
//!
//! Paper is thin: layers of a folded sheet lie a small fraction of a texel apart. The
//! biases are therefore as small as acne allows, in texels (so they scale with the model):
//! a lookup moves [`NORMAL_OFFSET_TEXELS`] along the normal of the side it shades (off a
//! slope's own depth steps) and compares [`DEPTH_BIAS_TEXELS`] nearer to the light. A layer
//! closer than that to the one above it is not shadowed by it; the contact darkening
//! (`occlusion`) shades it instead.

use super::camera::{look_at, orthographic};
use super::math::{m4_mul, normalize, scale, M4, V3};

/// Fewest texels a side of a shadow map, so small images still get soft-edged shadows.
const MIN_MAP_SIZE: u32 = 256;

/// Most texels a side of a shadow map (WebGPU guarantees 8192).
const MAX_MAP_SIZE: u32 = 2048;

/// Texels a side of the shadow map of a `width`×`height` frame: the longer side rounded
/// up to a power of two, within 256 to 2048.
pub(crate) fn shadow_map_size(width: u32, height: u32) -> u32 {
    width
        .max(height)
        .next_power_of_two()
        .clamp(MIN_MAP_SIZE, MAX_MAP_SIZE)
}

/// How far a shadow lookup moves along the shaded side's normal, in texels.
const NORMAL_OFFSET_TEXELS: f64 = 1.5;

/// How much nearer the light a lookup compares than the depth it lies at, in texels'
/// worth of distance along the light.
const DEPTH_BIAS_TEXELS: f64 = 1.0;

/// The light's view of a frame, in the frame's (centred) model coordinates.
#[derive(Debug, Clone)]
pub(crate) struct ShadowFrame {
    /// Model coordinates to the light's clip space (depth 0 to 1 over the sphere).
    pub view_proj: M4,
    /// Lookup offset along the normal, in model units.
    pub normal_offset: f64,
    /// Depth bias in the light's clip depth.
    pub depth_bias: f64,
    /// One texel in texture coordinates.
    pub texel: f64,
    /// Texels a side of the map.
    pub size: u32,
}

/// The shadow frame of a light shining from direction `toward_light` (model coordinates,
/// any length but zero) onto a sphere of `radius` around the origin, for a map of `size`
/// texels a side.
pub(crate) fn shadow_frame(toward_light: V3, radius: f64, size: u32) -> Option<ShadowFrame> {
    let dir = normalize(toward_light)?;
    let dist = 2.0 * radius;
    // Any up: the map is square and the light has no roll of its own.
    let view = look_at(scale(dir, dist), [0.0, 0.0, 1.0]).ok()?;
    let (near, far) = (dist - 1.01 * radius, dist + 1.01 * radius);
    let proj = orthographic(radius, radius, near, far);
    let texel_len = 2.0 * radius / f64::from(size);
    Some(ShadowFrame {
        view_proj: m4_mul(&proj, &view),
        normal_offset: NORMAL_OFFSET_TEXELS * texel_len,
        depth_bias: DEPTH_BIAS_TEXELS * texel_len / (far - near),
        texel: 1.0 / f64::from(size),
        size,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn apply(m: &M4, p: V3) -> [f64; 4] {
        let mut out = [0.0; 4];
        for (k, col) in m.iter().enumerate() {
            let x = if k < 3 { p[k] } else { 1.0 };
            for r in 0..4 {
                out[r] += col[r] * x;
            }
        }
        out
    }

    #[test]
    fn the_sphere_fills_the_map_and_depth_grows_away_from_the_light() {
        let dir = [0.3, -0.5, 0.8];
        let f = shadow_frame(dir, 2.0, 1024).expect("a frame");
        let d = normalize(dir).expect("unit");
        let near = apply(&f.view_proj, scale(d, 2.0));
        let far = apply(&f.view_proj, scale(d, -2.0));
        assert!(near[2] > 0.0 && near[2] < 0.01, "{near:?}");
        assert!(far[2] < 1.0 && far[2] > 0.99, "{far:?}");
        // A point on the sphere's rim, seen from the light, lands on the map's edge.
        let side = normalize([0.8, 0.0, -0.3]).expect("unit");
        let rim = apply(&f.view_proj, scale(side, 2.0));
        let r = rim[0].hypot(rim[1]);
        assert!((r - 1.0).abs() < 1e-9, "{rim:?}");
        assert!(shadow_frame([0.0; 3], 1.0, 1024).is_none());
    }

    #[test]
    fn the_map_follows_the_image_within_bounds() {
        assert_eq!(shadow_map_size(1024, 1024), 1024);
        assert_eq!(shadow_map_size(200, 120), 256);
        assert_eq!(shadow_map_size(1, 1), 256);
        assert_eq!(shadow_map_size(1500, 400), 2048);
        assert_eq!(shadow_map_size(8000, 8000), 2048);
    }
}
