//! Clamps: faces held rigid by pins are outside the elastic sheet, and the hinges along a
//! clamp's edge count only their free side.

use crate::{Pins, ShellModel};

impl ShellModel {
    /// Treats every face whose three vertices are pinned as part of a clamp: each hinge
    /// between such a face and a face with a free vertex is re-weighted to own the free
    /// face's area only, `c_e = (D/6)·3|ē|²/Ā_free` instead of `(D/6)·3|ē|²/(Ā₁ + Ā₂)`
    /// (creases likewise, by the same factor `(Ā₁ + Ā₂)/Ā_free`). Returns how many hinges
    /// were re-weighted.
    ///
    /// Why: the sheet's curvature stops at the clamp's edge, so the hinge there turns by the
    /// free face's share of the slope jump only (half an interior hinge's, on equal
    /// triangles); weighted like an interior hinge it stores half the energy its free face
    /// should, and a clamped sheet is too soft by about half an element per clamp (a strip of
    /// 30 elements between two clamps: its end moment 2.9 % low; re-weighted, 0.05 %; see
    /// `reference::rollup`, behind the `reference` feature).
    ///
    /// Under [`crate::BendingModel::Midedge`] the clamp's faces leave the bending energy and
    /// a free face beside one counts its entry at the shared edge twice, as if the paper's
    /// normal there were the clamp's, which holds the slope (the plain average with the
    /// clamp's face would read half the slope jump; `energy::midedge` has why not the clamp's
    /// normal itself).
    ///
    /// Apply it once, after building the model and pinning the clamps: it scales the current
    /// coefficients. Pins that hold faces still but are not clamps (a few vertices held
    /// while creases fold) are not affected unless all three vertices of a face are pinned.
    pub fn clamp_pinned_faces(&mut self, pins: &Pins) -> usize {
        let rigid: Vec<bool> = self
            .faces()
            .iter()
            .map(|f| f.iter().all(|&v| pins.is_pinned(v)))
            .collect();
        self.hold_midedge_clamps(&rigid);
        let mut changed = Vec::new();
        for (i, h) in self.hinges().iter().enumerate() {
            let [a, b] = h.faces.map(|f| f.idx());
            if rigid[a] == rigid[b] {
                continue;
            }
            let (area_a, area_b) = (self.face_rest()[a].area, self.face_rest()[b].area);
            let free = if rigid[a] { area_b } else { area_a };
            changed.push((i, (area_a + area_b) / free));
        }
        for &(i, scale) in &changed {
            let k = self.hinge_params(i).stiffness() * scale;
            self.set_hinge_stiffness(i, k)
                .expect("a positive multiple of a valid stiffness is valid");
        }
        changed.len()
    }
}

#[cfg(test)]
mod tests {
    use crate::{Material, ModelOptions, Pins, ShellModel, Vec3};
    use fold_mesh::{Mesh, Resolution};

    #[test]
    fn only_hinges_between_a_clamped_and_a_free_face_are_reweighted() {
        let h = 0.01;
        let mesh = Mesh::rectangle(0.1, 0.05, Resolution::EdgeLength(h)).unwrap();
        let mat = Material::preset("kami").unwrap();
        let mut model = ShellModel::new(&mesh, &mat, &ModelOptions::default()).unwrap();
        let before: Vec<f64> = (0..model.hinges().len())
            .map(|i| model.hinge_params(i).stiffness())
            .collect();
        assert_eq!(model.clamp_pinned_faces(&Pins::new(mesh.n_vertices())), 0);
        let mut pins = Pins::new(mesh.n_vertices());
        for v in mesh.vertices() {
            let p = mesh.uv(v);
            if p[0] <= h + 1e-12 {
                pins.pin(v.idx(), Vec3::new(p[0], p[1], 0.0));
            }
        }
        let changed = model.clamp_pinned_faces(&pins);
        let rigid = |f: fold_mesh::FaceId| {
            mesh.face_vertices(f)
                .iter()
                .all(|v| pins.is_pinned(v.idx()))
        };
        let mut seen = 0;
        for (i, hg) in model.hinges().to_vec().iter().enumerate() {
            let [a, b] = hg.faces;
            let k = model.hinge_params(i).stiffness();
            if rigid(a) != rigid(b) {
                seen += 1;
                let (aa, ab) = (mesh.face_area(a), mesh.face_area(b));
                let free = if rigid(a) { ab } else { aa };
                let want = before[i] * (aa + ab) / free;
                assert!((k - want).abs() <= 1e-12 * want, "hinge {i}: {k} vs {want}");
                assert!(k > before[i]);
            } else {
                assert_eq!(k, before[i], "hinge {i} changed");
            }
        }
        // The clamp's edge runs across the whole width: a zigzag of at least one hinge per row.
        let rows = (0.05 / (h * 3f64.sqrt() / 2.0)).round() as usize;
        assert_eq!(changed, seen);
        assert!(seen >= rows, "{seen} hinges re-weighted for {rows} rows");
    }
}
