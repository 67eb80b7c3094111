//! One pass's uniforms for one frame: the predefined variables RenderMonkey filled from
//! the scene, the legacy built-ins (`gl_ModelViewMatrix` …) rewritten shaders read, and the
//! artist-editable values.

use glam::{Mat4, Vec3, Vec4};
use glow::HasContext;

use super::*;
use crate::effect::{Effect, Semantic};

/// The matrices and vectors of one frame, from which predefined variables are read.
pub(super) struct Frame {
    world: Mat4,
    view: Mat4,
    projection: Mat4,
    eye: Vec3,
    target: Vec3,
    up: Vec3,
    fov_y: f32,
    /// The near and far clip distances.
    clip: (f32, f32),
    light: Vec3,
    time: f32,
    frame_time: f32,
    mouse: Mouse,
    viewport: [f32; 2],
    /// The pass being drawn (`PassIndex`, the per-pass random fractions).
    pass: usize,
    /// The model the pass draws, object space (the `Model…` semantics).
    bounds: Bounds,
}

impl Frame {
    pub(super) fn new(scene: &Scene, width: u32, height: u32) -> Frame {
        let rotation_up = (scene.camera.view().inverse()).transform_vector3(Vec3::Y);
        Frame {
            world: scene.world,
            view: scene.camera.view(),
            projection: scene.camera.projection(width as f32 / height.max(1) as f32),
            eye: scene.camera.eye(),
            target: scene.camera.target,
            up: rotation_up,
            fov_y: scene.camera.fov_y,
            clip: scene.camera.clip(),
            light: scene.light,
            time: scene.time,
            frame_time: scene.frame_time,
            mouse: scene.mouse,
            viewport: [width as f32, height as f32],
            pass: 0,
            bounds: Bounds { min: Vec3::ZERO, max: Vec3::ZERO, centroid: Vec3::ZERO, radius: 0.0 },
        }
    }

    pub(super) fn for_pass(&self, pass: usize, bounds: Bounds) -> Frame {
        Frame { pass, bounds, ..*self }
    }

    /// A fraction in [0, 1) fixed by the time, the pass (for per-pass values) and the
    /// variable's number: RenderMonkey's random fractions, repeatable for a given frame.
    pub(super) fn random(&self, n: u8, pass: Option<usize>) -> f32 {
        let mut x =
            (self.time.to_bits() as u64) << 32 ^ (n as u64) << 8 ^ pass.map_or(0xff, |p| p as u64 & 0xff);
        // SplitMix64's finaliser.
        x = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
        x = (x ^ (x >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        x = (x ^ (x >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        x ^= x >> 31;
        (x >> 40) as f32 / (1u64 << 24) as f32
    }

    /// The value of a legacy built-in (`gl::legacy`'s `rl_` names) in this frame: the
    /// fixed-function state a compatibility context would hold for this camera, model and
    /// light — OpenGL's defaults where the scene says nothing (light 0 white, the others
    /// dark; the default material; the light in eye space, as `glLightfv` stores it).
    pub(super) fn legacy(&self, name: &str, effect: &Effect) -> Option<Vec<f32>> {
        use crate::gl::legacy::{LegacyMatrix, LegacyUniform, MatrixForm};
        let m = |m: Mat4| m.to_cols_array().to_vec();
        let model_view = self.view * self.world;
        let uniform = LegacyUniform::parse(name)?;
        if let LegacyUniform::Matrix(which, form) = uniform {
            let base = match which {
                LegacyMatrix::ModelViewProjection => self.projection * model_view,
                LegacyMatrix::ModelView => model_view,
                LegacyMatrix::Projection => self.projection,
            };
            return Some(m(match form {
                MatrixForm::Plain => base,
                MatrixForm::Inverse => base.inverse(),
                MatrixForm::Transpose => base.transpose(),
                MatrixForm::InverseTranspose => base.inverse().transpose(),
            }));
        }
        let light_eye = self.view.transform_point3(self.light);
        // A light the effect sets (a workspace's light object), as glLightfv stores it: the
        // position and spot direction in eye space.
        let set_light = |l: &crate::effect::FixedLight, field: &str| -> Option<Vec<f32>> {
            let p = Vec4::from(l.position);
            let eye = self.view * p;
            Some(match field {
                "ambient" => l.ambient.to_vec(),
                "diffuse" => l.diffuse.to_vec(),
                "specular" => l.specular.to_vec(),
                "position" => eye.to_array().to_vec(),
                "halfVector" => {
                    let to_light = if p.w == 0.0 { eye.truncate() } else { eye.truncate() / eye.w };
                    (to_light.normalize_or_zero() + Vec3::Z)
                        .normalize_or_zero()
                        .extend(0.0)
                        .to_array()
                        .to_vec()
                }
                "spotDirection" => {
                    self.view.transform_vector3(Vec3::from(l.spot_direction)).to_array().to_vec()
                }
                "spotExponent" => vec![l.spot_exponent],
                "spotCutoff" => vec![l.spot_cutoff],
                "spotCosCutoff" => vec![l.spot_cutoff.to_radians().cos()],
                "constantAttenuation" => vec![l.attenuation[0]],
                "linearAttenuation" => vec![l.attenuation[1]],
                "quadraticAttenuation" => vec![l.attenuation[2]],
                _ => return None,
            })
        };
        let default_light = |k: usize, field: &str| -> Option<Vec<f32>> {
            if let Some((_, l)) = effect.lights.iter().find(|(i, _)| *i == k) {
                return set_light(l, field);
            }
            let on = if k == 0 { 1.0 } else { 0.0 };
            Some(match field {
                "ambient" => vec![0.0, 0.0, 0.0, 1.0],
                "diffuse" | "specular" => vec![on, on, on, 1.0],
                "position" if k == 0 => vec![light_eye.x, light_eye.y, light_eye.z, 1.0],
                "position" => vec![0.0, 0.0, 1.0, 0.0],
                "halfVector" => (light_eye.normalize_or_zero() + Vec3::Z)
                    .normalize_or_zero()
                    .extend(0.0)
                    .to_array()
                    .to_vec(),
                "spotDirection" => vec![0.0, 0.0, -1.0],
                "spotExponent" | "linearAttenuation" | "quadraticAttenuation" => vec![0.0],
                "spotCutoff" => vec![180.0],
                "spotCosCutoff" => vec![-1.0],
                "constantAttenuation" => vec![1.0],
                _ => return None,
            })
        };
        let material = |field: &str| -> Option<Vec<f32>> {
            let m = effect.front_material.unwrap_or_default();
            Some(match field {
                "emission" => m.emission.to_vec(),
                "ambient" => m.ambient.to_vec(),
                "diffuse" => m.diffuse.to_vec(),
                "specular" => m.specular.to_vec(),
                "shininess" => vec![m.shininess],
                _ => return None,
            })
        };
        match uniform {
            LegacyUniform::NormalMatrix => {
                Some(glam::Mat3::from_mat4(model_view).inverse().transpose().to_cols_array().to_vec())
            }
            LegacyUniform::NormalScale => Some(vec![1.0]),
            LegacyUniform::TextureMatrix => Some(m(Mat4::IDENTITY).repeat(8)),
            LegacyUniform::LightModelAmbient => Some(vec![0.2, 0.2, 0.2, 1.0]),
            LegacyUniform::Light { index, field } => default_light(index, &field),
            LegacyUniform::Material { field } => material(&field),
            LegacyUniform::Matrix(..) => None,
        }
    }

    pub(super) fn semantic(&self, s: Semantic) -> Vec<f32> {
        use crate::effect::semantic::{Clock, Form, Matrix, Wave, CYCLE_PERIOD};
        let v4 = |v: Vec3, w: f32| v.extend(w).to_array().to_vec();
        let world_point = |p: Vec3| v4(self.world.transform_point3(p), 1.0);
        let [w, h] = self.viewport;
        let mouse_ndc = [self.mouse.x / w.max(1.0), self.mouse.y / h.max(1.0)];
        let button = |k: usize| if self.mouse.buttons[k] { 1.0 } else { 0.0 };
        let forward = (self.target - self.eye).normalize_or_zero();
        match s {
            Semantic::Matrix(m, f) => {
                let base = match m {
                    Matrix::View => self.view,
                    Matrix::Projection => self.projection,
                    Matrix::ViewProjection => self.projection * self.view,
                    Matrix::World => self.world,
                    Matrix::WorldView => self.view * self.world,
                    Matrix::WorldViewProjection => self.projection * self.view * self.world,
                };
                let m = match f {
                    Form::Plain => base,
                    Form::Transpose => base.transpose(),
                    Form::Inverse => base.inverse(),
                    Form::InverseTranspose => base.inverse().transpose(),
                };
                m.to_cols_array().to_vec()
            }
            Semantic::Time(clock, wave) => {
                let seconds = self.time.rem_euclid(CYCLE_PERIOD);
                let t = match clock {
                    Clock::Seconds => seconds,
                    Clock::Fraction => seconds / CYCLE_PERIOD,
                    Clock::Angle => seconds / CYCLE_PERIOD * std::f32::consts::TAU,
                };
                match wave {
                    Wave::Value => vec![t],
                    Wave::Cos => vec![t.cos()],
                    Wave::Sin => vec![t.sin()],
                    Wave::Tan => vec![t.tan()],
                    Wave::Packed => vec![t, t.cos(), t.sin(), t.tan()],
                }
            }
            Semantic::TimeCyclePeriod => vec![CYCLE_PERIOD],
            Semantic::Fps => vec![if self.frame_time > 0.0 { 1.0 / self.frame_time } else { 0.0 }],
            Semantic::TimeElapsed => vec![self.frame_time],
            Semantic::ViewportWidth => vec![w],
            Semantic::ViewportHeight => vec![h],
            Semantic::ViewportDimensions => vec![w, h],
            Semantic::ViewportWidthInverse => vec![1.0 / w.max(1.0)],
            Semantic::ViewportHeightInverse => vec![1.0 / h.max(1.0)],
            Semantic::InverseViewportDimensions => vec![1.0 / w.max(1.0), 1.0 / h.max(1.0)],
            Semantic::RandomPerPass(n) => vec![self.random(n, Some(self.pass))],
            Semantic::RandomPerEffect(n) => vec![self.random(n, None)],
            Semantic::PassIndex => vec![self.pass as f32],
            Semantic::LeftMouseButton => vec![button(0)],
            Semantic::MiddleMouseButton => vec![button(1)],
            Semantic::RightMouseButton => vec![button(2)],
            Semantic::MouseButtonsPacked => vec![button(0), button(1), button(2), 0.0],
            Semantic::MouseCoordinateX => vec![self.mouse.x],
            Semantic::MouseCoordinateY => vec![self.mouse.y],
            Semantic::MouseCoordinateXNdc => vec![mouse_ndc[0]],
            Semantic::MouseCoordinateYNdc => vec![mouse_ndc[1]],
            Semantic::MouseCoordsPacked => vec![self.mouse.x, self.mouse.y, mouse_ndc[0], mouse_ndc[1]],
            Semantic::MouseCoordinateXY => vec![self.mouse.x, self.mouse.y],
            Semantic::MouseCoordinateXYNdc => mouse_ndc.to_vec(),
            Semantic::ModelBoundingBoxTopLeftCorner | Semantic::ModelBoundingBoxBottomRightCorner => {
                // The box of the world-placed corners.
                let b = &self.bounds;
                let corners = (0..8).map(|k| {
                    let pick = |bit: u32, lo: f32, hi: f32| if k >> bit & 1 == 0 { lo } else { hi };
                    self.world.transform_point3(Vec3::new(
                        pick(0, b.min.x, b.max.x),
                        pick(1, b.min.y, b.max.y),
                        pick(2, b.min.z, b.max.z),
                    ))
                });
                let (lo, hi) = corners.fold((Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)), |(lo, hi), c| {
                    (lo.min(c), hi.max(c))
                });
                v4(if s == Semantic::ModelBoundingBoxTopLeftCorner { lo } else { hi }, 1.0)
            }
            Semantic::ModelBoundingBoxCenter | Semantic::ModelBoundingSphereCenter => {
                world_point((self.bounds.min + self.bounds.max) * 0.5)
            }
            Semantic::ModelCentroid => world_point(self.bounds.centroid),
            Semantic::ModelBoundingSphereRadius => {
                let scale = self
                    .world
                    .x_axis
                    .truncate()
                    .length()
                    .max(self.world.y_axis.truncate().length())
                    .max(self.world.z_axis.truncate().length());
                vec![self.bounds.radius * scale]
            }
            Semantic::ViewPosition => v4(self.eye, 1.0),
            Semantic::ViewDirection => v4(forward, 0.0),
            Semantic::ViewSideVector => v4(forward.cross(self.up).normalize_or_zero(), 0.0),
            Semantic::ViewUpVector => v4(self.up.normalize_or_zero(), 0.0),
            Semantic::Fov => vec![self.fov_y.to_radians()],
            Semantic::NearClipPlane => vec![self.clip.0],
            Semantic::FarClipPlane => vec![self.clip.1],
            Semantic::LightPosition => v4(self.light, 1.0),
        }
    }
}

/// Sets a uniform array of GL type `gl_type` from its elements' components, in order.
/// Float components as GL ints (rounded: 2.9999 is 3).
fn ints(d: &[f32]) -> Vec<i32> {
    d.iter().map(|x| x.round() as i32).collect()
}

pub(super) unsafe fn set_uniform_array(
    gl: &glow::Context,
    loc: &glow::UniformLocation,
    gl_type: u32,
    d: &[f32],
) {
    match gl_type {
        glow::FLOAT => gl.uniform_1_f32_slice(Some(loc), d),
        glow::FLOAT_VEC2 => gl.uniform_2_f32_slice(Some(loc), d),
        glow::FLOAT_VEC3 => gl.uniform_3_f32_slice(Some(loc), d),
        glow::FLOAT_VEC4 => gl.uniform_4_f32_slice(Some(loc), d),
        glow::INT | glow::BOOL => gl.uniform_1_i32_slice(Some(loc), &ints(d)),
        glow::INT_VEC2 | glow::BOOL_VEC2 => gl.uniform_2_i32_slice(Some(loc), &ints(d)),
        glow::INT_VEC3 | glow::BOOL_VEC3 => gl.uniform_3_i32_slice(Some(loc), &ints(d)),
        glow::INT_VEC4 | glow::BOOL_VEC4 => gl.uniform_4_i32_slice(Some(loc), &ints(d)),
        glow::FLOAT_MAT2 => gl.uniform_matrix_2_f32_slice(Some(loc), false, d),
        glow::FLOAT_MAT3 => gl.uniform_matrix_3_f32_slice(Some(loc), false, d),
        glow::FLOAT_MAT4 => gl.uniform_matrix_4_f32_slice(Some(loc), false, d),
        _ => {}
    }
}

/// Sets a uniform of GL type `gl_type` from float components (truncated to its size).
pub(super) unsafe fn set_uniform(gl: &glow::Context, loc: &glow::UniformLocation, gl_type: u32, d: &[f32]) {
    let at = |i: usize| d.get(i).copied().unwrap_or(0.0);
    match gl_type {
        glow::FLOAT => gl.uniform_1_f32(Some(loc), at(0)),
        glow::FLOAT_VEC2 => gl.uniform_2_f32(Some(loc), at(0), at(1)),
        glow::FLOAT_VEC3 => gl.uniform_3_f32(Some(loc), at(0), at(1), at(2)),
        glow::FLOAT_VEC4 => gl.uniform_4_f32(Some(loc), at(0), at(1), at(2), at(3)),
        glow::INT | glow::BOOL => gl.uniform_1_i32(Some(loc), at(0) as i32),
        glow::INT_VEC2 | glow::BOOL_VEC2 => gl.uniform_2_i32(Some(loc), at(0) as i32, at(1) as i32),
        glow::INT_VEC3 | glow::BOOL_VEC3 => {
            gl.uniform_3_i32(Some(loc), at(0) as i32, at(1) as i32, at(2) as i32)
        }
        glow::INT_VEC4 | glow::BOOL_VEC4 => {
            gl.uniform_4_i32(Some(loc), at(0) as i32, at(1) as i32, at(2) as i32, at(3) as i32)
        }
        glow::FLOAT_MAT4 if d.len() % 16 == 0 && !d.is_empty() => {
            gl.uniform_matrix_4_f32_slice(Some(loc), false, d)
        }
        glow::FLOAT_MAT3 if d.len() == 9 => gl.uniform_matrix_3_f32_slice(Some(loc), false, d),
        glow::FLOAT_MAT2 if d.len() == 4 => gl.uniform_matrix_2_f32_slice(Some(loc), false, d),
        _ => {}
    }
}
