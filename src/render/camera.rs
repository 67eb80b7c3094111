//! Camera, light and the named view presets.

use glam::{Mat4, Quat, Vec3};

use crate::assets::Mesh;

/// The named views: the angle between the line of sight and the plane's normal. On the
/// command line a view is its angle (`--view 0|45|70|80`) or its name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "native", derive(clap::ValueEnum))]
pub enum View {
    /// 0°: looking straight at the surface.
    #[cfg_attr(feature = "native", value(alias = "0"))]
    Front,
    /// 45°.
    #[cfg_attr(feature = "native", value(alias = "45"))]
    Oblique,
    /// 70°: where simple parallax mapping starts to swim.
    #[cfg_attr(feature = "native", value(alias = "70"))]
    Steep,
    /// 80°: where parallax techniques break down.
    #[cfg_attr(feature = "native", value(alias = "80"))]
    Grazing,
}

impl View {
    /// The four views, in the order of the keys 1–4 (window and script alike).
    pub const ALL: [View; 4] = [View::Front, View::Oblique, View::Steep, View::Grazing];

    pub fn name(self) -> &'static str {
        match self {
            View::Front => "front",
            View::Oblique => "oblique",
            View::Steep => "steep",
            View::Grazing => "grazing",
        }
    }

    /// A view by name or by its angle in degrees (`45`, `45°`).
    pub fn parse(name: &str) -> Option<View> {
        let name = name.trim().trim_end_matches('°');
        View::ALL.into_iter().find(|v| v.name() == name || v.pitch().to_string() == name)
    }

    /// "front (0°), oblique (45°), …", for messages.
    pub fn names() -> String {
        View::ALL.map(|v| format!("{} ({}°)", v.name(), v.pitch())).join(", ")
    }

    /// The view of key `1`–`4`.
    pub fn of_key(key: &str) -> Option<View> {
        let k: usize = key.parse().ok()?;
        View::ALL.get(k.checked_sub(1)?).copied()
    }

    pub fn pitch(self) -> f32 {
        match self {
            View::Front => 0.0,
            View::Oblique => 45.0,
            View::Steep => 70.0,
            View::Grazing => 80.0,
        }
    }

    pub fn camera(self) -> Camera {
        Camera { pitch: self.pitch(), ..Camera::default() }
    }

    /// The model this view draws of `effect` when `model` is asked for: at the steep and
    /// grazing views the effect's `steep_model` stands for its default model (the plane
    /// becomes the wall: a 2 × 2 square seen at 70–80° fills a picture only from so close
    /// that a few giant texels show, where the wall recedes); any other model is itself.
    pub fn model_for<'a>(self, effect: &'a crate::effect::Effect, model: &'a str) -> &'a str {
        if model == effect.model && self.pitch() >= 70.0 {
            &effect.steep_model
        } else {
            model
        }
    }

    /// The camera of this view for `mesh` in a square picture ([`Camera::fit`]).
    pub fn framing(self, mesh: &Mesh) -> Camera {
        self.framing_at(mesh, 1.0)
    }

    /// The camera of this view for `mesh` in a picture `aspect` = width / height wide.
    pub fn framing_at(self, mesh: &Mesh, aspect: f32) -> Camera {
        self.camera().fit(mesh, aspect)
    }
}

/// How far from its normal a flat model may be seen at the frame's edge when it fills the
/// picture: past it the surface is a sliver of texels.
const MAX_SURFACE_ANGLE: f32 = 86.0;

/// The share of the frame's half-size left free around a solid model.
const MARGIN: f32 = 0.01;

/// The share of a solid model's vertices on each side that the framing may leave out of the
/// picture: the tip of a spout, the end of a handle — a few pixels — so that the body fills
/// the frame instead of a margin of background around the extremes.
const TRIM: f32 = 0.004;

/// Whether a flat mesh's triangles cover (nearly) all of its bounding rectangle, as a plane
/// or a wall does: only then can a picture be filled by it wherever the camera looks. A
/// disc, a ring, a letter are framed whole instead.
fn fills_its_bounds(mesh: &Mesh) -> bool {
    let (lo, hi) = mesh.bounds();
    let e = hi - lo;
    let mut sides = [e.x, e.y, e.z];
    sides.sort_by(f32::total_cmp);
    let rectangle = sides[1] * sides[2];
    let area: f32 = mesh
        .indices
        .chunks_exact(3)
        .map(|t| {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| Vec3::from(mesh.positions[i as usize]));
            (b - a).cross(c - a).length() * 0.5
        })
        .sum();
    rectangle > 0.0 && area >= 0.95 * rectangle
}

/// At most about 20 000 of `mesh`'s vertices, evenly strided: what the framing projects.
fn sample_points(mesh: &Mesh) -> Vec<Vec3> {
    let stride = (mesh.positions.len() / 20_000).max(1);
    mesh.positions.iter().step_by(stride).map(|p| Vec3::from(*p)).collect()
}

/// The bounds (NDC x0, x1, y0, y1; [`TRIM`] of the points left out on each side) of
/// `points` seen from `eye` with the camera's `axes` (right, up, back) and half-angle
/// tangents; None when a point is behind the eye.
fn projected(
    points: &[Vec3],
    eye: Vec3,
    (right, up, back): (Vec3, Vec3, Vec3),
    (th, tv): (f32, f32),
) -> Option<(f32, f32, f32, f32)> {
    let mut xs = Vec::with_capacity(points.len());
    let mut ys = Vec::with_capacity(points.len());
    for p in points {
        let rel = *p - eye;
        let z = -rel.dot(back);
        if z <= 1e-4 {
            return None;
        }
        xs.push(rel.dot(right) / (z * th));
        ys.push(rel.dot(up) / (z * tv));
    }
    if xs.is_empty() {
        return None;
    }
    let k = ((xs.len() as f32 * TRIM) as usize).min(xs.len() - 1);
    let ends = |v: &mut Vec<f32>| {
        let n = v.len();
        let lo = *v.select_nth_unstable_by(k, f32::total_cmp).1;
        let hi = *v.select_nth_unstable_by(n - 1 - k, f32::total_cmp).1;
        (lo, hi)
    };
    let (x0, x1) = ends(&mut xs);
    let (y0, y1) = ends(&mut ys);
    Some((x0, x1, y0, y1))
}

/// An orbit camera around `target`. At yaw = pitch = 0 it sits on +Z looking down −Z
/// (straight at the built-in plane); `pitch` tilts it up over the surface toward +Y,
/// `yaw` turns it about the Y axis. Angles in degrees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    pub yaw: f32,
    pub pitch: f32,
    pub distance: f32,
    pub fov_y: f32,
    pub target: Vec3,
}

impl Default for Camera {
    fn default() -> Self {
        Camera { yaw: 0.0, pitch: 0.0, distance: 3.2, fov_y: 40.0, target: Vec3::ZERO }
    }
}

impl Camera {
    /// This camera, its direction kept, moved (target, distance, and for a flat model the
    /// field of view) so that `mesh` fills a picture `aspect` wide:
    ///
    /// - a solid model is fitted whole: its vertices' projection touches the frame's
    ///   margin on the tighter side and is centred in it, whatever the aspect;
    /// - a flat model (a plane, a wall: one extent under 1 % of the largest) covers the
    ///   frame, as a wall seen up close does — the camera as far as it can be with every
    ///   corner of the picture still on the surface, the field of view narrowed where
    ///   the view grazes so that no corner looks past [`MAX_SURFACE_ANGLE`] from the
    ///   normal. At 0° a square plane in a square picture is seen whole.
    pub fn fit(mut self, mesh: &Mesh, aspect: f32) -> Camera {
        // From the default field of view: a camera fitted before (for another shape) may
        // have narrowed it.
        self.fov_y = Camera::default().fov_y;
        let aspect = if aspect.is_finite() && aspect > 0.0 { aspect } else { 1.0 };
        let (lo, hi) = mesh.bounds();
        if !(lo.is_finite() && hi.is_finite()) {
            return self;
        }
        if let Some(k) = mesh.flat_axis().filter(|_| fills_its_bounds(mesh)) {
            if let Some(c) = self.cover_flat(lo, hi, k, aspect) {
                return c;
            }
        }
        self.contain(mesh, aspect)
    }

    /// The aspect (width / height) of a picture that `mesh` fills best from this camera's
    /// direction: its projected bounds' (a flat model, which covers any frame: 1), within
    /// 1/2 … 2.
    pub fn natural_aspect(&self, mesh: &Mesh) -> f32 {
        let (lo, hi) = mesh.bounds();
        if !(lo.is_finite() && hi.is_finite()) || mesh.flat_axis().is_some() {
            return 1.0;
        }
        self.projected_aspect(mesh)
    }

    /// The camera that sees all of `mesh` from this direction, flat or not (a polygon's
    /// outline whole, for a figure about its silhouette), and the aspect of the picture it
    /// fills: its projected bounds', within 1/2 … 2.
    pub fn whole(self, mesh: &Mesh) -> (Camera, f32) {
        let aspect = self.projected_aspect(mesh);
        let mut c = self;
        c.fov_y = Camera::default().fov_y;
        (c.contain(mesh, aspect), aspect)
    }

    /// The aspect of `mesh`'s projected bounds from this direction, within 1/2 … 2.
    fn projected_aspect(&self, mesh: &Mesh) -> f32 {
        let c = self.contain(mesh, 1.0);
        let (right, up, back) = c.axes();
        let points = sample_points(mesh);
        let Some((x0, x1, y0, y1)) =
            projected(&points, c.target + back * c.distance, (right, up, back), (1.0, 1.0))
        else {
            return 1.0;
        };
        let aspect = (x1 - x0) / (y1 - y0).max(1e-6);
        if aspect.is_finite() {
            aspect.clamp(0.5, 2.0)
        } else {
            1.0
        }
    }

    /// The unit vectors of the camera's right, up and back (towards the eye).
    fn axes(&self) -> (Vec3, Vec3, Vec3) {
        let r = self.rotation();
        (r * Vec3::X, r * Vec3::Y, r * Vec3::Z)
    }

    /// Half-angle tangents of the frame: (horizontal, vertical).
    fn half_tangents(&self, aspect: f32) -> (f32, f32) {
        let v = (self.fov_y.to_radians() * 0.5).tan();
        (v * aspect, v)
    }

    /// [`Camera::fit`] for a flat model spanning `lo`..`hi`, thin along axis `k`; None when
    /// the camera looks along the surface (no corner of the picture would meet it).
    fn cover_flat(mut self, lo: Vec3, hi: Vec3, k: usize, aspect: f32) -> Option<Camera> {
        let extent = hi - lo;
        let n = Vec3::AXES[k];
        let centre = (lo + hi) * 0.5;
        let (_, _, back) = self.axes();
        // The side of the surface the camera is on.
        let side = if back.dot(n) >= 0.0 { n } else { -n };
        let cos_limit = MAX_SURFACE_ANGLE.to_radians().cos();
        // Narrow the field of view until every corner ray meets the surface steeply enough.
        let corners = |cam: &Camera| {
            let (right, up, back) = cam.axes();
            let (th, tv) = cam.half_tangents(aspect);
            [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
                .map(|(sx, sy)| (-back + right * (sx * th) + up * (sy * tv)).normalize())
        };
        let mut fov = self.fov_y;
        while fov > 1.0 && corners(&Camera { fov_y: fov, ..self }).iter().any(|d| -d.dot(side) < cos_limit) {
            fov -= 0.5;
        }
        self.fov_y = fov;
        let dirs = corners(&self);
        if dirs.iter().any(|d| -d.dot(side) < cos_limit * 0.5) {
            return None;
        }
        // The footprint of the picture on the surface for an eye at distance 1 from a
        // target at the centre: it scales with the distance.
        let eye = centre + back;
        let hits = dirs.map(|d| eye + d * ((centre - eye).dot(n) / d.dot(n)));
        let (mut fl, mut fh) = (hits[0], hits[0]);
        for h in hits {
            fl = fl.min(h);
            fh = fh.max(h);
        }
        let size = fh - fl;
        let mut scale = f32::INFINITY;
        for a in (0..3).filter(|a| *a != k) {
            if size[a] > 1e-6 {
                scale = scale.min(extent[a] / size[a]);
            }
        }
        if !scale.is_finite() || scale <= 0.0 {
            return None;
        }
        self.distance = scale;
        // Centre the footprint on the surface: moving the target along it moves the
        // footprint as much.
        let mid = centre + ((fl + fh) * 0.5 - centre) * scale;
        let mut shift = centre - mid;
        shift[k] = 0.0;
        self.target = centre + shift;
        Some(self)
    }

    /// [`Camera::fit`] for a solid model: the nearest distance at which every vertex is in
    /// the frame, less the margin, centred by its projected bounds.
    fn contain(mut self, mesh: &Mesh, aspect: f32) -> Camera {
        let (lo, hi) = mesh.bounds();
        let radius = ((hi - lo).length() * 0.5).max(1e-6);
        self.target = (lo + hi) * 0.5;
        let (right, up, back) = self.axes();
        let (th, tv) = self.half_tangents(aspect);
        let points = sample_points(mesh);
        let limit = 1.0 - MARGIN;
        // The projected bounds (NDC) of the points for a camera at `d` from `target`.
        let bounds =
            |target: Vec3, d: f32| projected(&points, target + back * d, (right, up, back), (th, tv));
        for _ in 0..3 {
            // Bisect the distance: the nearest at which the points fit.
            let fits = |d: f32| {
                bounds(self.target, d).is_some_and(|(x0, x1, y0, y1)| {
                    x0 >= -limit && x1 <= limit && y0 >= -limit && y1 <= limit
                })
            };
            let (mut near, mut far) = (radius * 0.01, radius * 1000.0);
            if !fits(far) {
                return self;
            }
            for _ in 0..40 {
                let mid = (near * far).sqrt();
                if fits(mid) {
                    far = mid;
                } else {
                    near = mid;
                }
            }
            self.distance = far;
            // Centre: shift the target by the offset of the projected bounds' centre.
            let Some((x0, x1, y0, y1)) = bounds(self.target, far) else { break };
            let (cx, cy) = ((x0 + x1) * 0.5, (y0 + y1) * 0.5);
            self.target += right * (cx * far * th) + up * (cy * far * tv);
        }
        self
    }

    fn rotation(&self) -> Quat {
        Quat::from_rotation_y(self.yaw.to_radians()) * Quat::from_rotation_x(-self.pitch.to_radians())
    }

    pub fn eye(&self) -> Vec3 {
        self.target + self.rotation() * Vec3::Z * self.distance
    }

    pub fn view(&self) -> Mat4 {
        Mat4::look_at_rh(self.eye(), self.target, self.rotation() * Vec3::Y)
    }

    pub fn projection(&self, aspect: f32) -> Mat4 {
        let (near, far) = self.clip();
        Mat4::perspective_rh_gl(self.fov_y.to_radians(), aspect, near, far)
    }

    /// The near and far clip distances: [`NEAR`] and [`FAR`], scaled with the distance
    /// past the default one, so that a large model seen from afar keeps its depth range.
    pub fn clip(&self) -> (f32, f32) {
        let scale = (self.distance / Camera::default().distance).max(1.0);
        (NEAR * scale, FAR * scale)
    }
}

/// The near and far clip distances of a camera at the default distance or nearer
/// (semantics `NearClipPlane`, `FarClipPlane`; see [`Camera::clip`]).
pub const NEAR: f32 = 0.05;
pub const FAR: f32 = 100.0;

/// Where the light is unless told otherwise: above-left, in front of the surface.
pub const DEFAULT_LIGHT: Vec3 = Vec3::new(-2.0, 2.5, 3.0);

#[cfg(test)]
mod tests {
    use super::*;

    /// The share of a `size`² picture's pixels that `mesh` covers under `camera`, by
    /// rasterising its triangles' centres coarsely (every vertex projected).
    fn covered(camera: &Camera, mesh: &Mesh, aspect: f32) -> f32 {
        let mvp = camera.projection(aspect) * camera.view();
        let n = 64usize;
        let mut hit = vec![false; n * n];
        let project = |p: [f32; 3]| {
            let c = mvp * Vec3::from(p).extend(1.0);
            glam::Vec2::new(c.x / c.w, c.y / c.w)
        };
        for t in mesh.indices.chunks_exact(3) {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| project(mesh.positions[i as usize]));
            for y in 0..n {
                for x in 0..n {
                    let p = glam::Vec2::new(
                        (x as f32 + 0.5) / n as f32 * 2.0 - 1.0,
                        (y as f32 + 0.5) / n as f32 * 2.0 - 1.0,
                    );
                    let e = |u: glam::Vec2, v: glam::Vec2| (v - u).perp_dot(p - u);
                    let (e0, e1, e2) = (e(a, b), e(b, c), e(c, a));
                    if (e0 >= 0.0 && e1 >= 0.0 && e2 >= 0.0) || (e0 <= 0.0 && e1 <= 0.0 && e2 <= 0.0) {
                        hit[y * n + x] = true;
                    }
                }
            }
        }
        hit.iter().filter(|h| **h).count() as f32 / (n * n) as f32
    }

    #[test]
    fn every_view_fills_the_picture_with_the_model_whatever_its_size_and_aspect() {
        let plane = crate::assets::resolve_model("plane").unwrap();
        for view in View::ALL {
            for aspect in [1.0, 16.0 / 9.0, 0.6] {
                let c = view.framing_at(&plane, aspect);
                let share = covered(&c, &plane, aspect);
                assert!(share > 0.97, "plane {view:?} at aspect {aspect}: {share} covered ({c:?})");
            }
        }
        let mut big = crate::assets::resolve_model("teapot").unwrap();
        for p in &mut big.positions {
            for c in p.iter_mut() {
                *c = *c * 100.0 + 30.0;
            }
        }
        // The shares the issue of classroom pictures asks for at 45°: the sphere 70 %, the
        // teapot 50 % of the picture (the raster here is coarse: a little less).
        for (model, least) in [("sphere", 0.70), ("teapot", 0.5), ("torus", 0.45), ("cube", 0.6)] {
            let m = crate::assets::resolve_model(model).unwrap();
            let aspect = View::Oblique.camera().natural_aspect(&m);
            let c = View::Oblique.framing_at(&m, aspect);
            let share = covered(&c, &m, aspect);
            eprintln!("{model}: {share} at aspect {aspect}");
            assert!(share > least, "{model}: {share} covered");
        }
        for view in View::ALL {
            for aspect in [1.0, 2.0] {
                let cam = view.framing_at(&big, aspect);
                let mvp = cam.projection(aspect) * cam.view();
                // All but the few extreme vertices the framing may trim are in the frame.
                let outside = big
                    .positions
                    .iter()
                    .filter(|p| {
                        let c = mvp * Vec3::from(**p).extend(1.0);
                        !(c.x.abs() <= c.w && c.y.abs() <= c.w && c.z.abs() <= c.w)
                    })
                    .count();
                assert!(
                    outside as f32 <= 4.0 * TRIM * big.positions.len() as f32,
                    "{view:?}: {outside} outside"
                );
                let share = covered(&cam, &big, aspect);
                assert!(share > 0.2, "{view:?} {aspect}: the big teapot fills the frame: {share} {cam:?}");
            }
        }
    }

    #[test]
    fn views_parse_by_name_and_angle_and_keys_give_them_in_order() {
        assert_eq!(View::parse("70"), Some(View::Steep));
        assert_eq!(View::parse("grazing"), Some(View::Grazing));
        assert_eq!(View::parse("45°"), Some(View::Oblique));
        assert_eq!(View::parse("30"), None);
        assert_eq!(View::ALL.map(|v| v.pitch()), [0.0, 45.0, 70.0, 80.0]);
        assert_eq!(View::of_key("3"), Some(View::Steep));
        assert_eq!(View::of_key("5"), None);
    }

    #[test]
    fn presets_look_at_the_plane_at_their_angle() {
        for view in View::ALL {
            let eye = view.camera().eye().normalize();
            let angle = eye.dot(Vec3::Z).clamp(-1.0, 1.0).acos().to_degrees();
            assert!((angle - view.pitch()).abs() < 1e-3, "{view:?}: {angle}");
            assert!(eye.y >= 0.0, "the camera rises above the surface");
        }
    }
}
