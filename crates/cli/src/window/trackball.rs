//! The window's camera control: a virtual trackball (drag to turn the model about the view's
//! up and right axes), zoom (the framed sphere shrinks or grows) and pan (its centre moves in
//! the image plane). The framing stays fixed while the model moves, so the view is steady.

use crate::render::{Camera, Framing};

/// Radians turned per pixel dragged.
const TURN_PER_PIXEL: f64 = 0.01;

/// Camera state driven by the mouse.
#[derive(Debug, Clone, PartialEq)]
pub struct Trackball {
    /// The camera drawn with: direction, up and framing are what the trackball moves.
    pub camera: Camera,
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn unit(a: [f64; 3]) -> Option<[f64; 3]> {
    let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    (n > 1e-300 && n.is_finite()).then(|| a.map(|c| c / n))
}

/// `v` turned by `angle` about unit `axis` (Rodrigues).
fn rotate(v: [f64; 3], axis: [f64; 3], angle: f64) -> [f64; 3] {
    let (s, c) = angle.sin_cos();
    let k = cross(axis, v);
    let d = axis[0] * v[0] + axis[1] * v[1] + axis[2] * v[2];
    [0, 1, 2].map(|i| v[i] * c + k[i] * s + axis[i] * d * (1.0 - c))
}

/// The free space around the sheet when the window opens, a fraction of the half window.
pub const WINDOW_MARGIN: f64 = 0.1;

impl Trackball {
    /// The trackball a window opens with: `camera`'s direction, up and projection, framing
    /// the sphere around `positions` (the bounding box's centre, the farthest point) with
    /// [`WINDOW_MARGIN`], at `size` pixels.
    pub fn around(camera: Camera, positions: &[[f64; 3]], size: [u32; 2]) -> Trackball {
        let (c, r) = crate::render::bounds(positions.iter().copied());
        let c = if c.iter().all(|v| v.is_finite()) {
            c
        } else {
            [0.0; 3]
        };
        let mut t = Trackball::new(
            Camera {
                margin: WINDOW_MARGIN,
                ..camera
            },
            c,
            r,
        );
        t.resize(size[0], size[1]);
        t
    }

    /// A trackball starting from `camera`, framing the sphere of `center` and `radius`.
    pub fn new(camera: Camera, center: [f64; 3], radius: f64) -> Trackball {
        let radius = if radius.is_finite() && radius > 0.0 {
            radius
        } else {
            1.0
        };
        Trackball {
            camera: Camera {
                framing: Some(Framing { center, radius }),
                ..camera
            },
        }
    }

    /// The view's right and up axes and the direction to the eye, orthonormal.
    fn axes(&self) -> ([f64; 3], [f64; 3], [f64; 3]) {
        let back = unit(self.camera.direction).unwrap_or([0.0, 0.0, 1.0]);
        let right = unit(cross(self.camera.up, back))
            .or_else(|| unit(cross([0.0, 1.0, 0.0], back)))
            .unwrap_or([1.0, 0.0, 0.0]);
        (right, cross(back, right), back)
    }

    /// Turns the model as a drag of `(dx, dy)` pixels does: right turns it right, down
    /// tips it towards the viewer.
    pub fn turn(&mut self, dx: f64, dy: f64) {
        let (right, up, back) = self.axes();
        let yaw = -dx * TURN_PER_PIXEL;
        let pitch = -dy * TURN_PER_PIXEL;
        let (back, up) = (rotate(back, up, yaw), up);
        let right = rotate(right, up, yaw);
        let (back, up) = (rotate(back, right, pitch), rotate(up, right, pitch));
        self.camera.direction = back;
        self.camera.up = up;
    }

    /// Zooms in by `factor` (> 1 closer, < 1 farther).
    pub fn zoom(&mut self, factor: f64) {
        if let Some(f) = &mut self.camera.framing {
            if factor.is_finite() && factor > 0.0 {
                f.radius = (f.radius / factor).clamp(1e-6, 1e6);
            }
        }
    }

    /// Moves the view as a drag of `(dx, dy)` pixels does: the model follows the cursor.
    pub fn pan(&mut self, dx: f64, dy: f64) {
        let (right, up, _) = self.axes();
        let min_px = f64::from(self.camera.width.min(self.camera.height).max(1));
        let margin = self.camera.margin;
        if let Some(f) = &mut self.camera.framing {
            let pixel = 2.0 * f.radius / (1.0 - margin) / min_px;
            for k in 0..3 {
                f.center[k] += (-dx * right[k] + dy * up[k]) * pixel;
            }
        }
    }

    /// Sets the window size in pixels.
    pub fn resize(&mut self, width: u32, height: u32) {
        self.camera.width = width.max(1);
        self.camera.height = height.max(1);
    }
}
