//! Fixed-function render states a pass sets before drawing (the manifest's `[states]`, a
//! RenderMonkey pass's numbered states), with their OpenGL enums.

use serde::{Deserialize, Serialize};

/// What a pass that draws into a render target clears first (RenderMonkey's
/// `COLOR_CLEAR` and `DEPTH_CLEAR` of the pass's `RmRenderTarget`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum TargetClear {
    #[default]
    All,
    Color,
    Depth,
    None,
}

/// Fixed-function state a pass sets before drawing. Everything a pass does not set takes
/// OpenGL's default, whatever the pass before it left.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(default, deny_unknown_fields)]
pub struct RenderStates {
    pub depth_test: bool,
    /// Whether the pass writes depth.
    pub depth_write: bool,
    /// The depth comparison: `less` (OpenGL's default) or `lequal` (Direct3D's, and
    /// RenderMonkey's: a later pass over the same geometry passes), or any of
    /// never, equal, greater, notequal, gequal, always.
    pub depth_func: Compare,
    pub cull: Cull,
    /// Which winding faces the camera: `ccw` (OpenGL's default) or `cw`.
    pub front_face: FrontFace,
    /// `none`, `alpha` (src·a + dst·(1 − a)) or `additive` (src + dst).
    pub blend: Blend,
    /// Blending with these source and destination factors instead (`src_alpha`,
    /// `one_minus_src_alpha`, …: OpenGL's names in lower case without `GL_`).
    pub blend_factors: Option<[BlendFactor; 2]>,
    /// Separate factors for alpha (default: `blend_factors`).
    pub blend_alpha_factors: Option<[BlendFactor; 2]>,
    pub blend_equation: BlendEquation,
    /// The constant colour of the `constant_*` factors.
    pub blend_color: [f32; 4],
    /// Which of red, green, blue and alpha the pass writes.
    pub color_write: [bool; 4],
    /// The fixed-function alpha test: fragments whose alpha fails `alpha_func` against
    /// `alpha_ref` are discarded (none: no test).
    pub alpha_func: Option<Compare>,
    pub alpha_ref: f32,
    /// `fill`, `line` (wireframe) or `point`, for both faces.
    pub polygon_mode: PolygonMode,
    /// The width of lines in pixels (`polygon_mode = "line"`).
    pub line_width: f32,
    /// Depth offset (factor, units) of every polygon, as glPolygonOffset: an outline
    /// pass over the same model.
    pub polygon_offset: Option<[f32; 2]>,
    /// The stencil test (none: off). The stencil is cleared to 0 with the depth.
    pub stencil: Option<Stencil>,
    /// Window depths the near and far planes map to, as glDepthRange (OpenGL's [0, 1]).
    pub depth_range: [f32; 2],
    /// Background colour the target is cleared to before the first pass.
    pub clear_color: [f32; 4],
}

/// The stencil test and what it writes, as glStencilFunc, glStencilOp and glStencilMask
/// take them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(default, deny_unknown_fields)]
pub struct Stencil {
    pub func: Compare,
    /// The reference value (0–255).
    pub reference: u8,
    /// The bits compared.
    pub mask: u8,
    /// What the stencil test's failing, the depth test's failing and both passing do.
    pub fail: StencilOp,
    pub depth_fail: StencilOp,
    pub pass: StencilOp,
    /// The bits written.
    pub write_mask: u8,
}

impl Default for Stencil {
    fn default() -> Self {
        Stencil {
            func: Compare::Always,
            reference: 0,
            mask: 0xff,
            fail: StencilOp::Keep,
            depth_fail: StencilOp::Keep,
            pass: StencilOp::Keep,
            write_mask: 0xff,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum StencilOp {
    #[default]
    Keep,
    Zero,
    Replace,
    Incr,
    Decr,
    Invert,
    IncrWrap,
    DecrWrap,
}

impl StencilOp {
    /// In Direct3D's order (D3DSTENCILOP 1–8), which RenderMonkey's values may follow.
    pub const ALL: [StencilOp; 8] = [
        StencilOp::Keep,
        StencilOp::Zero,
        StencilOp::Replace,
        StencilOp::Incr,
        StencilOp::Decr,
        StencilOp::Invert,
        StencilOp::IncrWrap,
        StencilOp::DecrWrap,
    ];

    pub fn gl(self) -> u32 {
        match self {
            StencilOp::Keep => glow::KEEP,
            StencilOp::Zero => glow::ZERO,
            StencilOp::Replace => glow::REPLACE,
            StencilOp::Incr => glow::INCR,
            StencilOp::Decr => glow::DECR,
            StencilOp::Invert => glow::INVERT,
            StencilOp::IncrWrap => glow::INCR_WRAP,
            StencilOp::DecrWrap => glow::DECR_WRAP,
        }
    }
}

impl Default for RenderStates {
    fn default() -> Self {
        RenderStates {
            depth_test: true,
            depth_write: true,
            depth_func: Compare::Less,
            cull: Cull::Back,
            front_face: FrontFace::Ccw,
            blend: Blend::None,
            blend_factors: None,
            blend_alpha_factors: None,
            blend_equation: BlendEquation::Add,
            blend_color: [0.0; 4],
            color_write: [true; 4],
            alpha_func: None,
            alpha_ref: 0.0,
            polygon_mode: PolygonMode::Fill,
            line_width: 1.0,
            polygon_offset: None,
            stencil: None,
            depth_range: [0.0, 1.0],
            clear_color: [0.10, 0.10, 0.12, 1.0],
        }
    }
}

impl RenderStates {
    /// The (source, destination) factors for colour and for alpha, or None when the pass
    /// does not blend.
    pub fn blending(&self) -> Option<([BlendFactor; 2], [BlendFactor; 2])> {
        let rgb = match (self.blend_factors, self.blend) {
            (Some(f), _) => f,
            (None, Blend::None) => return None,
            (None, Blend::Alpha) => [BlendFactor::SrcAlpha, BlendFactor::OneMinusSrcAlpha],
            (None, Blend::Additive) => [BlendFactor::One, BlendFactor::One],
        };
        Some((rgb, self.blend_alpha_factors.unwrap_or(rgb)))
    }
}

/// A comparison of the depth or alpha test.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Compare {
    Never,
    #[default]
    Less,
    Equal,
    Lequal,
    Greater,
    Notequal,
    Gequal,
    Always,
}

impl Compare {
    pub const ALL: [Compare; 8] = [
        Compare::Never,
        Compare::Less,
        Compare::Equal,
        Compare::Lequal,
        Compare::Greater,
        Compare::Notequal,
        Compare::Gequal,
        Compare::Always,
    ];

    pub fn gl(self) -> u32 {
        match self {
            Compare::Never => glow::NEVER,
            Compare::Less => glow::LESS,
            Compare::Equal => glow::EQUAL,
            Compare::Lequal => glow::LEQUAL,
            Compare::Greater => glow::GREATER,
            Compare::Notequal => glow::NOTEQUAL,
            Compare::Gequal => glow::GEQUAL,
            Compare::Always => glow::ALWAYS,
        }
    }

    /// The GLSL operator, for the alpha test's `value OP reference` (never and always
    /// as constant conditions).
    pub fn glsl(self) -> &'static str {
        match self {
            Compare::Never => "never",
            Compare::Less => "<",
            Compare::Equal => "==",
            Compare::Lequal => "<=",
            Compare::Greater => ">",
            Compare::Notequal => "!=",
            Compare::Gequal => ">=",
            Compare::Always => "always",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Blend {
    #[default]
    None,
    Alpha,
    Additive,
}

/// OpenGL's blend factors.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BlendFactor {
    Zero,
    One,
    SrcColor,
    OneMinusSrcColor,
    DstColor,
    OneMinusDstColor,
    SrcAlpha,
    OneMinusSrcAlpha,
    DstAlpha,
    OneMinusDstAlpha,
    ConstantColor,
    OneMinusConstantColor,
    ConstantAlpha,
    OneMinusConstantAlpha,
    SrcAlphaSaturate,
}

impl BlendFactor {
    /// In RenderMonkey's order (its `VALUE`s count from 1 in this order).
    pub const ALL: [BlendFactor; 15] = [
        BlendFactor::Zero,
        BlendFactor::One,
        BlendFactor::SrcColor,
        BlendFactor::OneMinusSrcColor,
        BlendFactor::DstColor,
        BlendFactor::OneMinusDstColor,
        BlendFactor::SrcAlpha,
        BlendFactor::OneMinusSrcAlpha,
        BlendFactor::DstAlpha,
        BlendFactor::OneMinusDstAlpha,
        BlendFactor::ConstantColor,
        BlendFactor::OneMinusConstantColor,
        BlendFactor::ConstantAlpha,
        BlendFactor::OneMinusConstantAlpha,
        BlendFactor::SrcAlphaSaturate,
    ];

    pub fn gl(self) -> u32 {
        match self {
            BlendFactor::Zero => glow::ZERO,
            BlendFactor::One => glow::ONE,
            BlendFactor::SrcColor => glow::SRC_COLOR,
            BlendFactor::OneMinusSrcColor => glow::ONE_MINUS_SRC_COLOR,
            BlendFactor::DstColor => glow::DST_COLOR,
            BlendFactor::OneMinusDstColor => glow::ONE_MINUS_DST_COLOR,
            BlendFactor::SrcAlpha => glow::SRC_ALPHA,
            BlendFactor::OneMinusSrcAlpha => glow::ONE_MINUS_SRC_ALPHA,
            BlendFactor::DstAlpha => glow::DST_ALPHA,
            BlendFactor::OneMinusDstAlpha => glow::ONE_MINUS_DST_ALPHA,
            BlendFactor::ConstantColor => glow::CONSTANT_COLOR,
            BlendFactor::OneMinusConstantColor => glow::ONE_MINUS_CONSTANT_COLOR,
            BlendFactor::ConstantAlpha => glow::CONSTANT_ALPHA,
            BlendFactor::OneMinusConstantAlpha => glow::ONE_MINUS_CONSTANT_ALPHA,
            BlendFactor::SrcAlphaSaturate => glow::SRC_ALPHA_SATURATE,
        }
    }

    /// The manifest's spelling.
    pub fn name(self) -> &'static str {
        const NAMES: [&str; 15] = [
            "zero",
            "one",
            "src_color",
            "one_minus_src_color",
            "dst_color",
            "one_minus_dst_color",
            "src_alpha",
            "one_minus_src_alpha",
            "dst_alpha",
            "one_minus_dst_alpha",
            "constant_color",
            "one_minus_constant_color",
            "constant_alpha",
            "one_minus_constant_alpha",
            "src_alpha_saturate",
        ];
        NAMES[BlendFactor::ALL.iter().position(|f| *f == self).unwrap_or(0)]
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum BlendEquation {
    #[default]
    Add,
    Subtract,
    ReverseSubtract,
    Min,
    Max,
}

impl BlendEquation {
    pub fn gl(self) -> u32 {
        match self {
            BlendEquation::Add => glow::FUNC_ADD,
            BlendEquation::Subtract => glow::FUNC_SUBTRACT,
            BlendEquation::ReverseSubtract => glow::FUNC_REVERSE_SUBTRACT,
            BlendEquation::Min => glow::MIN,
            BlendEquation::Max => glow::MAX,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Cull {
    None,
    #[default]
    Back,
    Front,
    /// Both faces: the pass draws no triangles (only points and lines would pass).
    Both,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum FrontFace {
    #[default]
    Ccw,
    Cw,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum PolygonMode {
    #[default]
    Fill,
    Line,
    Point,
}
