//! Camera, light and the named view presets.

use glam::{Mat4, Quat, Vec3};

use crate::assets::Mesh;

/// The named views: the angle between the line of sight and the plane's normal.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "native", derive(clap::ValueEnum))]
pub enum View {
    /// 0°: looking straight at the surface.
    Front,
    /// 45°.
    Oblique,
    /// 80°: where parallax techniques break down.
    Grazing,
}

impl View {
    pub const ALL: [View; 3] = [View::Front, View::Oblique, View::Grazing];

    pub fn name(self) -> &'static str {
        match self {
            View::Front => "front",
            View::Oblique => "oblique",
            View::Grazing => "grazing",
        }
    }

    pub fn parse(name: &str) -> Option<View> {
        View::ALL.into_iter().find(|v| v.name() == name)
    }

    /// "front, oblique, grazing", for messages.
    pub fn names() -> String {
        View::ALL.map(|v| v.name()).join(", ")
    }

    pub fn pitch(self) -> f32 {
        match self {
            View::Front => 0.0,
            View::Oblique => 45.0,
            View::Grazing => 80.0,
        }
    }

    pub fn camera(self) -> Camera {
        Camera { pitch: self.pitch(), ..Camera::default() }
    }

    /// The camera of this view for `mesh`. Every view orbits the origin at distance 3.2,
    /// except `grazing` on a flat model (a plane: one extent under 1 % of the largest),
    /// which comes in to [`GRAZING_FLAT_DISTANCE`] so that the surface, seen at 80°, fills
    /// most of the picture instead of a sliver a few dozen pixels tall.
    pub fn framing(self, mesh: &Mesh) -> Camera {
        let mut camera = self.camera();
        if self == View::Grazing && is_flat(mesh) {
            camera.distance = GRAZING_FLAT_DISTANCE;
        }
        // A model far from the built-ins' unit size (a RenderMonkey .3ds is ~100 units
        // across) is looked at from its centre's direction, at a distance that fits its
        // bounding sphere in the view.
        let (lo, hi) = mesh.bounds();
        let radius = (hi - lo).length() * 0.5;
        if radius.is_finite() && !(0.25..=4.0).contains(&radius) && radius > 0.0 {
            camera.target = (lo + hi) * 0.5;
            camera.distance = radius / (camera.fov_y.to_radians() * 0.5).sin() * 1.1;
        }
        camera
    }
}

/// Camera distance of the grazing view on a flat model.
pub const GRAZING_FLAT_DISTANCE: f32 = 1.2;

fn is_flat(mesh: &Mesh) -> bool {
    let (lo, hi) = mesh.bounds();
    let extent = hi - lo;
    extent.is_finite() && extent.min_element() < 0.01 * extent.max_element()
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

    #[test]
    fn a_model_of_another_size_is_framed_whole_and_the_built_ins_keep_the_presets() {
        for name in crate::assets::shapes::BUILTIN {
            let m = crate::assets::resolve_model(name).unwrap();
            for view in View::ALL {
                let c = view.framing(&m);
                let preset = [view.camera().distance, GRAZING_FLAT_DISTANCE];
                assert!(c.target == Vec3::ZERO && preset.contains(&c.distance), "{name}: {c:?}");
            }
        }
        let mut big = crate::assets::resolve_model("teapot").unwrap();
        for p in &mut big.positions {
            for c in p.iter_mut() {
                *c = *c * 100.0 + 30.0;
            }
        }
        for view in View::ALL {
            let cam = view.framing(&big);
            let mvp = cam.projection(1.0) * cam.view();
            for p in &big.positions {
                let c = mvp * Vec3::from(*p).extend(1.0);
                assert!(c.x.abs() <= c.w && c.y.abs() <= c.w && c.z.abs() <= c.w, "{view:?}: {p:?} outside");
            }
        }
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
