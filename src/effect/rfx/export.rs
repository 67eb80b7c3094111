//! A technique written as a RenderMonkey 1.82 workspace, with quick-xml (which escapes
//! every attribute and name; shader code goes in CDATA sections).

use quick_xml::events::{BytesCData, BytesDecl, BytesEnd, BytesStart, BytesText, Event};

use super::states::{self, StateOut};
use crate::effect::{Effect, Semantic, Value, ValueType, Variable, VariableKind};

/// Why a technique cannot be written as a workspace.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    #[error("variable `{0}` sets a uniform array, which RenderMonkey has no variable for")]
    Array(String),
    #[error("{0}: holds `]]>`, which a CDATA section cannot")]
    Cdata(String),
    #[error("cannot write the workspace's XML: {0}")]
    Xml(String),
}

/// The RenderMonkey name of one of our built-in models.
fn model_file(model: &str) -> String {
    match model {
        "sphere" => "Sphere.3ds".into(),
        "teapot" => "Teapot.3ds".into(),
        "torus" => "Torus.3ds".into(),
        "cube" => "Cube.x".into(),
        "plane" => "Plane.3ds".into(),
        other => other.replace('/', "\\"),
    }
}

/// The XML being written: elements with attributes, indented by one space a level.
struct Xml {
    writer: quick_xml::Writer<Vec<u8>>,
}

impl Xml {
    fn new() -> Xml {
        Xml { writer: quick_xml::Writer::new_with_indent(Vec::new(), b' ', 1) }
    }

    fn event(&mut self, event: Event) -> Result<(), ExportError> {
        self.writer.write_event(event).map_err(|e| ExportError::Xml(e.to_string()))
    }

    fn start<'a>(tag: &'a str, attributes: &[(&str, &str)]) -> BytesStart<'a> {
        let mut start = BytesStart::new(tag);
        start.extend_attributes(attributes.iter().copied());
        start
    }

    /// `<tag a="…"/>`.
    fn empty(&mut self, tag: &str, attributes: &[(&str, &str)]) -> Result<(), ExportError> {
        self.event(Event::Empty(Self::start(tag, attributes)))
    }

    /// `<tag a="…">`, closed by [`Xml::close`].
    fn open(&mut self, tag: &str, attributes: &[(&str, &str)]) -> Result<(), ExportError> {
        self.event(Event::Start(Self::start(tag, attributes)))
    }

    fn close(&mut self, tag: &str) -> Result<(), ExportError> {
        self.event(Event::End(BytesEnd::new(tag)))
    }

    /// `states` as `RmState` elements of `usage`.
    fn states(&mut self, states: &[StateOut], usage: &str) -> Result<(), ExportError> {
        for s in states {
            let id = s.state.to_string();
            let attributes =
                [("NAME", s.name), ("API", "OpenGL"), ("STATE", &id), ("VALUE", &s.value), ("USAGE", usage)];
            self.empty("RmState", &attributes)?;
        }
        Ok(())
    }

    fn finish(self) -> String {
        String::from_utf8_lossy(&self.writer.into_inner()).into_owned() + "\n"
    }
}

/// `effect` as a RenderMonkey 1.82 workspace (the format the thesis used): one OpenGL
/// effect with its variables (semantics as RenderMonkey's, relieflab's own `LightPosition`
/// as a vector holding `light`), its passes' shaders and their textures, named by `textures`
/// (uniform → the image file written beside the workspace), a stream map of RenderMonkey's
/// stream names and the model by RenderMonkey's name. [`super::read`] of the result gives
/// the effect back.
pub fn export(
    effect: &Effect,
    textures: &[(String, String)],
    light: [f32; 3],
) -> Result<String, ExportError> {
    let mut x = Xml::new();
    x.event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), Some("yes"))))?;
    let note = format!(
        " Written by relieflab from {}: {} (thesis §{}). ",
        effect.source.display(),
        effect.name,
        effect.section
    );
    x.event(Event::Comment(BytesText::new(&note.replace("--", "- -"))))?;
    x.open("RENDER_MONKEY", &[])?;
    x.open(
        "RmEffectWorkspace",
        &[("NAME", "Effect Workspace"), ("API", ""), ("XML_VERSION", "RenderMonkey 1.82")],
    )?;
    x.open("RmEffectGroup", &[("NAME", "relieflab"), ("API", "")])?;
    x.open("RmOpenGLEffect", &[("NAME", &effect.name), ("API", "OpenGL")])?;
    for v in &effect.variables {
        variable(&mut x, v, light)?;
    }
    for (uniform, file) in textures {
        let name = format!("{uniform}_texture");
        let attributes = [
            ("NAME", name.as_str()),
            ("API", ""),
            ("ARTIST_EDITABLE", "FALSE"),
            ("VARIABLE_SEMANTIC", ""),
            ("FILE_NAME", file),
            ("ORIGIN", "0"),
        ];
        x.empty("Rm2DTextureVariable", &attributes)?;
    }
    stream_map(&mut x)?;
    let model = model_file(&effect.model);
    x.empty("RmModelData", &[("NAME", "Model"), ("API", ""), ("FILE_NAME", &model), ("ORIENTATION", "0")])?;
    if let Some([yaw, pitch]) = effect.camera {
        camera(&mut x, yaw, pitch)?;
    }
    for (k, pass) in effect.passes.iter().enumerate() {
        let index = k.to_string();
        x.open(
            "RmGLPass",
            &[("NAME", &pass.name), ("API", "OpenGL"), ("PASS_INDEX", &index), ("ENABLED", "TRUE")],
        )?;
        x.empty("RmModelReference", &[("NAME", "Model"), ("API", "")])?;
        x.empty("RmStreamMapReference", &[("NAME", "Stream Mapping"), ("API", "")])?;
        if effect.camera.is_some() {
            x.empty("RmCameraReference", &[("NAME", "Camera"), ("API", "")])?;
        }
        // The render states, as RenderMonkey (and `read`) reads them.
        x.open("RmRenderStateBlock", &[("NAME", "Render State Block"), ("API", "OpenGL")])?;
        x.states(&states::write_render_states(&pass.states), "RENDER_STATE")?;
        x.close("RmRenderStateBlock")?;
        for (source, fragment) in [(&pass.vertex, false), (&pass.fragment, true)] {
            if source.text.contains("]]>") {
                return Err(ExportError::Cdata(source.path.display().to_string()));
            }
            let name = if fragment { "Fragment Program" } else { "Vertex Program" };
            let pixel = if fragment { "TRUE" } else { "FALSE" };
            x.open("RmGLShader", &[("NAME", name), ("API", "OpenGL"), ("PIXEL_SHADER", pixel)])?;
            x.open("RmShaderCode", &[("TYPE", "TEXT")])?;
            x.event(Event::CData(BytesCData::new(source.text.as_str())))?;
            x.close("RmShaderCode")?;
            x.close("RmGLShader")?;
        }
        for binding in &pass.textures {
            let reference = format!("{}_texture", binding.uniform);
            x.open(
                "RmTextureObject",
                &[("NAME", &binding.uniform), ("API", "OpenGL"), ("STATE_INDEX", "0")],
            )?;
            x.empty("RmTextureReference", &[("NAME", &reference), ("API", "")])?;
            x.states(&states::write_sampler_states(&binding.sampler), "SAMPLER_STATE")?;
            x.close("RmTextureObject")?;
        }
        x.close("RmGLPass")?;
    }
    for tag in ["RmOpenGLEffect", "RmEffectGroup", "RmEffectWorkspace", "RENDER_MONKEY"] {
        x.close(tag)?;
    }
    Ok(x.finish())
}

/// One variable as RenderMonkey's variable of its kind.
fn variable(x: &mut Xml, v: &Variable, light: [f32; 3]) -> Result<(), ExportError> {
    let name = v.name.as_str();
    let numbered = |values: &[f32]| -> Vec<(String, String)> {
        values.iter().enumerate().map(|(k, v)| (format!("VALUE_{k}"), v.to_string())).collect()
    };
    let (tag, editable, semantic, extra): (&str, &str, &str, Vec<(String, String)>) = match &v.kind {
        VariableKind::Predefined(Semantic::LightPosition) => {
            ("RmVectorVariable", "TRUE", "", numbered(&[light[0], light[1], light[2], 1.0]))
        }
        VariableKind::Predefined(s) => {
            let tag = match s.shape() {
                crate::effect::semantic::Shape::Scalar => "RmFloatVariable",
                crate::effect::semantic::Shape::Vector(_) => "RmVectorVariable",
                crate::effect::semantic::Shape::Mat4 => "RmMatrixVariable",
            };
            (tag, "FALSE", s.name(), Vec::new())
        }
        // RenderMonkey has no array variables: an array left to its initialiser is left in
        // the workspace too; one the manifest sets cannot travel.
        VariableKind::Array { values: None, .. } => return Ok(()),
        VariableKind::Array { values: Some(_), .. } => return Err(ExportError::Array(v.name.clone())),
        VariableKind::Editable(e) => {
            let c = e.default.components();
            let four =
                |c: &[f32]| numbered(&(0..4).map(|k| c.get(k).copied().unwrap_or(0.0)).collect::<Vec<_>>());
            let (tag, values) = match (e.ty, &e.default) {
                (ValueType::Float, _) => ("RmFloatVariable", vec![("VALUE".to_owned(), c[0].to_string())]),
                (ValueType::Int, _) => {
                    ("RmIntegerVariable", vec![("VALUE".to_owned(), (c[0] as i64).to_string())])
                }
                (ValueType::Bool, Value::Bool(b)) => (
                    "RmBooleanVariable",
                    vec![("VALUE".to_owned(), if *b { "TRUE" } else { "FALSE" }.to_owned())],
                ),
                (ValueType::Color, _) => ("RmColorVariable", four(&c)),
                (ValueType::Mat2 | ValueType::Mat3 | ValueType::Mat4, _) => {
                    // Row by row, as RenderMonkey stores matrices.
                    let n = (c.len() as f64).sqrt() as usize;
                    let rows: Vec<f32> = (0..16)
                        .map(|k| if k / 4 < n && k % 4 < n { c[(k % 4) * n + k / 4] } else { 0.0 })
                        .collect();
                    ("RmMatrixVariable", numbered(&rows))
                }
                _ => ("RmVectorVariable", four(&c)),
            };
            let mut values = values;
            let range = |v: &Option<Value>| v.as_ref().map(|v| v.as_f32());
            if let (Some(lo), Some(hi), true) =
                (range(&e.min), range(&e.max), matches!(e.ty, ValueType::Float | ValueType::Int))
            {
                values.extend([
                    ("MIN".into(), lo.to_string()),
                    ("MAX".into(), hi.to_string()),
                    ("CLAMP".into(), "TRUE".into()),
                ]);
            }
            (tag, "TRUE", "", values)
        }
    };
    let mut attributes: Vec<(&str, &str)> =
        vec![("NAME", name), ("API", ""), ("ARTIST_EDITABLE", editable), ("VARIABLE_SEMANTIC", semantic)];
    attributes.extend(extra.iter().map(|(k, v)| (k.as_str(), v.as_str())));
    x.empty(tag, &attributes)
}

/// The stream map of RenderMonkey's stream names.
fn stream_map(x: &mut Xml) -> Result<(), ExportError> {
    x.open("RmStreamMap", &[("NAME", "Stream Mapping"), ("API", "")])?;
    x.open("RmStream", &[("NAME", "Stream"), ("API", ""), ("STRIDE", "56")])?;
    let channels = [
        ("rm_Vertex", 0, 12),
        ("rm_Normal", 3, 12),
        ("rm_TexCoord0", 5, 8),
        ("rm_Tangent", 6, 12),
        ("rm_Binormal", 7, 12),
    ];
    for (k, (stream, usage, size)) in channels.iter().enumerate() {
        let (name, size, usage) = (format!("Channel_{k}"), size.to_string(), usage.to_string());
        let attributes = [
            ("NAME", name.as_str()),
            ("API", ""),
            ("DATA_SIZE", &size),
            ("DATA_TYPE", "2"),
            ("REGISTER", "0"),
            ("USAGE", &usage),
            ("USAGE_INDEX", "0"),
            ("ATTRIBUTE_NAME", stream),
        ];
        x.empty("RmStreamChannel", &attributes)?;
    }
    x.close("RmStream")?;
    x.close("RmStreamMap")
}

/// The technique's direction of view as a camera at RenderMonkey's usual 200 units.
fn camera(x: &mut Xml, yaw: f32, pitch: f32) -> Result<(), ExportError> {
    let (y, p) = (yaw.to_radians(), pitch.to_radians());
    let eye = glam::Vec3::new(p.cos() * y.sin(), p.sin(), p.cos() * y.cos()) * 200.0;
    let [ex, ey, ez] = [eye.x, eye.y, eye.z].map(|v| v.to_string());
    let attributes = [
        ("NAME", "Camera"),
        ("API", ""),
        ("CAMERA_POSITION_X", ex.as_str()),
        ("CAMERA_POSITION_Y", &ey),
        ("CAMERA_POSITION_Z", &ez),
        ("LOOK_AT_VECTOR_X", "0"),
        ("LOOK_AT_VECTOR_Y", "0"),
        ("LOOK_AT_VECTOR_Z", "0"),
        ("UP_VECTOR_X", "0"),
        ("UP_VECTOR_Y", "1"),
        ("UP_VECTOR_Z", "0"),
        ("FOV", "45"),
        ("NEAR_CLIP_PLANE", "1"),
        ("FAR_CLIP_PLANE", "1000"),
    ];
    x.empty("RmCamera", &attributes)
}
