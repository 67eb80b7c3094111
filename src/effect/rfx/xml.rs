//! Reading a workspace's XML: attributes, the variables an effect sees, lights, the saved
//! camera, stream-channel usages.

use std::collections::BTreeMap;

use super::TextureKind;

/// A workspace variable, as RenderMonkey stores it.
#[derive(Debug, Clone)]
pub(super) enum Var {
    /// `values` row by row, `columns` to a row (1 for scalars and vectors).
    Numbers {
        kind: &'static str,
        values: Vec<f32>,
        columns: usize,
        min: Option<f32>,
        max: Option<f32>,
        editable: bool,
        semantic: String,
    },
    Bool {
        value: bool,
        editable: bool,
        semantic: String,
    },
    Texture {
        kind: TextureKind,
        file: String,
    },
    /// A renderable texture (a render target): its size and clear colour.
    Renderable {
        width: u32,
        height: u32,
        /// A floating-point format.
        float: bool,
        /// `USE_VIEWPORT_DIMENSIONS`: the frame's size, times `ratio`.
        viewport: bool,
        ratio: [f32; 2],
        /// What was wrong with its stored size or ratio, and what is used instead.
        notes: Vec<String>,
    },
    /// A light (`RmLightVariable`), as the fixed-function light a light object sets.
    Light(crate::effect::FixedLight),
    /// A material (`RmMaterialVariable`).
    Material(crate::effect::FixedMaterial),
}

pub(super) fn attr_f32(n: roxmltree::Node, key: &str) -> Option<f32> {
    n.attribute(key).and_then(|v| v.trim().parse::<f32>().ok()).filter(|v| v.is_finite())
}

/// The four numbers `KEY_0` … `KEY_3` of `n`, each `default`'s where absent.
pub(super) fn attr_f32x4(n: roxmltree::Node, key: &str, default: [f32; 4]) -> [f32; 4] {
    let mut c = default;
    for (k, v) in c.iter_mut().enumerate() {
        *v = attr_f32(n, &format!("{key}_{k}")).unwrap_or(*v);
    }
    c
}

pub(super) fn is_true(n: roxmltree::Node, key: &str) -> bool {
    n.attribute(key).is_some_and(|v| v.eq_ignore_ascii_case("TRUE"))
}

/// The largest render target side a workspace may ask for (GL 2 drivers' usual limit).
pub(super) const MAX_TARGET_SIZE: u32 = 8192;

/// The variables visible from `effect`: the workspace's, its group's, its own (nearest last).
pub(super) fn variables(effect: roxmltree::Node) -> BTreeMap<String, (Var, roxmltree::NodeId)> {
    let mut scopes: Vec<roxmltree::Node> = effect.ancestors().filter(|n| n.is_element()).collect();
    scopes.reverse();
    let mut vars = BTreeMap::new();
    for scope in scopes {
        for n in scope.children().filter(|n| n.is_element()) {
            let Some(name) = n.attribute("NAME") else { continue };
            let editable = is_true(n, "ARTIST_EDITABLE");
            let semantic = n.attribute("VARIABLE_SEMANTIC").unwrap_or("").to_owned();
            let numbers = |kind: &'static str, values: Vec<f32>, columns: usize| {
                let clamp = is_true(n, "CLAMP");
                let (min, max) = if clamp { (attr_f32(n, "MIN"), attr_f32(n, "MAX")) } else { (None, None) };
                Var::Numbers { kind, values, columns, min, max, editable, semantic: semantic.clone() }
            };
            let indexed = |count: usize| {
                (0..count).map(|k| attr_f32(n, &format!("VALUE_{k}")).unwrap_or(0.0)).collect()
            };
            let var = match n.tag_name().name() {
                "RmFloatVariable" => numbers("float", vec![attr_f32(n, "VALUE").unwrap_or(0.0)], 1),
                "RmIntegerVariable" => numbers("int", vec![attr_f32(n, "VALUE").unwrap_or(0.0)], 1),
                "RmBooleanVariable" => {
                    Var::Bool { value: is_true(n, "VALUE"), editable, semantic: semantic.clone() }
                }
                "RmVectorVariable" => numbers("vector", indexed(4), 1),
                "RmColorVariable" => numbers("color", indexed(4), 1),
                // Stored row by row.
                "RmMatrixVariable" => numbers("matrix", indexed(16), 4),
                "RmDynamicVariable" => {
                    let mut values: Vec<(usize, usize, f32)> = n
                        .descendants()
                        .filter(|v| v.has_tag_name("RmDynamicVariableValue"))
                        .map(|v| {
                            let at = |k| v.attribute(k).and_then(|x| x.parse().ok()).unwrap_or(0);
                            (at("ROW_INDEX"), at("COLUMN_INDEX"), attr_f32(v, "VALUE").unwrap_or(0.0))
                        })
                        .collect();
                    values.sort_by_key(|(r, c, _)| (*r, *c));
                    let columns = n.attribute("COLUMNS").and_then(|c| c.parse().ok()).unwrap_or(1).max(1);
                    numbers("vector", values.into_iter().map(|(_, _, v)| v).collect(), columns)
                }
                "Rm2DTextureVariable" => Var::Texture {
                    kind: TextureKind::Flat,
                    file: n.attribute("FILE_NAME").unwrap_or("").to_owned(),
                },
                "RmCubemapVariable" => Var::Texture {
                    kind: TextureKind::Cube,
                    file: n.attribute("FILE_NAME").unwrap_or("").to_owned(),
                },
                "Rm3DTextureVariable" => Var::Texture {
                    kind: TextureKind::Volume,
                    file: n.attribute("FILE_NAME").unwrap_or("").to_owned(),
                },
                "RmLightVariable" => Var::Light(light(n)),
                "RmMaterialVariable" => {
                    let four = |key: &str, default| attr_f32x4(n, key, default);
                    let d = crate::effect::FixedMaterial::default();
                    Var::Material(crate::effect::FixedMaterial {
                        ambient: four("AMBIENT", d.ambient),
                        diffuse: four("DIFFUSE", d.diffuse),
                        specular: four("SPECULAR", d.specular),
                        emission: four("EMISSIVE", d.emission),
                        shininess: attr_f32(n, "SPECULAR_POWER").unwrap_or(0.0).clamp(0.0, 128.0),
                    })
                }
                "RmRenderableTexture" => {
                    let mut notes = Vec::new();
                    let mut size = |k: &str| {
                        let stored = n.attribute(k)?.trim();
                        match stored.parse::<u32>() {
                            Ok(v) if (1..=MAX_TARGET_SIZE).contains(&v) => Some(v),
                            _ => {
                                notes.push(format!(
                                    "{k} = `{stored}` is no size from 1 to {MAX_TARGET_SIZE}: 512 is used"
                                ));
                                None
                            }
                        }
                    };
                    let (width, height) = (size("WIDTH").unwrap_or(512), size("HEIGHT").unwrap_or(512));
                    // Direct3D format numbers: the floating-point ones (16- and 32-bit
                    // R, RG, RGBA: 111–116) become RGBA32F targets.
                    let format =
                        n.attribute("FORMAT").and_then(|v| v.trim().parse::<u32>().ok()).unwrap_or(21);
                    let viewport = is_true(n, "USE_VIEWPORT_DIMENSIONS");
                    let mut ratio = |k: &str| {
                        let Some(stored) = n.attribute(k) else { return 1.0 };
                        match stored.trim().parse::<f32>() {
                            Ok(r) if (1.0 / 64.0..=4.0).contains(&r) => r,
                            _ => {
                                if viewport {
                                    notes.push(format!(
                                        "{k} = `{}` is no ratio from 1/64 to 4 of the frame: 1 is used",
                                        stored.trim()
                                    ));
                                }
                                1.0
                            }
                        }
                    };
                    let ratio = [ratio("WIDTH_RATIO"), ratio("HEIGHT_RATIO")];
                    Var::Renderable {
                        width,
                        height,
                        float: (111..=116).contains(&format),
                        viewport,
                        ratio,
                        notes,
                    }
                }
                _ => continue,
            };
            vars.insert(name.to_owned(), (var, n.id()));
        }
    }
    vars
}

/// A light variable as the fixed-function light OpenGL would hold: Direct3D-style types
/// (a directional light's `DIRECTION` is where the light travels: OpenGL's position is
/// towards the light, w = 0), the spotlight's outer cone `SPOTLIGHT_PHI` (radians, the whole
/// angle) as the cutoff half-angle in degrees, `FALLOFF` as the spot exponent.
pub(super) fn light(n: roxmltree::Node) -> crate::effect::FixedLight {
    let d = crate::effect::FixedLight::default();
    let four = |key: &str, default| attr_f32x4(n, key, default);
    let three = |key: &str| [0, 1, 2].map(|k| attr_f32(n, &format!("{key}_{k}")).unwrap_or(0.0));
    let (position, direction) = (three("POSITION"), three("DIRECTION"));
    let kind = n.attribute("LIGHT_TYPE").unwrap_or("POSITIONAL").trim().to_ascii_uppercase();
    let attenuation = three("ATTENUATION");
    let mut l = crate::effect::FixedLight {
        ambient: four("AMBIENT", d.ambient),
        diffuse: four("DIFFUSE", d.diffuse),
        specular: four("SPECULAR", d.specular),
        position: [position[0], position[1], position[2], 1.0],
        attenuation: if attenuation.iter().all(|a| *a == 0.0) { d.attenuation } else { attenuation },
        ..d
    };
    match kind.as_str() {
        "DIRECTIONAL" => l.position = [-direction[0], -direction[1], -direction[2], 0.0],
        "SPOTLIGHT" => {
            l.spot_direction = direction;
            let phi = attr_f32(n, "SPOTLIGHT_PHI").unwrap_or(std::f32::consts::PI);
            l.spot_cutoff = (phi.to_degrees() * 0.5).clamp(0.0, 90.0);
            l.spot_exponent = attr_f32(n, "FALLOFF").unwrap_or(0.0).clamp(0.0, 128.0);
        }
        _ => {}
    }
    l
}

/// The direction (yaw, pitch in degrees, as `render::Camera` takes them) of the camera the
/// effect's last pass refers to (`RmCameraReference`), or of the one camera in its scope:
/// from the `LOOK_AT_VECTOR` to the `CAMERA_POSITION`. The distance is not taken (our
/// models are not RenderMonkey's size: the framing fits the model), nor the roll.
pub(super) fn camera_direction(effect: roxmltree::Node) -> Option<[f32; 2]> {
    let reference_node = effect.descendants().rfind(|n| n.has_tag_name("RmCameraReference"));
    // USE_ACTIVE_CAMERA: the pass follows whatever camera the viewer has.
    if reference_node.is_some_and(|n| is_true(n, "USE_ACTIVE_CAMERA")) {
        return None;
    }
    let reference = reference_node.and_then(|n| n.attribute("NAME"));
    let cameras: Vec<roxmltree::Node> =
        effect.ancestors().flat_map(|a| a.children()).filter(|n| n.has_tag_name("RmCamera")).collect();
    let camera = match reference {
        Some(r) => cameras.iter().find(|c| c.attribute("NAME") == Some(r)),
        None if cameras.len() == 1 => cameras.first(),
        None => None,
    }?;
    let v = |k: &str| attr_f32(*camera, k);
    let eye = glam::Vec3::new(v("CAMERA_POSITION_X")?, v("CAMERA_POSITION_Y")?, v("CAMERA_POSITION_Z")?);
    let at = glam::Vec3::new(
        v("LOOK_AT_VECTOR_X").unwrap_or(0.0),
        v("LOOK_AT_VECTOR_Y").unwrap_or(0.0),
        v("LOOK_AT_VECTOR_Z").unwrap_or(0.0),
    );
    let d = (eye - at).try_normalize()?;
    let pitch = d.y.clamp(-1.0, 1.0).asin().to_degrees().clamp(-89.0, 89.0);
    let yaw = d.x.atan2(d.z).to_degrees();
    Some([(yaw * 10.0).round() / 10.0, (pitch * 10.0).round() / 10.0])
}

/// Our stream for a RenderMonkey stream-channel usage (Direct3D's declaration usage codes).
pub(super) fn stream_for(usage: &str) -> Option<&'static str> {
    Some(match usage {
        "0" => "position",
        "3" => "normal",
        "5" => "texcoord0",
        "6" => "tangent",
        "7" => "binormal",
        "10" => "color",
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_saved_camera_gives_the_direction_the_render_camera_looks_from() {
        let xml = r#"<RmEffectWorkspace><RmCamera NAME="Camera" CAMERA_POSITION_X="66.575729" CAMERA_POSITION_Y="-7.957662" CAMERA_POSITION_Z="188.425705" LOOK_AT_VECTOR_X="0" LOOK_AT_VECTOR_Y="0" LOOK_AT_VECTOR_Z="0"/><RmOpenGLEffect><RmGLPass><RmCameraReference NAME="Camera"/></RmGLPass></RmOpenGLEffect></RmEffectWorkspace>"#;
        let doc = roxmltree::Document::parse(xml).unwrap();
        let effect = doc.descendants().find(|n| n.has_tag_name("RmOpenGLEffect")).unwrap();
        let [yaw, pitch] = camera_direction(effect).unwrap();
        let camera = crate::render::Camera { yaw, pitch, ..Default::default() };
        let want = glam::Vec3::new(66.575_73, -7.957_662, 188.425_7).normalize();
        assert!(camera.eye().normalize().distance(want) < 0.003, "{yaw} {pitch}: {}", camera.eye());
        // No reference and two cameras: none is guessed.
        let two = xml.replace("<RmGLPass><RmCameraReference NAME=\"Camera\"/></RmGLPass>", "").replace("</RmOpenGLEffect>", "</RmOpenGLEffect><RmCamera NAME=\"Other\" CAMERA_POSITION_X=\"1\" CAMERA_POSITION_Y=\"0\" CAMERA_POSITION_Z=\"0\"/>");
        let doc = roxmltree::Document::parse(&two).unwrap();
        let effect = doc.descendants().find(|n| n.has_tag_name("RmOpenGLEffect")).unwrap();
        assert_eq!(camera_direction(effect), None);
    }
}
