//! The inextensible elastica of a clamped cantilever under a uniform load and a tip load,
//! by shooting: with arc length s ∈ [0, 1] (over L) and θ the slope,
//! `θ'' = −(w (1 − s) + k) cos θ`, `θ(0) = 0`, `θ'(1) = 0`, where `w = qL³/EI` (self-weight)
//! and `k = PL²/EI` (tip load P, staying vertical).

/// Tip deflection and shortening over L of the elastica with self-weight parameter `w` and
/// tip-load parameter `k`.
pub fn elastica(w: f64, k: f64) -> (f64, f64) {
    let n = 4000;
    let shoot = |c: f64| -> (f64, f64, f64) {
        // State (θ, θ', y, x) integrated by RK4.
        let f = |s: f64, u: [f64; 4]| {
            [
                u[1],
                -(w * (1.0 - s) + k) * u[0].cos(),
                u[0].sin(),
                u[0].cos(),
            ]
        };
        let h = 1.0 / n as f64;
        let mut u = [0.0, c, 0.0, 0.0];
        let add = |a: [f64; 4], b: [f64; 4], t: f64| -> [f64; 4] {
            std::array::from_fn(|i| a[i] + t * b[i])
        };
        for j in 0..n {
            let s = j as f64 * h;
            let k1 = f(s, u);
            let k2 = f(s + h / 2.0, add(u, k1, h / 2.0));
            let k3 = f(s + h / 2.0, add(u, k2, h / 2.0));
            let k4 = f(s + h, add(u, k3, h));
            u = std::array::from_fn(|i| {
                u[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
            });
        }
        (u[1], u[2], 1.0 - u[3])
    };
    // θ'(1) grows with the root curvature c = θ'(0) ≤ w/2 + k; bisect on [0, w + 2k + 1].
    let (mut lo, mut hi) = (0.0, w + 2.0 * k + 1.0);
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if shoot(mid).0 > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let (_, d, s) = shoot(0.5 * (lo + hi));
    (d, s)
}
