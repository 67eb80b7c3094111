//! One RenderMonkey effect as a technique folder: its shaders, the media it needs (or
//! stand-ins), and its manifest, built as the manifest schema's structs and written by
//! serde ([`Manifest::to_toml`]), so the importer cannot write what the parser refuses.

use std::collections::BTreeMap;
use std::path::Path;

use indexmap::IndexMap;

use super::media::{checker, cube_strip, es_syntax, find_media, model_for, png, with_header};
use super::xml::{camera_direction, is_true, stream_for, variables, Var};
use super::{sanitize, states, Imported, TextureKind};
use crate::effect::manifest::schema::{
    CameraSpec, Manifest, PassSpec, TargetSpec, TextureSpec, VariableSpec,
};
use crate::effect::manifest::STREAM_NAMES;
use crate::effect::sources::SourceKeys;
use crate::effect::{FixedLight, FixedMaterial, Semantic, TargetClear, ValueType};
use crate::gl::glsl::{declarations, uniforms, Uniform};

/// What one effect's passes add up to while they are read.
#[derive(Default)]
struct Gathered {
    files: Vec<(String, Vec<u8>)>,
    warnings: Vec<String>,
    passes: Vec<PassSpec>,
    uniforms: Vec<Uniform>,
    /// The model of the last pass that names one: the picture's.
    model: Option<String>,
    targets: IndexMap<String, TargetSpec>,
    /// The targets whose clear colour a pass has given (the first that clears colour does).
    coloured: Vec<String>,
    /// The shader file stems given out: two passes whose names sanitise alike (`P/0`,
    /// `P_0`) get `p_0` and `p_0_2`, so neither's code is lost.
    stems: Vec<String>,
    lights: BTreeMap<usize, FixedLight>,
    front_material: Option<FixedMaterial>,
}

impl Gathered {
    /// Adds a file named `name`, or `name` numbered before its extension when the effect
    /// already has a file of that name (samplers `Tex` and `tex` both want `tex.png`);
    /// returns the name given.
    fn add(&mut self, name: String, bytes: Vec<u8>) -> String {
        let (stem, ext) = match name.split_once('.') {
            Some((stem, ext)) => (stem.to_owned(), format!(".{ext}")),
            None => (name.clone(), String::new()),
        };
        // The stems already given out with this extension (the manifest's among them).
        let taken: Vec<String> = self
            .files
            .iter()
            .map(|(n, _)| n.as_str())
            .chain(std::iter::once("technique.toml"))
            .filter_map(|n| n.strip_suffix(ext.as_str()).map(str::to_owned))
            .collect();
        let out = format!("{}{ext}", super::numbered(&stem, &taken));
        self.files.push((out.clone(), bytes));
        out
    }
}

/// One effect as a technique folder.
pub(super) fn effect(
    path: &Path,
    workspace: &str,
    version: &str,
    node: roxmltree::Node,
    id: &str,
) -> Result<Imported, String> {
    let name = node.attribute("NAME").unwrap_or("unnamed");
    let vars = variables(node);
    let mut passes: Vec<(i64, usize, roxmltree::Node)> = node
        .children()
        // RenderMonkey 1.7+ writes an ES effect's passes and shaders as RmGLESPass and
        // RmGLESShader; earlier files as the desktop ones.
        .filter(|n| n.has_tag_name("RmGLPass") || n.has_tag_name("RmGLESPass"))
        .enumerate()
        .map(|(k, n)| (n.attribute("PASS_INDEX").and_then(|v| v.parse().ok()).unwrap_or(k as i64), k, n))
        .collect();
    passes.sort_by_key(|(index, k, _)| (*index, *k));
    let mut g = Gathered::default();
    let reader = PassReader { path, workspace, version, effect_name: name, effect: node, id, vars: &vars };
    for (_, _, pass) in &passes {
        reader.pass(*pass, &mut g)?;
    }
    if g.passes.is_empty() {
        return Err("no pass with a vertex and a fragment shader".to_owned());
    }
    let manifest = manifest(name, workspace, version, node, &vars, &mut g)?;
    let text = manifest.to_toml().map_err(|e| e.to_string())?;
    let header =
        format!("# Imported by relieflab from the RenderMonkey workspace {workspace}: effect {name}.\n");
    g.files.push(("technique.toml".into(), format!("{}{text}", comment(&header)).into_bytes()));
    Ok(Imported { name: name.to_owned(), id: id.to_owned(), files: g.files, warnings: g.warnings })
}

/// `text` as TOML comment lines (any line break in a name stays inside the comment).
fn comment(text: &str) -> String {
    text.lines().map(|l| format!("# {}\n", l.trim_start_matches("# "))).collect()
}

/// The manifest of the passes gathered: one pass at the top level, several as `[[passes]]`.
fn manifest(
    name: &str,
    workspace: &str,
    version: &str,
    node: roxmltree::Node,
    vars: &BTreeMap<String, (Var, roxmltree::NodeId)>,
    g: &mut Gathered,
) -> Result<Manifest, String> {
    let model = g.model.clone().unwrap_or_else(|| "sphere".into());
    let mut m = Manifest {
        name: name.to_owned(),
        section: "RenderMonkey".into(),
        paper: format!("{workspace} ({version})"),
        summary: format!(
            "Imported from the RenderMonkey workspace {workspace}: effect {name}, {} pass(es).",
            g.passes.len()
        ),
        model: Some(model.clone()),
        material: Some("tiles".into()),
        camera: camera_direction(node).map(|[yaw, pitch]| CameraSpec { yaw, pitch }),
        lights: g.lights.iter().map(|(k, l)| (k.to_string(), *l)).collect(),
        front_material: g.front_material,
        targets: std::mem::take(&mut g.targets),
        ..Manifest::default()
    };
    for u in &g.uniforms {
        if u.ty.starts_with("sampler") {
            continue;
        }
        let spec = variable_spec(u, vars.get(&u.name).map(|(v, _)| v), &mut g.warnings)?;
        m.variables.insert(u.name.clone(), spec);
    }
    let mut passes = std::mem::take(&mut g.passes);
    if passes.len() == 1 && passes[0].target.is_none() {
        let p = passes.remove(0);
        m.vertex = Some(p.vertex);
        m.fragment = Some(p.fragment);
        m.states = p.states;
        m.textures = p.textures;
        m.streams = p.streams;
    } else {
        // A pass that draws another model than the picture's (the teapot rendered into a
        // target) names it.
        for p in &mut passes {
            if p.model.as_deref() == Some(model.as_str()) {
                p.model = None;
            }
        }
        m.passes = Some(passes);
    }
    Ok(m)
}

/// Reads one pass of an effect at a time.
struct PassReader<'a, 'input> {
    path: &'a Path,
    workspace: &'a str,
    version: &'a str,
    effect_name: &'a str,
    effect: roxmltree::Node<'a, 'input>,
    id: &'a str,
    vars: &'a BTreeMap<String, (Var, roxmltree::NodeId)>,
}

impl PassReader<'_, '_> {
    fn dir(&self) -> &Path {
        self.path.parent().unwrap_or(Path::new("."))
    }

    /// Adds `pass` to `g`: its shaders, target, textures, streams, stand-ins, lights,
    /// model and states (or a warning, when it is left out).
    fn pass(&self, pass: roxmltree::Node, g: &mut Gathered) -> Result<(), String> {
        let pass_name = pass.attribute("NAME").unwrap_or("pass");
        if pass.attribute("ENABLED").is_some_and(|v| v.eq_ignore_ascii_case("FALSE")) {
            g.warnings.push(format!("pass `{pass_name}` is disabled in the workspace: left out"));
            return Ok(());
        }
        let code = |fragment: bool| {
            pass.children()
                .filter(|n| n.has_tag_name("RmGLShader") || n.has_tag_name("RmGLESShader"))
                .find(|n| is_true(*n, "PIXEL_SHADER") == fragment)
                .and_then(|n| n.descendants().find(|c| c.has_tag_name("RmShaderCode")))
                .map(|c| c.children().filter_map(|t| t.text()).collect::<String>())
        };
        let (Some(vs), Some(fs)) = (code(false), code(true)) else {
            g.warnings.push(format!("pass `{pass_name}` has no vertex and fragment shader pair: left out"));
            return Ok(());
        };
        let stem = super::numbered(&format!("{}.{}", self.id, sanitize(pass_name)), &g.stems);
        g.stems.push(stem.clone());
        let mut spec = PassSpec::new(format!("{stem}.vert"), format!("{stem}.frag"));
        spec.name = Some(pass_name.to_owned());
        self.target(pass, pass_name, &mut spec, g)?;
        let header = |stage: &str| {
            format!(
                "// Imported by relieflab from {} ({}): effect \"{}\", pass \"{pass_name}\", {stage} shader.\n",
                self.workspace,
                self.version,
                self.effect_name.replace(['\n', '\r'], " ")
            )
        };
        for u in uniforms(&vs).into_iter().chain(uniforms(&fs)) {
            if !g.uniforms.iter().any(|a| a.name == u.name) {
                g.uniforms.push(u);
            }
        }
        // Every shader of an ES effect is GLSL ES 1.00, and so is a pair of which one
        // shader uses ES syntax (the two must link: one language for both).
        let es = self.effect.has_tag_name("RmOpenGLESEffect") || es_syntax(&vs) || es_syntax(&fs);
        g.files.push((format!("{stem}.vert"), with_header(&header("vertex"), &vs, es).into_bytes()));
        g.files.push((format!("{stem}.frag"), with_header(&header("fragment"), &fs, es).into_bytes()));
        self.textures(pass, &mut spec, g);
        self.streams(pass, &vs, &mut spec, g);
        self.standins(pass, &vs, &fs, &mut spec, g);
        self.lights(pass, pass_name, g);
        spec.model = self.model(pass, g);
        if spec.model.is_some() {
            g.model = spec.model.clone();
        }
        let (states, state_warnings) = states::render_states(pass);
        g.warnings.extend(state_warnings.into_iter().map(|w| format!("pass `{pass_name}`: {w}")));
        spec.states = states;
        g.passes.push(spec);
        Ok(())
    }

    /// Render to texture: the pass draws into a renderable texture of the workspace.
    fn target(
        &self,
        pass: roxmltree::Node,
        pass_name: &str,
        spec: &mut PassSpec,
        g: &mut Gathered,
    ) -> Result<(), String> {
        let Some(t) = pass.children().find(|n| n.has_tag_name("RmRenderTarget")) else { return Ok(()) };
        if is_true(t, "RENDER_TO_SCREEN") {
            return Ok(());
        }
        let tname = t.attribute("NAME").unwrap_or("target");
        let Some((Var::Renderable { width, height, float, viewport, ratio, notes }, _)) =
            self.vars.get(tname)
        else {
            return Err(format!(
                "pass `{pass_name}` renders into `{tname}`, which is no renderable texture of the workspace"
            ));
        };
        let key = sanitize(tname);
        if !g.targets.contains_key(&key) {
            g.warnings.extend(notes.iter().map(|n| format!("render target `{tname}`: {n}")));
        }
        // CLEAR_COLOR_VALUE is packed as the render states' colours are (its alpha byte is
        // left 0: the target is cleared opaque). The first pass that clears the target's
        // colour gives it its clear colour.
        let clears = |key: &str| t.attribute(key).is_none_or(|v| !v.trim().eq_ignore_ascii_case("FALSE"));
        let (colour, depth) = (clears("COLOR_CLEAR"), clears("DEPTH_CLEAR"));
        let packed = t.attribute("CLEAR_COLOR_VALUE").and_then(|v| v.trim().parse::<i64>().ok()).unwrap_or(0);
        let c = states::decode_color(packed);
        let target = g.targets.entry(key.clone()).or_insert_with(|| TargetSpec {
            width: *width,
            height: *height,
            format: float.then(|| "rgba32f".to_owned()),
            viewport: *viewport,
            viewport_scale: (*viewport && *ratio != [1.0, 1.0]).then_some(*ratio),
            clear_color: [0.0, 0.0, 0.0, 1.0],
        });
        if colour && !g.coloured.contains(&key) {
            target.clear_color = [c[0], c[1], c[2], 1.0];
            g.coloured.push(key.clone());
        }
        spec.target_clear = match (colour, depth) {
            (true, true) => TargetClear::All,
            (true, false) => TargetClear::Color,
            (false, true) => TargetClear::Depth,
            (false, false) => TargetClear::None,
        };
        spec.target = Some(key);
        Ok(())
    }

    /// The pass's texture objects: each names a sampler and the texture variable it reads.
    fn textures(&self, pass: roxmltree::Node, spec: &mut PassSpec, g: &mut Gathered) {
        for object in pass.children().filter(|n| n.has_tag_name("RmTextureObject")) {
            let Some(sampler) = object.attribute("NAME") else { continue };
            let reference = object
                .children()
                .find(|n| n.has_tag_name("RmTextureReference"))
                .and_then(|n| n.attribute("NAME"));
            let (kind, file) = match reference.and_then(|r| self.vars.get(r)) {
                Some((Var::Texture { kind, file }, _)) => (*kind, file.clone()),
                Some((Var::Renderable { .. }, _)) => {
                    let source =
                        SourceKeys { target: Some(sanitize(reference.unwrap_or(""))), ..Default::default() };
                    spec.textures.insert(sampler.to_owned(), TextureSpec { source, ..Default::default() });
                    continue;
                }
                _ => (TextureKind::Flat, String::new()),
            };
            let source = self.texture_source(sampler, kind, &file, g);
            let (state, sampler_warnings) = states::sampler_states(object);
            g.warnings.extend(sampler_warnings.into_iter().map(|w| format!("sampler `{sampler}`: {w}")));
            spec.textures.insert(
                sampler.to_owned(),
                TextureSpec {
                    source,
                    filter: Some(state.filter),
                    wrap: Some(state.wrap),
                    anisotropy: Some(state.anisotropy),
                    params: IndexMap::new(),
                },
            );
        }
    }

    /// The file a texture variable names, decoded and written beside the manifest, or a
    /// stand-in of its kind with a warning saying why.
    fn texture_source(&self, sampler: &str, kind: TextureKind, file: &str, g: &mut Gathered) -> SourceKeys {
        let mut missing = if file.is_empty() {
            "no file".to_owned()
        } else {
            format!("`{file}` is not beside the workspace")
        };
        let source = find_media(self.dir(), file).unwrap_or_else(|outside| {
            missing =
                format!("`{file}` leads to {}, outside the workspace's folders: not read", outside.display());
            std::path::PathBuf::new()
        });
        let ext = |x: &str| source.extension().is_some_and(|e| e.eq_ignore_ascii_case(x));
        let readable = ["png", "jpg", "jpeg", "bmp", "tga"].iter().any(|e| ext(e));
        // RenderMonkey's own media are DirectDraw Surfaces: decoded here and written as PNG
        // (a cube map as its six faces side by side).
        let dds = (ext("dds") && source.is_file()).then(|| crate::assets::dds::read(&source));
        let decoded = match dds {
            Some(Ok(image)) => {
                let fits = match kind {
                    TextureKind::Flat => !image.cube && !image.volume,
                    TextureKind::Cube => image.cube,
                    TextureKind::Volume => false,
                };
                if !fits {
                    let what = if image.cube {
                        "a cube map"
                    } else if image.volume {
                        "a volume (3D DDS files are not loaded)"
                    } else {
                        "a 2D texture"
                    };
                    missing = format!("`{file}` is {what}");
                }
                fits.then_some(image)
            }
            Some(Err(e)) => {
                missing = e.to_string();
                None
            }
            None => None,
        };
        // A flat texture's pixels: the DDS's, or the file's decoded (a file that only looks
        // like an image by its name becomes a stand-in, never a copy of its bytes).
        let (flat, cube) = match (kind, decoded) {
            (TextureKind::Flat, Some(image)) => (image.images.into_iter().next(), None),
            (TextureKind::Flat, None) if readable && source.is_file() => {
                (crate::assets::image_io::load_rgba(&source).map_err(|e| missing = e.to_string()).ok(), None)
            }
            (_, decoded) => (None, decoded),
        };
        let sampler_file = sanitize(sampler);
        let file_source = |name: String, cube: bool| SourceKeys {
            file: Some(name),
            kind: cube.then(|| "cube".to_owned()),
            ..Default::default()
        };
        match (kind, flat, cube) {
            (TextureKind::Flat, Some(image), _) => {
                let out = format!("{sampler_file}.png");
                let out = g.add(out, png(&image));
                file_source(out, false)
            }
            (TextureKind::Flat, None, _) => {
                let out = format!("{sampler_file}.standin.png");
                let out = g.add(out, checker());
                g.warnings.push(format!(
                    "sampler `{sampler}`: 2D texture: {missing}; a checker stand-in is used ({out})"
                ));
                file_source(out, false)
            }
            (TextureKind::Cube, _, Some(image)) => {
                let out = format!("{sampler_file}.cube.png");
                let n = image.images[0].width();
                let mut strip = image::RgbaImage::new(6 * n, image.images[0].height());
                for (k, face) in image.images.iter().enumerate().take(6) {
                    image::imageops::replace(&mut strip, face, (k as u32 * n) as i64, 0);
                }
                let out = g.add(out, png(&strip));
                file_source(out, true)
            }
            (TextureKind::Cube, _, None) => {
                let out = format!("{sampler_file}.standin_cube.png");
                let out = g.add(out, cube_strip());
                g.warnings.push(format!(
                    "sampler `{sampler}`: cube map: {missing}; a stand-in cube of six coloured faces is used ({out})"
                ));
                file_source(out, true)
            }
            (TextureKind::Volume, ..) => {
                g.warnings
                    .push(format!("sampler `{sampler}`: 3D texture: {missing}; generated 3D noise is used"));
                SourceKeys { map: Some("noise3d".into()), ..Default::default() }
            }
        }
    }

    /// The stream map: attributes named otherwise than our streams, and the attributes no
    /// stream feeds (a workspace's own per-vertex data), which read the constant.
    fn streams(&self, pass: roxmltree::Node, vs: &str, spec: &mut PassSpec, g: &mut Gathered) {
        let ours = |name: &str| STREAM_NAMES.iter().any(|(_, rm)| *rm == name);
        let map = pass
            .children()
            .find(|n| n.has_tag_name("RmStreamMapReference"))
            .and_then(|n| n.attribute("NAME"));
        if let Some(map) = map {
            let channels = self
                .effect
                .ancestors()
                .flat_map(|a| a.children())
                .filter(|n| n.has_tag_name("RmStreamMap") && n.attribute("NAME") == Some(map))
                .flat_map(|n| {
                    n.descendants().filter(|c| c.has_tag_name("RmStreamChannel")).collect::<Vec<_>>()
                });
            for c in channels {
                let (Some(attribute), Some(stream)) =
                    (c.attribute("ATTRIBUTE_NAME"), c.attribute("USAGE").and_then(stream_for))
                else {
                    continue;
                };
                if !ours(attribute) && !attribute.is_empty() && !attribute.starts_with("gl_") {
                    let index =
                        c.attribute("USAGE_INDEX").and_then(|i| i.trim().parse::<u32>().ok()).unwrap_or(0);
                    if index > 0 && stream == "texcoord0" {
                        g.warnings.push(format!(
                            "attribute `{attribute}` reads texture coordinates {index}: relieflab's models have one set, \
                             so it reads set 0"
                        ));
                    }
                    spec.streams.insert(attribute.to_owned(), stream.to_owned());
                }
            }
        }
        for a in declarations(vs, "attribute") {
            if !ours(&a.name) && !a.name.starts_with("gl_") && !spec.streams.contains_key(&a.name) {
                g.warnings.push(format!(
                    "attribute `{}` has no stream relieflab models provide: it reads (0, 0, 0, 1)",
                    a.name
                ));
                spec.streams.insert(a.name.clone(), "constant".into());
            }
        }
    }

    /// Samplers the shaders declare that no texture object feeds: a stand-in of their kind.
    fn standins(&self, pass: roxmltree::Node, vs: &str, fs: &str, spec: &mut PassSpec, g: &mut Gathered) {
        for u in uniforms(vs).into_iter().chain(uniforms(fs)) {
            let fed = pass
                .children()
                .any(|n| n.has_tag_name("RmTextureObject") && n.attribute("NAME") == Some(u.name.as_str()));
            if !u.ty.starts_with("sampler") || fed || spec.textures.contains_key(&u.name) {
                continue;
            }
            let source = match u.ty.as_str() {
                "samplerCube" => {
                    let out = format!("{}.standin_cube.png", sanitize(&u.name));
                    let out = g.add(out, cube_strip());
                    SourceKeys { file: Some(out), kind: Some("cube".into()), ..Default::default() }
                }
                "sampler3D" => SourceKeys { map: Some("noise3d".into()), ..Default::default() },
                _ => {
                    let out = format!("{}.standin.png", sanitize(&u.name));
                    let out = g.add(out, checker());
                    SourceKeys { file: Some(out), ..Default::default() }
                }
            };
            g.warnings
                .push(format!("sampler `{}` has no texture in the workspace: a stand-in is bound", u.name));
            spec.textures.insert(u.name.clone(), TextureSpec { source, ..Default::default() });
        }
    }

    /// Light and material objects: the fixed-function state legacy shaders read
    /// (gl_LightSource[INDEX], gl_FrontMaterial), from the variables they refer to.
    fn lights(&self, pass: roxmltree::Node, pass_name: &str, g: &mut Gathered) {
        let objects =
            pass.children().filter(|n| n.has_tag_name("RmLightObject") || n.has_tag_name("RmMaterialObject"));
        for object in objects {
            let reference = object
                .children()
                .find(|n| n.has_tag_name("RmLightReference") || n.has_tag_name("RmMaterialReference"))
                .and_then(|n| n.attribute("NAME"))
                .unwrap_or("");
            match (self.vars.get(reference).map(|(v, _)| v), object.tag_name().name()) {
                (Some(Var::Light(l)), "RmLightObject") => {
                    let index = object.attribute("INDEX").and_then(|i| i.trim().parse::<usize>().ok()).unwrap_or(0);
                    if index < 8 {
                        g.lights.insert(index, *l);
                    } else {
                        g.warnings.push(format!(
                            "light object `{reference}`: index {index} is past gl_LightSource[7]: left out"
                        ));
                    }
                }
                (Some(Var::Material(m)), "RmMaterialObject") => g.front_material = Some(*m),
                _ => g.warnings.push(format!(
                    "pass `{pass_name}`: the {} refers to `{reference}`, which is no such variable of the workspace: left out",
                    if object.has_tag_name("RmLightObject") { "light object" } else { "material object" }
                )),
            }
        }
    }

    /// The model the pass draws (its `RmModelReference`'s file), as a built-in or a file.
    fn model(&self, pass: roxmltree::Node, g: &mut Gathered) -> Option<String> {
        let reference =
            pass.children().find(|n| n.has_tag_name("RmModelReference")).and_then(|n| n.attribute("NAME"));
        let file = reference
            .and_then(|r| {
                self.effect
                    .ancestors()
                    .flat_map(|a| a.children())
                    .find(|n| n.has_tag_name("RmModelData") && n.attribute("NAME") == Some(r))
            })
            .and_then(|n| n.attribute("FILE_NAME"));
        file.map(|file| model_for(file, self.dir(), &mut g.warnings))
    }
}

/// The manifest entry of one uniform, typed as the shader declares it, valued from the
/// workspace's variable of that name.
fn variable_spec(u: &Uniform, var: Option<&Var>, warnings: &mut Vec<String>) -> Result<VariableSpec, String> {
    if let Some(count) = u.array {
        // RenderMonkey has no array variables: a variable of the array's name (a dynamic
        // variable of that many values) fills it, else it is what the shader initialises it
        // to (or 0), here as there.
        let Some(ty) = ValueType::parse(&u.ty) else {
            return Err(format!("uniform `{}` is an array of {}: not supported", u.name, u.ty));
        };
        let width = ty.width();
        if let Some(Var::Numbers { values, .. }) = var.filter(|_| !u.ty.starts_with('b')) {
            let want = count as usize * width;
            if values.len() != want {
                warnings.push(format!(
                    "uniform `{}[{count}]` takes {want} numbers; the workspace's variable has {}: {}",
                    u.name,
                    values.len(),
                    if values.len() > want { "the first are used" } else { "the rest are 0" }
                ));
            }
            let mut flat: Vec<f32> = values.iter().copied().take(want).collect();
            flat.resize(want, 0.0);
            let default = flat
                .into_iter()
                .map(|x| {
                    if u.ty == "int" {
                        toml::Value::Integer(x.round() as i64)
                    } else {
                        toml::Value::Float(x as f64)
                    }
                })
                .collect();
            return Ok(VariableSpec {
                ty: Some(u.ty.clone()),
                count: Some(count),
                default: Some(toml::Value::Array(default)),
                doc: Some("an array filled from the workspace's variable of its name".into()),
                ..Default::default()
            });
        }
        warnings.push(format!(
            "uniform `{}` is an array of {count}, which no RenderMonkey variable fills: left as the shader initialises it",
            u.name
        ));
        return Ok(VariableSpec {
            ty: Some(u.ty.clone()),
            count: Some(count),
            doc: Some("an array no RenderMonkey variable fills".into()),
            ..Default::default()
        });
    }
    let semantic = match var {
        Some(Var::Numbers { semantic, .. }) | Some(Var::Bool { semantic, .. }) => semantic.as_str(),
        _ => "",
    };
    if !semantic.is_empty() {
        if Semantic::parse(semantic).is_some() {
            return Ok(VariableSpec { semantic: Some(semantic.to_owned()), ..Default::default() });
        }
        warnings.push(format!(
            "variable `{}`: semantic `{semantic}` is not one relieflab feeds: its stored value is used",
            u.name
        ));
    }
    // A struct uniform has no variable RenderMonkey (or a manifest) could give it.
    let Some(components) = ValueType::parse(&u.ty).map(ValueType::width) else {
        return Err(format!("uniform `{}` is a {}: a struct uniform is not supported", u.name, u.ty));
    };
    let colour =
        matches!(var, Some(Var::Numbers { kind: "color", .. })) && matches!(u.ty.as_str(), "vec3" | "vec4");
    let (values, columns, min, max, editable) = match var {
        Some(Var::Numbers { values, columns, min, max, editable, .. }) => {
            (values.clone(), *columns, *min, *max, *editable)
        }
        Some(Var::Bool { value, editable, .. }) => {
            (vec![if *value { 1.0 } else { 0.0 }], 1, None, None, *editable)
        }
        _ if u.initialised => {
            // Left to the shader, as RenderMonkey left it (an array of one is a uniform the
            // manifest does not set).
            warnings.push(format!(
                "uniform `{}` has no variable in the workspace: it keeps the shader's initialiser",
                u.name
            ));
            return Ok(VariableSpec {
                ty: Some(u.ty.clone()),
                count: Some(1),
                doc: Some("the shader's initialiser".into()),
                ..Default::default()
            });
        }
        _ => {
            warnings.push(format!(
                "uniform `{}` has no variable in the workspace: it is 0, as RenderMonkey left it",
                u.name
            ));
            (Vec::new(), 1, None, None, true)
        }
    };
    let v = if u.ty.starts_with("mat") {
        matrix(&values, columns, (components as f64).sqrt() as usize)
    } else {
        let mut v: Vec<f32> = values.into_iter().take(components).collect();
        v.resize(components, 0.0);
        v
    };
    let number = |x: f32| toml::Value::Float(x as f64);
    let doc = if editable { "artist-editable in the workspace" } else { "a constant of the workspace" };
    let mut spec = VariableSpec { doc: Some(doc.into()), ..Default::default() };
    match u.ty.as_str() {
        "float" => {
            spec.ty = Some("float".into());
            spec.default = Some(number(v[0]));
            if let (Some(lo), Some(hi)) = (min, max) {
                if lo <= v[0] && v[0] <= hi {
                    spec.min = Some(number(lo));
                    spec.max = Some(number(hi));
                }
            }
        }
        "int" => {
            spec.ty = Some("int".into());
            // A GLSL int is 32 bits: a stored value past them is clamped, and said.
            let stored = v[0].round() as f64;
            let value = stored.clamp(i32::MIN as f64, i32::MAX as f64) as i64;
            if value as f64 != stored {
                warnings.push(format!(
                    "variable `{}`: {stored} does not fit a 32-bit int: {value} is used",
                    u.name
                ));
            }
            spec.default = Some(toml::Value::Integer(value));
        }
        "bool" => {
            spec.ty = Some("bool".into());
            spec.default = Some(toml::Value::Boolean(v[0] != 0.0));
        }
        ty => {
            spec.ty = Some(if colour { "color" } else { ty }.to_owned());
            spec.default = Some(toml::Value::Array(v.into_iter().map(number).collect()));
        }
    }
    Ok(spec)
}

/// RenderMonkey stores a matrix row by row, `columns` to a row; the uniform takes its upper
/// left n × n corner, column by column (GL's order); an all-zero matrix is the identity.
fn matrix(values: &[f32], columns: usize, n: usize) -> Vec<f32> {
    let rows = values.len() / columns.max(1);
    let at = |r: usize, c: usize| {
        if r < rows && c < columns {
            values.get(r * columns + c).copied().unwrap_or(0.0)
        } else {
            0.0
        }
    };
    let m: Vec<f32> = (0..n).flat_map(|c| (0..n).map(move |r| (r, c))).map(|(r, c)| at(r, c)).collect();
    if m.iter().all(|x| *x == 0.0) {
        (0..n * n).map(|k| if k % (n + 1) == 0 { 1.0 } else { 0.0 }).collect()
    } else {
        m
    }
}
