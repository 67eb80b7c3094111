//! A technique written as a RenderMonkey 1.82 workspace.

use super::states;

/// XML text with `&`, `<`, `>` and `"` escaped (attribute values).
pub(super) fn xml(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// The RenderMonkey name of one of our built-in models.
pub(super) fn model_file(model: &str) -> String {
    match model {
        "sphere" => "Sphere.3ds".into(),
        "teapot" => "Teapot.3ds".into(),
        "torus" => "Torus.3ds".into(),
        "cube" => "Cube.x".into(),
        "plane" => "Plane.3ds".into(),
        other => other.replace('/', "\\"),
    }
}

/// `effect` as a RenderMonkey 1.82 workspace (the format the thesis used): one OpenGL
/// effect with its variables (semantics as RenderMonkey's, relieflab's own `LightPosition`
/// as a vector holding `light`), its passes' shaders and their textures, named by `textures`
/// (uniform → the image file written beside the workspace), a stream map of RenderMonkey's
/// stream names and the model by RenderMonkey's name. [`read`] of the result gives the
/// effect back.
pub fn export(
    effect: &crate::effect::Effect,
    textures: &[(String, String)],
    light: [f32; 3],
) -> Result<String, String> {
    use crate::effect::{Semantic, Value, ValueType, VariableKind};
    let mut x = String::new();
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\" standalone=\"yes\"?>\n");
    x.push_str(&format!(
        "<!-- Written by relieflab from {}: {} (thesis §{}). -->\n",
        xml(&effect.source.display().to_string()),
        xml(&effect.name),
        xml(&effect.section)
    ));
    x.push_str("<RENDER_MONKEY>\n <RmEffectWorkspace NAME=\"Effect Workspace\" API=\"\" XML_VERSION=\"RenderMonkey 1.82\">\n");
    x.push_str(" <RmEffectGroup NAME=\"relieflab\" API=\"\">\n");
    x.push_str(&format!("  <RmOpenGLEffect NAME=\"{}\" API=\"OpenGL\">\n", xml(&effect.name)));
    for v in &effect.variables {
        let name = xml(&v.name);
        match &v.kind {
            VariableKind::Predefined(Semantic::LightPosition) => x.push_str(&format!(
                "   <RmVectorVariable NAME=\"{name}\" API=\"\" ARTIST_EDITABLE=\"TRUE\" VARIABLE_SEMANTIC=\"\" VALUE_0=\"{}\" VALUE_1=\"{}\" VALUE_2=\"{}\" VALUE_3=\"1.000000\"/>\n",
                light[0], light[1], light[2]
            )),
            VariableKind::Predefined(s) => {
                let tag = match s.shape() {
                    crate::effect::semantic::Shape::Scalar => "RmFloatVariable",
                    crate::effect::semantic::Shape::Vector(_) => "RmVectorVariable",
                    crate::effect::semantic::Shape::Mat4 => "RmMatrixVariable",
                };
                x.push_str(&format!(
                    "   <{tag} NAME=\"{name}\" API=\"\" ARTIST_EDITABLE=\"FALSE\" VARIABLE_SEMANTIC=\"{}\"/>\n",
                    s.name()
                ));
            }
            // RenderMonkey has no array variables: an array left to its initialiser is
            // left in the workspace too; one the manifest sets cannot travel.
            VariableKind::Array { values: None, .. } => {}
            VariableKind::Array { values: Some(_), .. } => {
                return Err(format!(
                    "variable `{}` sets a uniform array, which RenderMonkey has no variable for",
                    v.name
                ))
            }
            VariableKind::Editable(e) => {
                let range = |v: &Option<Value>| v.as_ref().map(|v| v.as_f32());
                let clamp = match (range(&e.min), range(&e.max)) {
                    (Some(lo), Some(hi)) if e.ty == ValueType::Float || e.ty == ValueType::Int => {
                        format!(" MIN=\"{lo}\" MAX=\"{hi}\" CLAMP=\"TRUE\"")
                    }
                    _ => String::new(),
                };
                let c = e.default.components();
                let indexed = |count: usize| {
                    (0..count).map(|k| format!(" VALUE_{k}=\"{}\"", c.get(k).copied().unwrap_or(0.0))).collect::<String>()
                };
                let editable = "ARTIST_EDITABLE=\"TRUE\" VARIABLE_SEMANTIC=\"\"";
                x.push_str(&match (e.ty, &e.default) {
                    (ValueType::Float, _) => format!("   <RmFloatVariable NAME=\"{name}\" API=\"\" {editable} VALUE=\"{}\"{clamp}/>\n", c[0]),
                    (ValueType::Int, _) => format!("   <RmIntegerVariable NAME=\"{name}\" API=\"\" {editable} VALUE=\"{}\"{clamp}/>\n", c[0] as i64),
                    (ValueType::Bool, Value::Bool(b)) => format!(
                        "   <RmBooleanVariable NAME=\"{name}\" API=\"\" {editable} VALUE=\"{}\"/>\n",
                        if *b { "TRUE" } else { "FALSE" }
                    ),
                    (ValueType::Color, _) => format!("   <RmColorVariable NAME=\"{name}\" API=\"\" {editable}{}/>\n", indexed(4)),
                    (ValueType::Mat2 | ValueType::Mat3 | ValueType::Mat4, _) => {
                        // Row by row, as RenderMonkey stores matrices.
                        let n = (c.len() as f64).sqrt() as usize;
                        let values: Vec<String> =
                            (0..16).map(|k| if k / 4 < n && k % 4 < n { c[(k % 4) * n + k / 4].to_string() } else { "0".into() }).collect();
                        let list: String = values.iter().enumerate().map(|(k, v)| format!(" VALUE_{k}=\"{v}\"")).collect();
                        format!("   <RmMatrixVariable NAME=\"{name}\" API=\"\" {editable}{list}/>\n")
                    }
                    _ => format!("   <RmVectorVariable NAME=\"{name}\" API=\"\" {editable}{}/>\n", indexed(4)),
                });
            }
        }
    }
    for (uniform, file) in textures {
        x.push_str(&format!(
            "   <Rm2DTextureVariable NAME=\"{}\" API=\"\" ARTIST_EDITABLE=\"FALSE\" VARIABLE_SEMANTIC=\"\" FILE_NAME=\"{}\" ORIGIN=\"0\"/>\n",
            xml(&format!("{uniform}_texture")),
            xml(file)
        ));
    }
    x.push_str("   <RmStreamMap NAME=\"Stream Mapping\" API=\"\">\n    <RmStream NAME=\"Stream\" API=\"\" STRIDE=\"56\">\n");
    for (k, (stream, usage, size)) in [
        ("rm_Vertex", 0, 12),
        ("rm_Normal", 3, 12),
        ("rm_TexCoord0", 5, 8),
        ("rm_Tangent", 6, 12),
        ("rm_Binormal", 7, 12),
    ]
    .iter()
    .enumerate()
    {
        x.push_str(&format!(
            "     <RmStreamChannel NAME=\"Channel_{k}\" API=\"\" DATA_SIZE=\"{size}\" DATA_TYPE=\"2\" REGISTER=\"0\" USAGE=\"{usage}\" USAGE_INDEX=\"0\" ATTRIBUTE_NAME=\"{stream}\"/>\n"
        ));
    }
    x.push_str("    </RmStream>\n   </RmStreamMap>\n");
    x.push_str(&format!(
        "   <RmModelData NAME=\"Model\" API=\"\" FILE_NAME=\"{}\" ORIENTATION=\"0\"/>\n",
        xml(&model_file(&effect.model))
    ));
    if let Some([yaw, pitch]) = effect.camera {
        // The direction, at RenderMonkey's usual 200 units from the origin.
        let (y, p) = (yaw.to_radians(), pitch.to_radians());
        let eye = glam::Vec3::new(p.cos() * y.sin(), p.sin(), p.cos() * y.cos()) * 200.0;
        x.push_str(&format!(
            "   <RmCamera NAME=\"Camera\" API=\"\" CAMERA_POSITION_X=\"{}\" CAMERA_POSITION_Y=\"{}\" CAMERA_POSITION_Z=\"{}\" LOOK_AT_VECTOR_X=\"0\" LOOK_AT_VECTOR_Y=\"0\" LOOK_AT_VECTOR_Z=\"0\" UP_VECTOR_X=\"0\" UP_VECTOR_Y=\"1\" UP_VECTOR_Z=\"0\" FOV=\"45\" NEAR_CLIP_PLANE=\"1\" FAR_CLIP_PLANE=\"1000\"/>\n",
            eye.x, eye.y, eye.z
        ));
    }
    for (k, pass) in effect.passes.iter().enumerate() {
        x.push_str(&format!(
            "   <RmGLPass NAME=\"{}\" API=\"OpenGL\" PASS_INDEX=\"{k}\" ENABLED=\"TRUE\">\n",
            xml(&pass.name)
        ));
        x.push_str("    <RmModelReference NAME=\"Model\" API=\"\"/>\n    <RmStreamMapReference NAME=\"Stream Mapping\" API=\"\"/>\n");
        if effect.camera.is_some() {
            x.push_str("    <RmCameraReference NAME=\"Camera\" API=\"\"/>\n");
        }
        // The render states, as RenderMonkey (and [`read`]) reads them.
        x.push_str(&format!("    {}\n", states::write_render_states(&pass.states)));
        for (source, fragment) in [(&pass.vertex, false), (&pass.fragment, true)] {
            if source.text.contains("]]>") {
                return Err(format!("{}: holds `]]>`, which a CDATA section cannot", source.path.display()));
            }
            x.push_str(&format!(
                "    <RmGLShader NAME=\"{}\" API=\"OpenGL\" PIXEL_SHADER=\"{}\"><RmShaderCode TYPE=\"TEXT\"><![CDATA[{}]]></RmShaderCode></RmGLShader>\n",
                if fragment { "Fragment Program" } else { "Vertex Program" },
                if fragment { "TRUE" } else { "FALSE" },
                source.text
            ));
        }
        for binding in &pass.textures {
            x.push_str(&format!(
                "    <RmTextureObject NAME=\"{}\" API=\"OpenGL\" STATE_INDEX=\"0\"><RmTextureReference NAME=\"{}\" API=\"\"/>{}</RmTextureObject>\n",
                xml(&binding.uniform),
                xml(&format!("{}_texture", binding.uniform)),
                states::write_sampler_states(&binding.sampler)
            ));
        }
        x.push_str("   </RmGLPass>\n");
    }
    x.push_str("  </RmOpenGLEffect>\n </RmEffectGroup>\n </RmEffectWorkspace>\n</RENDER_MONKEY>\n");
    Ok(x)
}
