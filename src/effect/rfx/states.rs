//! RenderMonkey's OpenGL render and sampler states (`RmState`), read and written.
//!
//! RenderMonkey stores each state as a `NAME`, a numeric `STATE` and a numeric `VALUE`
//! whose enumerations it never published. The numbering here is the one MeshLab's
//! RenderMonkey importer (`rfx_state.h`, which says it follows RenderMonkey's enum and its
//! `rm_registry.rfx`) and an independent loader (state 46 = blend enable … 52 = blend
//! equation, factors counted from 1) agree on: functions count from 1 (never, less, equal,
//! lequal, greater, notequal, gequal, always), blend factors from 1 in OpenGL's order, wrap
//! modes from 1 (clamp, clamp to edge, repeat, clamp to border, mirrored repeat), filters
//! from 0 (nearest, linear, —, then the four mipmapped ones), colours packed with red in the
//! low byte. A state is recognised by its `NAME` first (names are stable across versions),
//! by its `STATE` number otherwise.

use crate::effect::{
    BlendEquation, BlendFactor, Compare, Cull, FrontFace, PolygonMode, RenderStates, Stencil, StencilOp,
};
use crate::gl::{Filter, SamplerState, Wrap};

/// RenderMonkey's OpenGL render states: (STATE, NAME).
const RENDER_STATES: [(u32, &str); 53] = [
    (1, "GL_CurrentColor"),
    (2, "GL_SecondaryColor"),
    (4, "GL_ClearColor"),
    (5, "GL_ClearDepth"),
    (6, "GL_ShadeModel"),
    (7, "GL_FrontFace"),
    (8, "GL_CullMode"),
    (9, "GL_EdgeFlag"),
    (14, "GL_DepthNear"),
    (15, "GL_DepthFar"),
    (17, "GL_FogColor"),
    (18, "GL_FogDensity"),
    (19, "GL_FogStart"),
    (20, "GL_FogEnd"),
    (21, "GL_FogMode"),
    (22, "GL_PointSize"),
    (23, "GL_PointMin"),
    (24, "GL_PointMax"),
    (25, "GL_PointSmooth"),
    (26, "GL_LineWidth"),
    (27, "GL_LineSmooth"),
    (28, "GL_PolyFrontMode"),
    (29, "GL_PolyBackMode"),
    (30, "GL_PolySmooth"),
    (31, "GL_PolyOffsetFactor"),
    (32, "GL_PolyOffsetUnits"),
    (33, "GL_PolyOffsetPoint"),
    (34, "GL_PolyOffsetLine"),
    (35, "GL_PolyOffsetFill"),
    (41, "GL_AlphaEnable"),
    (42, "GL_AlphaFunction"),
    (43, "GL_AlphaReference"),
    (44, "GL_DepthEnable"),
    (45, "GL_DepthFunction"),
    (46, "GL_BlendEnable"),
    (47, "GL_BlendColor"),
    (48, "GL_BlendSourceRGB"),
    (49, "GL_BlendDestRGB"),
    (50, "GL_BlendSourceAlpha"),
    (51, "GL_BlendDestAlpha"),
    (52, "GL_BlendEquation"),
    (53, "GL_WriteMaskColor"),
    (54, "GL_WriteMaskDepth"),
    (55, "GL_VertexProgramTwoSideARB"),
    (56, "GL_StencilEnable"),
    (57, "GL_StencilFunction"),
    (58, "GL_StencilValueMask"),
    (59, "GL_StencilReference"),
    (60, "GL_StencilFail"),
    (61, "GL_StencilPassDepthFail"),
    (62, "GL_StencilPassDepthPass"),
    (63, "GL_WriteMaskStencil"),
    (64, "GL_ClearStencil"),
];

/// States that change nothing a GLSL program draws (fixed-function fog, shading model,
/// current colour, smoothing): read and left, without a warning.
const NO_EFFECT_WITH_SHADERS: [u32; 13] = [1, 2, 6, 9, 17, 18, 19, 20, 21, 25, 27, 30, 55];

/// RenderMonkey's OpenGL sampler states: (STATE, NAME).
const SAMPLER_STATES: [(u32, &str); 8] = [
    (1, "GL_TextureWrapS"),
    (2, "GL_TextureWrapT"),
    (3, "GL_TextureWrapR"),
    (4, "GL_TextureMinify"),
    (5, "GL_TextureMagnify"),
    (6, "GL_TextureBorderColor"),
    (7, "GL_TextureMaxAnisotropyEXT"),
    (12, "GL_TextureLODBias"),
];

/// One `RmState`: its number (from its name where known) and its value as written.
struct State<'a> {
    id: u32,
    name: &'a str,
    value: &'a str,
}

/// The `RmState` children of `node`, numbered by `table` (a name a table lists wins over
/// the `STATE` attribute; `GL_TextureMaxAnisotropy`, without EXT, is the anisotropy too).
fn states<'a>(node: roxmltree::Node<'a, 'a>, table: &[(u32, &str)]) -> Vec<State<'a>> {
    node.children()
        .filter(|n| n.has_tag_name("RmState"))
        .filter_map(|n| {
            let name = n.attribute("NAME").unwrap_or("");
            let known = table.iter().find(|(_, t)| {
                t.eq_ignore_ascii_case(name)
                    || t.strip_suffix("EXT").is_some_and(|t| t.eq_ignore_ascii_case(name))
            });
            let id = known.map(|(id, _)| *id).or_else(|| n.attribute("STATE")?.trim().parse().ok())?;
            Some(State { id, name, value: n.attribute("VALUE").unwrap_or("").trim() })
        })
        .collect()
}

fn integer(v: &str) -> Option<i64> {
    v.parse::<i64>().ok().or_else(|| v.parse::<f64>().ok().filter(|f| f.is_finite()).map(|f| f as i64))
}

/// A state holding a real number: written as a decimal, or (RenderMonkey keeps values in
/// 32-bit words) as the bits of a float when the integer is too large to be one itself.
fn real(v: &str) -> Option<f32> {
    if v.contains(['.', 'e', 'E']) {
        return v.parse::<f32>().ok().filter(|f| f.is_finite());
    }
    let n = v.parse::<i64>().ok()?;
    if n.unsigned_abs() > 0xffff {
        Some(f32::from_bits(n as u32)).filter(|f| f.is_finite())
    } else {
        Some(n as f32)
    }
}

/// A packed RenderMonkey colour: red in the low byte, then green, blue, alpha.
pub fn decode_color(packed: i64) -> [f32; 4] {
    let bits = packed as u32;
    let c = |shift: u32| ((bits >> shift) & 0xff) as f32 / 255.0;
    [c(0), c(8), c(16), c(24)]
}

pub fn encode_color(c: [f32; 4]) -> u32 {
    let b = |k: usize| ((c[k].clamp(0.0, 1.0) * 255.0).round() as u32) << (8 * k);
    b(0) | b(1) | b(2) | b(3)
}

fn compare(v: &str) -> Option<Compare> {
    Compare::ALL.get(usize::try_from(integer(v)? - 1).ok()?).copied()
}

fn factor(v: &str) -> Option<BlendFactor> {
    BlendFactor::ALL.get(usize::try_from(integer(v)? - 1).ok()?).copied()
}

/// A stencil operation: an OpenGL enum (MeshLab's reading: RenderMonkey stores those), or
/// Direct3D's 1–8.
fn stencil_op(v: &str) -> Option<StencilOp> {
    let n = integer(v)?;
    StencilOp::ALL
        .iter()
        .find(|op| op.gl() as i64 == n)
        .copied()
        .or_else(|| StencilOp::ALL.get(usize::try_from(n - 1).ok()?).copied())
}

fn polygon_mode(v: &str) -> Option<PolygonMode> {
    match integer(v)? {
        1 => Some(PolygonMode::Point),
        2 => Some(PolygonMode::Line),
        3 => Some(PolygonMode::Fill),
        _ => None,
    }
}

/// A pass's render states from its `RmRenderStateBlock`s, over RenderMonkey's defaults
/// (Direct3D's less-or-equal depth test, no culling), with a warning for each state that
/// changes the picture but is not applied (stencil, depth range, point size) and for each
/// value out of its enumeration.
pub fn render_states(pass: roxmltree::Node) -> (RenderStates, Vec<String>) {
    let mut st = RenderStates { depth_func: Compare::Lequal, cull: Cull::None, ..RenderStates::default() };
    let mut warnings = Vec::new();
    let (mut blend_on, mut src, mut dst, mut src_a, mut dst_a) = (false, None, None, None, None);
    let (mut alpha_on, mut alpha_func, mut alpha_ref) = (false, Compare::Always, 0.0);
    let (mut offset, mut offset_on) = ([0.0f32; 2], false);
    let mut back_mode = None;
    let (mut stencil_on, mut stencil) = (false, Stencil::default());
    let blocks = pass.children().filter(|n| n.has_tag_name("RmRenderStateBlock"));
    for s in blocks.flat_map(|b| states(b, &RENDER_STATES)) {
        let mut bad = false;
        let flag = || integer(s.value).map(|v| v != 0);
        match s.id {
            4 => match integer(s.value) {
                Some(v) => {
                    let c = decode_color(v);
                    st.clear_color = [c[0], c[1], c[2], 1.0];
                }
                None => bad = true,
            },
            7 => match integer(s.value) {
                Some(1) => st.front_face = FrontFace::Ccw,
                Some(2) => st.front_face = FrontFace::Cw,
                _ => bad = true,
            },
            8 => match integer(s.value) {
                Some(1) => st.cull = Cull::None,
                Some(2) => st.cull = Cull::Front,
                Some(3) => st.cull = Cull::Back,
                Some(4) => st.cull = Cull::Both,
                _ => bad = true,
            },
            14 | 15 => match real(s.value) {
                Some(d) if (0.0..=1.0).contains(&d) => st.depth_range[(s.id - 14) as usize] = d,
                _ => bad = true,
            },
            26 => match real(s.value) {
                Some(w) if w > 0.0 => st.line_width = w.min(64.0),
                _ => bad = true,
            },
            28 => match polygon_mode(s.value) {
                Some(m) => st.polygon_mode = m,
                None => bad = true,
            },
            29 => match polygon_mode(s.value) {
                Some(m) => back_mode = Some(m),
                None => bad = true,
            },
            31 | 32 => match real(s.value) {
                Some(v) => offset[(s.id - 31) as usize] = v,
                None => bad = true,
            },
            33..=35 => offset_on |= flag().unwrap_or(false),
            41 => alpha_on = flag().unwrap_or(false),
            42 => match compare(s.value) {
                Some(f) => alpha_func = f,
                None => bad = true,
            },
            43 => match real(s.value) {
                // A reference past 1 is a byte (Direct3D's 0–255 ALPHAREF).
                Some(r) => alpha_ref = if r > 1.0 { r / 255.0 } else { r.max(0.0) },
                None => bad = true,
            },
            44 => match flag() {
                Some(on) => st.depth_test = on,
                None => bad = true,
            },
            45 => match compare(s.value) {
                Some(f) => st.depth_func = f,
                None => bad = true,
            },
            46 => blend_on = flag().unwrap_or(false),
            47 => match integer(s.value) {
                Some(v) => st.blend_color = decode_color(v),
                None => bad = true,
            },
            48..=51 => match factor(s.value) {
                Some(f) => *[&mut src, &mut dst, &mut src_a, &mut dst_a][(s.id - 48) as usize] = Some(f),
                None => bad = true,
            },
            52 => match integer(s.value) {
                Some(1) => st.blend_equation = BlendEquation::Add,
                Some(2) => st.blend_equation = BlendEquation::Subtract,
                Some(3) => st.blend_equation = BlendEquation::ReverseSubtract,
                Some(4) => st.blend_equation = BlendEquation::Min,
                Some(5) => st.blend_equation = BlendEquation::Max,
                _ => bad = true,
            },
            // Bits red 1, green 2, blue 4, alpha 8 (Direct3D's COLORWRITEENABLE order).
            53 => match integer(s.value) {
                Some(m) => st.color_write = [m & 1 != 0, m & 2 != 0, m & 4 != 0, m & 8 != 0],
                None => bad = true,
            },
            54 => match flag() {
                Some(on) => st.depth_write = on,
                None => bad = true,
            },
            56 => stencil_on = flag().unwrap_or(false),
            57 => match compare(s.value) {
                Some(f) => stencil.func = f,
                None => bad = true,
            },
            58 | 59 | 63 => match integer(s.value) {
                // Masks are 32-bit words; the stencil buffer has 8 bits.
                Some(v) => {
                    let byte = (v & 0xff) as u8;
                    match s.id {
                        58 => stencil.mask = byte,
                        59 => stencil.reference = byte,
                        _ => stencil.write_mask = byte,
                    }
                }
                None => bad = true,
            },
            60..=62 => match stencil_op(s.value) {
                Some(op) => {
                    *[&mut stencil.fail, &mut stencil.depth_fail, &mut stencil.pass][(s.id - 60) as usize] =
                        op
                }
                None => bad = true,
            },
            // The stencil is cleared to 0.
            64 if integer(s.value) == Some(0) => {}
            id if NO_EFFECT_WITH_SHADERS.contains(&id) => {}
            _ => warnings
                .push(format!("render state `{}` (STATE {}) = {} is not applied", s.name, s.id, s.value)),
        }
        if bad {
            warnings.push(format!(
                "render state `{}` has the value `{}`, which it cannot take: left at its default",
                s.name, s.value
            ));
        }
    }
    if blend_on {
        // OpenGL's defaults for the factors a block leaves out: one, zero.
        let rgb = [src.unwrap_or(BlendFactor::One), dst.unwrap_or(BlendFactor::Zero)];
        st.blend_factors = Some(rgb);
        let alpha = [src_a.unwrap_or(rgb[0]), dst_a.unwrap_or(rgb[1])];
        st.blend_alpha_factors = (alpha != rgb).then_some(alpha);
    }
    if alpha_on {
        st.alpha_func = Some(alpha_func);
        st.alpha_ref = alpha_ref;
    }
    if offset_on {
        st.polygon_offset = Some(offset);
    }
    if stencil_on {
        st.stencil = Some(stencil);
    }
    if back_mode.is_some_and(|m| m != st.polygon_mode) {
        warnings.push(
            "the back faces' polygon mode differs from the front faces': both are drawn in the front faces' mode"
                .into(),
        );
    }
    (st, warnings)
}

/// A pass's render states as an `RmRenderStateBlock` that [`render_states`] (and
/// RenderMonkey) reads back.
pub fn write_render_states(st: &RenderStates) -> Vec<StateOut> {
    let position = |f: Compare| Compare::ALL.iter().position(|c| *c == f).unwrap_or(1) as u32 + 1;
    let factor = |f: BlendFactor| BlendFactor::ALL.iter().position(|c| *c == f).unwrap_or(0) as u32 + 1;
    let mut list: Vec<(u32, i64)> = vec![
        (44, st.depth_test as i64),
        (45, position(st.depth_func) as i64),
        (54, st.depth_write as i64),
        (
            8,
            match st.cull {
                Cull::None => 1,
                Cull::Front => 2,
                Cull::Back => 3,
                Cull::Both => 4,
            },
        ),
        (7, if st.front_face == FrontFace::Ccw { 1 } else { 2 }),
        (53, st.color_write.iter().enumerate().map(|(k, on)| if *on { 1 << k } else { 0 }).sum::<i64>()),
        (
            28,
            match st.polygon_mode {
                PolygonMode::Point => 1,
                PolygonMode::Line => 2,
                PolygonMode::Fill => 3,
            },
        ),
        (46, st.blending().is_some() as i64),
        (4, encode_color([st.clear_color[0], st.clear_color[1], st.clear_color[2], 0.0]) as i32 as i64),
    ];
    if let Some(([s, d], [sa, da])) = st.blending() {
        list.extend([
            (48, factor(s) as i64),
            (49, factor(d) as i64),
            (50, factor(sa) as i64),
            (51, factor(da) as i64),
        ]);
        let eq = match st.blend_equation {
            BlendEquation::Add => 1,
            BlendEquation::Subtract => 2,
            BlendEquation::ReverseSubtract => 3,
            BlendEquation::Min => 4,
            BlendEquation::Max => 5,
        };
        list.push((52, eq));
        list.push((47, encode_color(st.blend_color) as i32 as i64));
    }
    if let Some(f) = st.alpha_func {
        list.extend([(41, 1), (42, position(f) as i64)]);
    }
    if let Some(t) = st.stencil {
        list.extend([
            (56, 1),
            (57, position(t.func) as i64),
            (58, t.mask as i64),
            (59, t.reference as i64),
            (60, t.fail.gl() as i64),
            (61, t.depth_fail.gl() as i64),
            (62, t.pass.gl() as i64),
            (63, t.write_mask as i64),
        ]);
    }
    let name = |id: u32| RENDER_STATES.iter().find(|(i, _)| *i == id).map(|(_, n)| *n).unwrap_or("?");
    let mut out: Vec<StateOut> = list
        .into_iter()
        .map(|(id, value)| StateOut { name: name(id), state: id, value: value.to_string() })
        .collect();
    // Real numbers as decimals (the reader takes either).
    let mut real =
        |id: u32, v: f32| out.push(StateOut { name: name(id), state: id, value: format!("{v:?}") });
    if st.alpha_func.is_some() {
        real(43, st.alpha_ref);
    }
    if st.line_width != 1.0 {
        real(26, st.line_width);
    }
    if st.depth_range != [0.0, 1.0] {
        real(14, st.depth_range[0]);
        real(15, st.depth_range[1]);
    }
    if let Some([factor, units]) = st.polygon_offset {
        real(31, factor);
        real(32, units);
        out.push(StateOut { name: "GL_PolyOffsetFill", state: 35, value: "1".into() });
    }
    out
}

/// One `RmState` to write: its name, RenderMonkey's number for it, and its value.
#[derive(Debug, Clone, PartialEq)]
pub struct StateOut {
    pub name: &'static str,
    pub state: u32,
    pub value: String,
}

/// The sampler a texture object's `RmState`s ask for (wrap from S; R and T when they differ
/// are warned about), over trilinear, repeat, no anisotropy.
pub fn sampler_states(object: roxmltree::Node) -> (SamplerState, Vec<String>) {
    let mut sampler = SamplerState::default();
    let mut warnings = Vec::new();
    let mut wraps = [None; 3];
    for s in states(object, &SAMPLER_STATES) {
        let value = integer(s.value);
        let mut bad = false;
        match s.id {
            1..=3 => match value {
                Some(1 | 2) => wraps[s.id as usize - 1] = Some(Wrap::Clamp),
                Some(3) => wraps[s.id as usize - 1] = Some(Wrap::Repeat),
                Some(4) => {
                    wraps[s.id as usize - 1] = Some(Wrap::Clamp);
                    warnings.push(format!("`{}` clamps to the border: clamped to the edge instead", s.name));
                }
                Some(5) => wraps[s.id as usize - 1] = Some(Wrap::Mirror),
                _ => bad = true,
            },
            4 => match value {
                Some(0) => sampler.filter = Filter::Nearest,
                Some(1) => sampler.filter = Filter::Linear,
                Some(3..=6) => sampler.filter = Filter::Trilinear,
                _ => bad = true,
            },
            5 if !matches!(value, Some(0 | 1)) => bad = true,
            7 => match real(s.value) {
                Some(a) => sampler.anisotropy = a.clamp(1.0, 16.0),
                None => bad = true,
            },
            _ => {}
        }
        if bad {
            warnings.push(format!(
                "sampler state `{}` has the value `{}`, which it cannot take: left at its default",
                s.name, s.value
            ));
        }
    }
    if let Some(w) = wraps[0].or(wraps[1]) {
        sampler.wrap = w;
    }
    if wraps[1].is_some_and(|t| Some(t) != wraps[0]) && wraps[0].is_some() {
        warnings.push("the texture wraps differently across S and T: both wrap as S does".into());
    }
    (sampler, warnings)
}

/// A sampler as a texture object's `RmState`s, as [`sampler_states`] reads them.
pub fn write_sampler_states(sampler: &SamplerState) -> Vec<StateOut> {
    let (min, mag) = match sampler.filter {
        Filter::Nearest => (0, 0),
        Filter::Linear => (1, 1),
        Filter::Trilinear => (6, 1),
    };
    let wrap = match sampler.wrap {
        Wrap::Repeat => 3,
        Wrap::Clamp => 2,
        Wrap::Mirror => 5,
    };
    let state = |id: u32, value: String| {
        let name = SAMPLER_STATES.iter().find(|(i, _)| *i == id).map(|(_, n)| *n).unwrap_or("?");
        StateOut { name, state: id, value }
    };
    vec![
        state(1, wrap.to_string()),
        state(2, wrap.to_string()),
        state(4, min.to_string()),
        state(5, mag.to_string()),
        state(7, format!("{:?}", sampler.anisotropy)),
    ]
}

/// `states` as the `RmState` elements of `usage` (`RENDER_STATE`, `SAMPLER_STATE`), as
/// text: what the tests read back.
#[cfg(test)]
fn xml(states: &[StateOut], usage: &str) -> String {
    states
        .iter()
        .map(|s| {
            format!(
                "<RmState NAME=\"{}\" API=\"OpenGL\" STATE=\"{}\" VALUE=\"{}\" USAGE=\"{usage}\"/>",
                s.name, s.state, s.value
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pass(states: &str) -> String {
        format!("<RmGLPass><RmRenderStateBlock>{states}</RmRenderStateBlock></RmGLPass>")
    }

    fn state(name: &str, id: u32, value: &str) -> String {
        format!("<RmState NAME=\"{name}\" STATE=\"{id}\" VALUE=\"{value}\" USAGE=\"RENDER_STATE\"/>")
    }

    #[test]
    fn renders_states_are_read_by_name_or_number() {
        let xml = pass(
            &[
                state("GL_BlendEnable", 46, "1"),
                state("GL_BlendSourceRGB", 48, "7"),
                state("GL_BlendDestRGB", 49, "8"),
                state("Renamed", 45, "5"),
                state("GL_CullMode", 8, "2"),
                state("GL_AlphaEnable", 41, "1"),
                state("GL_AlphaFunction", 42, "5"),
                state("GL_AlphaReference", 43, "128"),
                state("GL_WriteMaskColor", 53, "7"),
                state("GL_WriteMaskDepth", 54, "0"),
                state("GL_StencilEnable", 56, "1"),
                state("GL_StencilFunction", 57, "3"),
                state("GL_StencilReference", 59, "1"),
                state("GL_StencilPassDepthPass", 62, "7681"),
                state("GL_DepthNear", 14, "0.5"),
                state("GL_PointSize", 22, "4"),
                state("GL_FogMode", 21, "2"),
            ]
            .concat(),
        );
        let doc = roxmltree::Document::parse(&xml).unwrap();
        let (st, warnings) = render_states(doc.root_element());
        assert_eq!(st.blend_factors, Some([BlendFactor::SrcAlpha, BlendFactor::OneMinusSrcAlpha]));
        assert_eq!(st.blend_alpha_factors, None);
        assert_eq!(st.depth_func, Compare::Greater, "by STATE when the name is unknown");
        assert_eq!(st.cull, Cull::Front);
        assert_eq!(st.alpha_func, Some(Compare::Greater));
        assert!((st.alpha_ref - 128.0 / 255.0).abs() < 1e-6);
        assert_eq!(st.color_write, [true, true, true, false]);
        assert!(!st.depth_write);
        let t = st.stencil.expect("the stencil test");
        assert_eq!(
            (t.func, t.reference, t.pass),
            (Compare::Equal, 1, StencilOp::Replace),
            "7681 = GL_REPLACE"
        );
        assert_eq!(warnings.len(), 1, "{warnings:?}");
        assert!(warnings[0].contains("GL_PointSize"), "{warnings:?}");
        assert_eq!(st.depth_range, [0.5, 1.0]);
    }

    #[test]
    fn states_written_are_read_back() {
        let st = RenderStates {
            depth_func: Compare::Gequal,
            cull: Cull::Both,
            front_face: FrontFace::Cw,
            blend_factors: Some([BlendFactor::One, BlendFactor::One]),
            blend_alpha_factors: Some([BlendFactor::Zero, BlendFactor::One]),
            blend_equation: BlendEquation::ReverseSubtract,
            blend_color: [1.0, 0.0, 0.2, 1.0],
            color_write: [false, true, true, true],
            alpha_func: Some(Compare::Lequal),
            alpha_ref: 0.25,
            polygon_mode: PolygonMode::Line,
            line_width: 3.0,
            polygon_offset: Some([1.0, 2.0]),
            depth_range: [0.25, 0.75],
            depth_write: false,
            stencil: Some(Stencil {
                func: Compare::Notequal,
                reference: 3,
                mask: 0x0f,
                fail: StencilOp::Zero,
                depth_fail: StencilOp::IncrWrap,
                pass: StencilOp::Invert,
                write_mask: 0xf0,
            }),
            ..RenderStates::default()
        };
        let xml = format!(
            "<RmGLPass><RmRenderStateBlock>{}</RmRenderStateBlock></RmGLPass>",
            super::xml(&write_render_states(&st), "RENDER_STATE")
        );
        let doc = roxmltree::Document::parse(&xml).unwrap();
        let (back, warnings) = render_states(doc.root_element());
        assert!(warnings.is_empty(), "{warnings:?}");
        let blend_color = back.blend_color;
        assert!(blend_color.iter().zip(st.blend_color).all(|(a, b)| (a - b).abs() < 0.003));
        assert_eq!(RenderStates { blend_color: st.blend_color, clear_color: st.clear_color, ..back }, st);
    }

    #[test]
    fn colours_unpack_red_first_and_samplers_read_their_enumerations() {
        assert_eq!(decode_color(0x0000_00ff), [1.0, 0.0, 0.0, 0.0]);
        assert_eq!(encode_color(decode_color(0x7f20_4080)), 0x7f20_4080);
        let xml = "<RmTextureObject>\
            <RmState NAME=\"GL_TextureWrapS\" STATE=\"1\" VALUE=\"5\"/>\
            <RmState NAME=\"GL_TextureWrapT\" STATE=\"2\" VALUE=\"5\"/>\
            <RmState NAME=\"GL_TextureMinify\" STATE=\"4\" VALUE=\"0\"/>\
            <RmState NAME=\"GL_TextureMaxAnisotropyEXT\" STATE=\"7\" VALUE=\"8\"/></RmTextureObject>";
        let doc = roxmltree::Document::parse(xml).unwrap();
        let (s, warnings) = sampler_states(doc.root_element());
        assert!(warnings.is_empty(), "{warnings:?}");
        assert_eq!((s.wrap, s.filter, s.anisotropy), (Wrap::Mirror, Filter::Nearest, 8.0));
        for sampler in [
            SamplerState { filter: Filter::Linear, wrap: Wrap::Clamp, anisotropy: 4.0 },
            SamplerState::default(),
        ] {
            let xml = format!(
                "<RmTextureObject>{}</RmTextureObject>",
                super::xml(&write_sampler_states(&sampler), "SAMPLER_STATE")
            );
            let doc = roxmltree::Document::parse(&xml).unwrap();
            assert_eq!(sampler_states(doc.root_element()), (sampler, vec![]));
        }
    }
}
