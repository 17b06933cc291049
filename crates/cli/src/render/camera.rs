//! The camera: a viewing direction and projection, auto-framed on the model.

use super::error::RenderError;
use super::math::{add, cross, dot, is_finite, normalize, scale, sub, M4, V3};

/// How the model is projected onto the image.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Projection {
    /// Perspective with the given vertical field of view in degrees (strictly between 1 and
    /// 170).
    Perspective {
        /// Vertical field of view in degrees.
        fov_y_deg: f64,
    },
    /// Orthographic (parallel) projection.
    Orthographic,
}

/// A sphere to frame instead of the model's bounding sphere (see [`Camera::framing`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Framing {
    /// Centre, in model coordinates: it is at the image's centre.
    pub center: [f64; 3],
    /// Radius (positive): the sphere fits the image with the camera's margin.
    pub radius: f64,
}

/// Where the model is seen from. The distance and zoom are not set: every frame is framed
/// on the model so that its bounding sphere fits the image with a margin, or on a fixed
/// [`Framing`].
#[derive(Debug, Clone, PartialEq)]
pub struct Camera {
    /// Direction from the model towards the eye (any length but zero).
    pub direction: [f64; 3],
    /// Which way is up in the image. When it is parallel to `direction` (or zero), the axis
    /// least aligned with `direction` is used, +y before +x: looking straight down z then
    /// shows +y up.
    pub up: [f64; 3],
    /// Perspective or orthographic.
    pub projection: Projection,
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Free space around the bounding sphere, as a fraction of the half image (0 to 0.9).
    pub margin: f64,
    /// A fixed sphere to frame, or `None` to frame the model's bounding sphere in every
    /// image. A window keeps its view steady this way while the model moves: zooming
    /// shrinks the sphere, panning moves its centre. The whole model stays within the depth
    /// range either way.
    pub framing: Option<Framing>,
}

impl Default for Camera {
    /// A three-quarter view from above, +z up, 30° perspective, 1024×1024.
    fn default() -> Camera {
        Camera {
            direction: [1.0, -1.2, 1.1],
            up: [0.0, 0.0, 1.0],
            projection: Projection::Perspective { fov_y_deg: 30.0 },
            width: 1024,
            height: 1024,
            margin: 0.05,
            framing: None,
        }
    }
}

/// A framed view: matrices for model coordinates already moved so the framing centre is at
/// the origin.
#[derive(Debug, Clone)]
pub(crate) struct Frame {
    pub view: M4,
    pub proj: M4,
    pub perspective: bool,
    /// World length of one pixel at the framing centre.
    pub pixel: f64,
}

/// Identity rotation with a translation: `p ↦ p + t`.
fn translation(t: V3) -> M4 {
    [
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [t[0], t[1], t[2], 1.0],
    ]
}

/// Right-handed look-at from `eye` towards the origin (the eye looks down its −z).
pub(crate) fn look_at(eye: V3, up: V3) -> Result<M4, RenderError> {
    let f = normalize(scale(eye, -1.0))
        .ok_or_else(|| RenderError::InvalidCamera("direction is zero".into()))?;
    // An up parallel to the view direction leaves the roll undefined: take the axis least
    // aligned with the view instead, so such a camera still works.
    let s = normalize(cross(f, up))
        .filter(|_| normalize(up).is_some_and(|u| dot(u, f).abs() < 0.999_999))
        .or_else(|| {
            // y first: a camera looking straight down z then has +y up, like a diagram.
            let axis = [1, 0, 2]
                .into_iter()
                .min_by(|&i, &j| f[i].abs().total_cmp(&f[j].abs()))
                .unwrap_or(1);
            let mut a = [0.0; 3];
            a[axis] = 1.0;
            normalize(cross(f, a))
        })
        .ok_or_else(|| RenderError::InvalidCamera("cannot orient the view".into()))?;
    let u = cross(s, f);
    Ok([
        [s[0], u[0], -f[0], 0.0],
        [s[1], u[1], -f[1], 0.0],
        [s[2], u[2], -f[2], 0.0],
        [-dot(s, eye), -dot(u, eye), dot(f, eye), 1.0],
    ])
}

/// wgpu clip space: depth 0 at `near`, 1 at `far`.
fn perspective(fov_y: f64, aspect: f64, near: f64, far: f64) -> M4 {
    let f = 1.0 / (0.5 * fov_y).tan();
    let r = far / (near - far);
    [
        [f / aspect, 0.0, 0.0, 0.0],
        [0.0, f, 0.0, 0.0],
        [0.0, 0.0, r, -1.0],
        [0.0, 0.0, near * r, 0.0],
    ]
}

/// wgpu clip space: depth 0 at `near`, 1 at `far`, `half_w`×`half_h` either side of the axis.
pub(crate) fn orthographic(half_w: f64, half_h: f64, near: f64, far: f64) -> M4 {
    let d = far - near;
    [
        [1.0 / half_w, 0.0, 0.0, 0.0],
        [0.0, 1.0 / half_h, 0.0, 0.0],
        [0.0, 0.0, -1.0 / d, 0.0],
        [0.0, 0.0, -near / d, 1.0],
    ]
}

impl Camera {
    /// Frames a sphere of `radius` around the origin, with depth for a sphere of `depth`
    /// (at least `radius`) around it: what is drawn.
    pub(crate) fn frame(&self, radius: f64, depth: f64) -> Result<Frame, RenderError> {
        if !(radius.is_finite() && radius > 0.0) {
            return Err(RenderError::InvalidCamera(format!(
                "framing radius {radius} is not positive"
            )));
        }
        if !is_finite(self.direction) || !is_finite(self.up) {
            return Err(RenderError::InvalidCamera(
                "non-finite direction or up".into(),
            ));
        }
        let dir = normalize(self.direction)
            .ok_or_else(|| RenderError::InvalidCamera("direction is zero".into()))?;
        if !(0.0..=0.9).contains(&self.margin) {
            return Err(RenderError::InvalidCamera(format!(
                "margin {} is not between 0 and 0.9",
                self.margin
            )));
        }
        let aspect = f64::from(self.width.max(1)) / f64::from(self.height.max(1));
        let min_px = f64::from(self.width.min(self.height).max(1));
        // The sphere plus margin: the sphere fills (1 - margin) of the narrower half-extent.
        let r = radius / (1.0 - self.margin);
        let depth = depth.max(radius);
        match self.projection {
            Projection::Perspective { fov_y_deg } => {
                if fov_y_deg.is_nan() || fov_y_deg <= 1.0 || fov_y_deg >= 170.0 {
                    return Err(RenderError::InvalidCamera(format!(
                        "field of view {fov_y_deg}° is not between 1° and 170°"
                    )));
                }
                let fov_y = fov_y_deg.to_radians();
                let half_y = 0.5 * fov_y;
                let half_x = (half_y.tan() * aspect).atan();
                let dist = r / half_x.min(half_y).sin();
                let view = look_at(scale(dir, dist), self.up)?;
                let near = (dist - 1.01 * depth.max(r)).max(1e-3 * dist);
                let far = dist + 1.01 * depth.max(r);
                let proj = perspective(fov_y, aspect, near, far);
                let pixel = 2.0 * dist * half_y.tan() / f64::from(self.height.max(1));
                Ok(Frame {
                    view,
                    proj,
                    perspective: true,
                    pixel,
                })
            }
            Projection::Orthographic => {
                let reach = depth.max(r);
                let dist = 2.0 * reach;
                let view = look_at(scale(dir, dist), self.up)?;
                let (half_w, half_h) = if aspect >= 1.0 {
                    (r * aspect, r)
                } else {
                    (r, r / aspect)
                };
                let proj = orthographic(half_w, half_h, dist - 1.01 * reach, dist + 1.01 * reach);
                Ok(Frame {
                    view,
                    proj,
                    perspective: false,
                    pixel: 2.0 * r / min_px,
                })
            }
        }
    }
}

/// A ray in model coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ray {
    /// Where it starts (the eye, or the image plane for an orthographic camera).
    pub origin: [f64; 3],
    /// Its direction, unit length.
    pub dir: [f64; 3],
}

/// Pixels to rays and points to pixels for a camera with a [`Framing`]: what a window picks
/// with. Pixel coordinates run from the image's top-left corner, x right, y down; pixel
/// `(i, j)` covers `[i, i+1) × [j, j+1)`.
#[derive(Debug, Clone)]
pub struct Projector {
    frame: Frame,
    center: V3,
    width: f64,
    height: f64,
}

impl Camera {
    /// The projector of this camera, which must have a [`Framing`] (without one the view
    /// depends on the model drawn).
    ///
    /// # Errors
    /// [`RenderError::InvalidCamera`] without a framing, or for an unusable camera.
    pub fn projector(&self) -> Result<Projector, RenderError> {
        let f = self.framing.ok_or_else(|| {
            RenderError::InvalidCamera("a projector needs a camera with a framing".into())
        })?;
        if !is_finite(f.center) {
            return Err(RenderError::InvalidCamera(
                "framing centre is not finite".into(),
            ));
        }
        Ok(Projector {
            frame: self.frame(f.radius, f.radius)?,
            center: f.center,
            width: f64::from(self.width.max(1)),
            height: f64::from(self.height.max(1)),
        })
    }
}

impl Projector {
    /// The rotation rows (camera right, up, backwards) and the eye, relative to the centre.
    fn basis(&self) -> ([V3; 3], V3) {
        let m = &self.frame.view;
        let rows = [0, 1, 2].map(|r| [m[0][r], m[1][r], m[2][r]]);
        let t = [m[3][0], m[3][1], m[3][2]];
        let eye = [0, 1, 2].map(|c| -(rows[0][c] * t[0] + rows[1][c] * t[1] + rows[2][c] * t[2]));
        (rows, eye)
    }

    /// The ray through image point `(x, y)` (pixels; a pixel's centre is at +0.5).
    pub fn ray(&self, x: f64, y: f64) -> Ray {
        let nx = 2.0 * x / self.width - 1.0;
        let ny = 1.0 - 2.0 * y / self.height;
        let (vx, vy) = (nx / self.frame.proj[0][0], ny / self.frame.proj[1][1]);
        let ([s, u, back], eye) = self.basis();
        let world = |a: f64, b: f64, c: f64| add(add(scale(s, a), scale(u, b)), scale(back, c));
        let (origin, dir) = if self.frame.perspective {
            (eye, world(vx, vy, -1.0))
        } else {
            (add(eye, world(vx, vy, 0.0)), world(0.0, 0.0, -1.0))
        };
        let dir = normalize(dir).unwrap_or([0.0, 0.0, -1.0]);
        Ray {
            origin: add(origin, self.center),
            dir,
        }
    }

    /// Where model point `p` is drawn (pixels), with its distance in front of the eye;
    /// `None` behind the eye.
    pub fn to_pixel(&self, p: [f64; 3]) -> Option<([f64; 2], f64)> {
        let ([s, u, back], eye) = self.basis();
        let d = sub(sub(p, self.center), eye);
        let (vx, vy, vz) = (dot(d, s), dot(d, u), dot(d, back));
        let (nx, ny) = if self.frame.perspective {
            if vz >= 0.0 {
                return None;
            }
            (
                vx * self.frame.proj[0][0] / -vz,
                vy * self.frame.proj[1][1] / -vz,
            )
        } else {
            (vx * self.frame.proj[0][0], vy * self.frame.proj[1][1])
        };
        Some((
            [
                0.5 * (nx + 1.0) * self.width,
                0.5 * (1.0 - ny) * self.height,
            ],
            -vz,
        ))
    }
}

/// A top-down orthographic frame (x right, y up) fitting a `w`×`h` rectangle centred on the
/// origin into a `width`×`height` image with `margin` free on each side.
pub(crate) fn top_down(w: f64, h: f64, width: u32, height: u32, margin: f64) -> Frame {
    let (w, h) = if w.max(h) > 0.0 { (w, h) } else { (1.0, 1.0) };
    let fill = (1.0 - 2.0 * margin).max(0.05);
    let (wp, hp) = (f64::from(width.max(1)), f64::from(height.max(1)));
    let pixel = (w / (wp * fill))
        .max(h / (hp * fill))
        .max(f64::MIN_POSITIVE);
    let (half_w, half_h) = (0.5 * wp * pixel, 0.5 * hp * pixel);
    let depth = half_w.max(half_h);
    Frame {
        view: translation(sub([0.0; 3], [0.0, 0.0, depth])),
        proj: orthographic(half_w, half_h, 0.5 * depth, 1.5 * depth),
        perspective: false,
        pixel,
    }
}
