//! A technique written as a RenderMonkey 1.82 workspace, with quick-xml (which escapes
//! every attribute and name; shader code goes in CDATA sections).

use quick_xml::events::{BytesCData, BytesDecl, BytesEnd, BytesStart, BytesText, Event};

use super::states::{self, StateOut};
use crate::effect::{Effect, Semantic, TextureSource, Value, ValueType, Variable, VariableKind};

/// Why a technique cannot be written as a workspace.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    #[error("{0}: holds `]]>`, which a CDATA section cannot")]
    Cdata(String),
    #[error("sampler `{0}` has no file to write: its texture cannot travel in a workspace")]
    Texture(String),
    #[error("cannot write the workspace's XML: {0}")]
    Xml(String),
}

/// `text` without the characters XML 1.0 cannot hold (NUL, other C0 controls but tab, line
/// feed and carriage return; U+FFFE, U+FFFF).
fn xml_text(text: &str) -> String {
    text.chars()
        .filter(|c| (*c as u32) >= 0x20 || matches!(c, '\t' | '\n' | '\r'))
        .filter(|c| !matches!(c, '\u{FFFE}' | '\u{FFFF}'))
        .collect()
}

/// `text` as a comment's content: no `--` anywhere and no `-` at its end (XML forbids both).
fn comment_text(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in xml_text(text).chars() {
        if c == '-' && out.ends_with('-') {
            out.push(' ');
        }
        out.push(c);
    }
    if out.ends_with('-') {
        out.push(' ');
    }
    out
}

/// The RenderMonkey model of one of our built-in models, where it has one (the wall it has
/// not: it travels as a file).
pub fn rendermonkey_model(model: &str) -> Option<&'static str> {
    Some(match model {
        "sphere" => "Sphere.3ds",
        "teapot" => "Teapot.3ds",
        "torus" => "Torus.3ds",
        "cube" => "Cube.x",
        "plane" => "Plane.3ds",
        _ => return None,
    })
}

/// The RenderMonkey name of a model: its own for the built-ins it has, else the path.
fn model_file(model: &str) -> String {
    rendermonkey_model(model).map(str::to_owned).unwrap_or_else(|| model.replace('/', "\\"))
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

    /// An element's start; attribute values lose what XML 1.0 cannot hold even escaped
    /// (NUL and the other control characters but tab and line breaks).
    fn start<'a>(tag: &'a str, attributes: &[(&str, &str)]) -> BytesStart<'a> {
        let mut start = BytesStart::new(tag);
        for (key, value) in attributes {
            start.push_attribute((*key, xml_text(value).as_str()));
        }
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

/// The files a workspace refers to, written beside it by the caller.
#[derive(Debug, Clone, Default)]
pub struct Media {
    /// Texture variable (a [`TextureVariable::name`]) → image file: a PNG for a 2D texture,
    /// a DDS for a cube map.
    pub textures: Vec<(String, String)>,
    /// Model name (as the manifest gives it) → file, for models that are no built-in.
    pub models: Vec<(String, String)>,
}

/// `effect` as a RenderMonkey 1.82 workspace (the format the thesis used): one OpenGL
/// effect with its variables (semantics as RenderMonkey's, relieflab's own `LightPosition`
/// as a vector holding `light`), its render targets, fixed-function lights and material,
/// its passes' shaders, stream maps, models, targets and textures (files named by `media`),
/// and the camera. [`super::read`] of the result gives the effect back.
pub fn export(effect: &Effect, media: &Media, light: [f32; 3]) -> Result<String, ExportError> {
    let mut x = Xml::new();
    x.event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), Some("yes"))))?;
    let note = format!(
        " Written by relieflab from {}: {} (thesis §{}). ",
        effect.source.display(),
        effect.name,
        effect.section
    );
    x.event(Event::Comment(BytesText::new(&comment_text(&note))))?;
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
    write_texture_variables(&mut x, effect, media)?;
    let variables = texture_variables(effect);
    for t in &effect.targets {
        let (w, h, format) = (t.width.to_string(), t.height.to_string(), if t.float { "116" } else { "21" });
        let (rw, rh) = (t.viewport_scale[0].to_string(), t.viewport_scale[1].to_string());
        let viewport = if t.viewport { "TRUE" } else { "FALSE" };
        let attributes = [
            ("NAME", t.name.as_str()),
            ("API", ""),
            ("WIDTH", &w),
            ("HEIGHT", &h),
            ("FORMAT", format),
            ("USE_VIEWPORT_DIMENSIONS", viewport),
            ("WIDTH_RATIO", &rw),
            ("HEIGHT_RATIO", &rh),
        ];
        x.empty("RmRenderableTexture", &attributes)?;
    }
    for (index, l) in &effect.lights {
        light_variable(&mut x, &format!("Light {index}"), l)?;
    }
    if let Some(m) = &effect.front_material {
        let mut values: Vec<(String, String)> = Vec::new();
        for (key, c) in [
            ("AMBIENT", m.ambient),
            ("DIFFUSE", m.diffuse),
            ("SPECULAR", m.specular),
            ("EMISSIVE", m.emission),
        ] {
            values.extend(c.iter().enumerate().map(|(k, v)| (format!("{key}_{k}"), v.to_string())));
        }
        values.push(("SPECULAR_POWER".into(), m.shininess.to_string()));
        let mut attributes: Vec<(&str, &str)> =
            vec![("NAME", "Material"), ("API", ""), ("ARTIST_EDITABLE", "TRUE"), ("VARIABLE_SEMANTIC", "")];
        attributes.extend(values.iter().map(|(k, v)| (k.as_str(), v.as_str())));
        x.empty("RmMaterialVariable", &attributes)?;
    }
    stream_map(&mut x, "Stream Mapping", &[])?;
    for (k, pass) in effect.passes.iter().enumerate().filter(|(_, p)| !p.streams.is_empty()) {
        stream_map(&mut x, &stream_map_name(pass, k), &pass.streams)?;
    }
    // The models: the picture's as "Model", a pass's own as "Model 1", "Model 2", ….
    let mut models: Vec<&str> = vec![effect.model.as_str()];
    for p in &effect.passes {
        if let Some(m) = p.model.as_deref().filter(|m| !models.contains(m)) {
            models.push(m);
        }
    }
    let model_name = |m: &str| match models.iter().position(|x| *x == m) {
        Some(0) | None => "Model".to_owned(),
        Some(k) => format!("Model {k}"),
    };
    for m in &models {
        let file = media
            .models
            .iter()
            .find(|(name, _)| name == m)
            .map(|(_, f)| f.clone())
            .unwrap_or_else(|| model_file(m));
        x.empty(
            "RmModelData",
            &[("NAME", &model_name(m)), ("API", ""), ("FILE_NAME", &file), ("ORIENTATION", "0")],
        )?;
    }
    if let Some([yaw, pitch]) = effect.camera {
        camera(&mut x, yaw, pitch)?;
    }
    for (k, pass) in effect.passes.iter().enumerate() {
        let index = k.to_string();
        x.open(
            "RmGLPass",
            &[("NAME", &pass.name), ("API", "OpenGL"), ("PASS_INDEX", &index), ("ENABLED", "TRUE")],
        )?;
        let model = model_name(pass.model.as_deref().unwrap_or(&effect.model));
        x.empty("RmModelReference", &[("NAME", &model), ("API", "")])?;
        x.empty("RmStreamMapReference", &[("NAME", &stream_map_name(pass, k)), ("API", "")])?;
        if effect.camera.is_some() {
            x.empty("RmCameraReference", &[("NAME", "Camera"), ("API", "")])?;
        }
        if let Some(t) = pass.target.as_deref().and_then(|t| effect.targets.iter().find(|x| x.name == t)) {
            use crate::effect::TargetClear;
            let colour = matches!(pass.target_clear, TargetClear::All | TargetClear::Color);
            let depth = matches!(pass.target_clear, TargetClear::All | TargetClear::Depth);
            let flag = |b: bool| if b { "TRUE" } else { "FALSE" };
            let packed =
                states::encode_color([t.clear_color[0], t.clear_color[1], t.clear_color[2], 0.0]).to_string();
            let attributes = [
                ("NAME", t.name.as_str()),
                ("API", ""),
                ("RENDER_TO_SCREEN", "FALSE"),
                ("COLOR_CLEAR", flag(colour)),
                ("DEPTH_CLEAR", flag(depth)),
                ("CLEAR_COLOR_VALUE", &packed),
            ];
            x.empty("RmRenderTarget", &attributes)?;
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
            x.event(Event::CData(BytesCData::new(xml_text(&source.text))))?;
            x.close("RmShaderCode")?;
            x.close("RmGLShader")?;
        }
        for binding in &pass.textures {
            let reference = match &binding.source {
                TextureSource::Target(t) => t.clone(),
                _ => variables
                    .iter()
                    .find(|v| v.uses.contains(&(k, binding.uniform.as_str())))
                    .map(|v| v.name.clone())
                    .unwrap_or_default(),
            };
            x.open(
                "RmTextureObject",
                &[("NAME", &binding.uniform), ("API", "OpenGL"), ("STATE_INDEX", "0")],
            )?;
            x.empty("RmTextureReference", &[("NAME", &reference), ("API", "")])?;
            x.states(&states::write_sampler_states(&binding.sampler), "SAMPLER_STATE")?;
            x.close("RmTextureObject")?;
        }
        for (index, _) in &effect.lights {
            let (name, i) = (format!("Light {index}"), index.to_string());
            x.open("RmLightObject", &[("NAME", &name), ("API", ""), ("INDEX", &i)])?;
            x.empty("RmLightReference", &[("NAME", &name), ("API", "")])?;
            x.close("RmLightObject")?;
        }
        if effect.front_material.is_some() {
            x.open("RmMaterialObject", &[("NAME", "Material"), ("API", ""), ("INDEX", "0")])?;
            x.empty("RmMaterialReference", &[("NAME", "Material"), ("API", "")])?;
            x.close("RmMaterialObject")?;
        }
        x.close("RmGLPass")?;
    }
    for tag in ["RmOpenGLEffect", "RmEffectGroup", "RmEffectWorkspace", "RENDER_MONKEY"] {
        x.close(tag)?;
    }
    Ok(x.finish())
}

/// One texture variable of the workspace: a texture the passes bind (targets are not:
/// they are renderable textures, named as the target).
#[derive(Debug, Clone)]
pub struct TextureVariable<'a> {
    /// `<sampler>_texture`, numbered where passes bind one sampler name to different
    /// textures.
    pub name: String,
    pub source: &'a TextureSource,
    /// The (pass index, sampler) pairs that bind it.
    pub uses: Vec<(usize, &'a str)>,
}

/// The texture variables of `effect`: one per distinct texture its passes bind (a texture
/// two passes bind is one variable, a sampler name two passes bind to different textures
/// two).
pub fn texture_variables(effect: &Effect) -> Vec<TextureVariable<'_>> {
    let mut out: Vec<TextureVariable> = Vec::new();
    for (k, pass) in effect.passes.iter().enumerate() {
        for b in &pass.textures {
            if matches!(b.source, TextureSource::Target(_)) {
                continue;
            }
            if let Some(v) = out.iter_mut().find(|v| *v.source == b.source) {
                v.uses.push((k, &b.uniform));
                continue;
            }
            let taken: Vec<String> = out.iter().map(|v| v.name.clone()).collect();
            let name = super::numbered(&format!("{}_texture", b.uniform), &taken);
            out.push(TextureVariable { name, source: &b.source, uses: vec![(k, &b.uniform)] });
        }
    }
    out
}

/// The texture variables ([`texture_variables`]): from a file (2D or cube, named by
/// `media`) or generated 3D noise (a 3D texture without a file, which the import gives
/// noise again).
fn write_texture_variables(x: &mut Xml, effect: &Effect, media: &Media) -> Result<(), ExportError> {
    for v in texture_variables(effect) {
        let file = media.textures.iter().find(|(n, _)| *n == v.name).map(|(_, f)| f.as_str());
        let tag = match (v.source, file) {
            (TextureSource::Noise3D, _) => "Rm3DTextureVariable",
            (TextureSource::CubeFile(_), Some(_)) => "RmCubemapVariable",
            (_, Some(_)) => "Rm2DTextureVariable",
            (_, None) => return Err(ExportError::Texture(v.uses[0].1.to_owned())),
        };
        let name = v.name.clone();
        let attributes = [
            ("NAME", name.as_str()),
            ("API", ""),
            ("ARTIST_EDITABLE", "FALSE"),
            ("VARIABLE_SEMANTIC", ""),
            ("FILE_NAME", file.unwrap_or("")),
            ("ORIGIN", "0"),
        ];
        x.empty(tag, &attributes)?;
    }
    Ok(())
}

/// `values` as an `RmDynamicVariable` of `rows` × `columns` floats.
fn dynamic_variable(
    x: &mut Xml,
    name: &str,
    rows: usize,
    columns: usize,
    values: &[f32],
) -> Result<(), ExportError> {
    let (r, c) = (rows.to_string(), columns.to_string());
    let attributes = [
        ("NAME", name),
        ("API", ""),
        ("ARTIST_EDITABLE", "FALSE"),
        ("VARIABLE_SEMANTIC", ""),
        ("VARIABLE_TYPE", "FLOAT"),
        ("ROWS", &r),
        ("COLUMNS", &c),
        ("FIXED_SIZE", "TRUE"),
    ];
    x.open("RmDynamicVariable", &attributes)?;
    x.open("RmDynamicVariableValueContainer", &[])?;
    for (k, v) in values.iter().enumerate() {
        let (row, column, value) =
            ((k / columns.max(1)).to_string(), (k % columns.max(1)).to_string(), v.to_string());
        x.empty(
            "RmDynamicVariableValue",
            &[("ROW_INDEX", &row), ("COLUMN_INDEX", &column), ("VALUE", &value)],
        )?;
    }
    x.close("RmDynamicVariableValueContainer")?;
    x.close("RmDynamicVariable")
}

/// A fixed-function light as an `RmLightVariable` ([`super::xml::light`] reads it back):
/// w = 0 is a directional light travelling against its position, a cutoff under 180° a
/// spotlight (the whole cone in radians), else a positional light.
fn light_variable(x: &mut Xml, name: &str, l: &crate::effect::FixedLight) -> Result<(), ExportError> {
    let p = l.position;
    let (kind, position, direction) = if p[3] == 0.0 {
        ("DIRECTIONAL", [0.0; 3], [-p[0], -p[1], -p[2]])
    } else if l.spot_cutoff < 180.0 {
        ("SPOTLIGHT", [p[0] / p[3], p[1] / p[3], p[2] / p[3]], l.spot_direction)
    } else {
        ("POSITIONAL", [p[0] / p[3], p[1] / p[3], p[2] / p[3]], [0.0, 0.0, -1.0])
    };
    let mut values: Vec<(String, String)> = Vec::new();
    for (key, c) in [("AMBIENT", l.ambient), ("DIFFUSE", l.diffuse), ("SPECULAR", l.specular)] {
        values.extend(c.iter().enumerate().map(|(k, v)| (format!("{key}_{k}"), v.to_string())));
    }
    for (key, c) in [("POSITION", position), ("DIRECTION", direction), ("ATTENUATION", l.attenuation)] {
        values.extend(c.iter().enumerate().map(|(k, v)| (format!("{key}_{k}"), v.to_string())));
    }
    let phi = if l.spot_cutoff < 180.0 { (2.0 * l.spot_cutoff).to_radians() } else { std::f32::consts::PI };
    values.push(("SPOTLIGHT_PHI".into(), phi.to_string()));
    values.push(("FALLOFF".into(), l.spot_exponent.to_string()));
    let mut attributes: Vec<(&str, &str)> = vec![
        ("NAME", name),
        ("API", ""),
        ("ARTIST_EDITABLE", "TRUE"),
        ("VARIABLE_SEMANTIC", ""),
        ("LIGHT_ENABLED", "TRUE"),
        ("LIGHT_TYPE", kind),
    ];
    attributes.extend(values.iter().map(|(k, v)| (k.as_str(), v.as_str())));
    x.empty("RmLightVariable", &attributes)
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
        // An array the manifest fills: a dynamic variable of its values, one row per
        // element (what the import fills an array from).
        VariableKind::Array { ty, count, values: Some(values), .. } => {
            return dynamic_variable(x, name, *count as usize, ty.width(), values);
        }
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

/// RenderMonkey's stream channels of our mesh streams: (stream, usage code, bytes). The
/// `constant` stream has none: an attribute no channel names reads (0, 0, 0, 1) on import.
const CHANNELS: [(&str, u32, u32); 6] = [
    ("rm_Vertex", 0, 12),
    ("rm_Normal", 3, 12),
    ("rm_TexCoord0", 5, 8),
    ("rm_Tangent", 6, 12),
    ("rm_Binormal", 7, 12),
    (crate::gl::buffer::COLOR_STREAM, 10, 4),
];

/// A stream map named `name`: a channel for each of RenderMonkey's stream names, and one for
/// each of `aliases` (attribute → our stream: a pass whose attributes are named otherwise).
fn stream_map(x: &mut Xml, name: &str, aliases: &[(String, String)]) -> Result<(), ExportError> {
    x.open("RmStreamMap", &[("NAME", name), ("API", "")])?;
    x.open("RmStream", &[("NAME", "Stream"), ("API", ""), ("STRIDE", "60")])?;
    let standard = CHANNELS.iter().filter(|(s, ..)| s.starts_with("rm_")).map(|(s, ..)| (*s, *s));
    let aliased = aliases.iter().map(|(a, s)| (a.as_str(), s.as_str()));
    let mut k = 0;
    for (attribute, stream) in standard.chain(aliased) {
        let Some((_, usage, size)) = CHANNELS.iter().find(|(s, ..)| *s == stream) else { continue };
        let (channel, size, usage) = (format!("Channel_{k}"), size.to_string(), usage.to_string());
        k += 1;
        let attributes = [
            ("NAME", channel.as_str()),
            ("API", ""),
            ("DATA_SIZE", &size),
            ("DATA_TYPE", "2"),
            ("REGISTER", "0"),
            ("USAGE", &usage),
            ("USAGE_INDEX", "0"),
            ("ATTRIBUTE_NAME", attribute),
        ];
        x.empty("RmStreamChannel", &attributes)?;
    }
    x.close("RmStream")?;
    x.close("RmStreamMap")
}

/// The name of pass `k`'s stream map: the shared one, or its own when it maps attributes.
fn stream_map_name(pass: &crate::effect::Pass, k: usize) -> String {
    if pass.streams.is_empty() {
        "Stream Mapping".to_owned()
    } else {
        format!("Stream Mapping {k}")
    }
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
