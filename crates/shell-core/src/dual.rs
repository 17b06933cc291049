//! 3-vectors of any dual-number scalar: the few operations the kernels differentiated by
//! dual numbers need (contact distances, mid-edge bending's reference derivatives).

use num_dual::DualNum;

use crate::Vec3;

/// A 3-vector of scalars `S` (`f64` or a dual number).
#[derive(Clone, Copy)]
pub(crate) struct V3<S> {
    pub x: S,
    pub y: S,
    pub z: S,
}

impl<S: DualNum<Primitive = f64> + Copy> V3<S> {
    /// `v` as constants.
    pub fn lift(v: &Vec3) -> V3<S> {
        V3 {
            x: S::from(v.x),
            y: S::from(v.y),
            z: S::from(v.z),
        }
    }
    pub fn add(self, o: V3<S>) -> V3<S> {
        V3 {
            x: self.x + o.x,
            y: self.y + o.y,
            z: self.z + o.z,
        }
    }
    pub fn sub(self, o: V3<S>) -> V3<S> {
        V3 {
            x: self.x - o.x,
            y: self.y - o.y,
            z: self.z - o.z,
        }
    }
    pub fn scale(self, s: f64) -> V3<S> {
        V3 {
            x: self.x * s,
            y: self.y * s,
            z: self.z * s,
        }
    }
    pub fn dot(self, o: V3<S>) -> S {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    pub fn cross(self, o: V3<S>) -> V3<S> {
        V3 {
            x: self.y * o.z - self.z * o.y,
            y: self.z * o.x - self.x * o.z,
            z: self.x * o.y - self.y * o.x,
        }
    }
    pub fn norm2(self) -> S {
        self.dot(self)
    }
}
