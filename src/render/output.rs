//! Output modes: what a frame's pixels hold. This table is the one place a mode is defined;
//! the renderer, the command line (`render --output`, `show --debug`), the viewer's menu,
//! `relieflab list` and CI's shader validation all read it.
//!
//! The harness compiles every pass with two defines inserted after its `#version` line:
//! `RELIEFLAB_OUTPUT` set to the mode's [`value`](OutputMode::value), and the mode's own
//! name, e.g. `RELIEFLAB_OUTPUT_HIT`. Shaders test the name
//! (`#if defined(RELIEFLAB_OUTPUT_HIT)`), never the number, and fall through to colour when
//! none is defined, so each file also compiles on its own.
//!
//! | mode | define | target | a pixel |
//! | --- | --- | --- | --- |
//! | `color` | `RELIEFLAB_OUTPUT_COLOR` | RGBA8 | the shaded colour |
//! | `hit` | `RELIEFLAB_OUTPUT_HIT` | RGBA32F | (u, v, depth, height-map fetches) of the surface point the ray hit |
//! | `steps` | `RELIEFLAB_OUTPUT_STEPS` | RGBA32F | (height-map fetches, 0, 0, 1) |
//! | `normal` | `RELIEFLAB_OUTPUT_NORMAL` | RGBA8 | the shading normal N' at the hit, tangent space, packed as N'·½ + ½ |
//! | `shadow` | `RELIEFLAB_OUTPUT_SHADOW` | RGBA8 | the light that reaches the hit: 1 lit, 0 in shadow |
//! | `probe` | `RELIEFLAB_OUTPUT_PROBE` | RGBA32F | the fetch numbered `relieflab_probe_index`: (u, v, ray depth, 2·kind + depth read) |
//!
//! **The probe.** A technique reports every height-map fetch it makes through one macro,
//! `RELIEFLAB_PROBE(kind, uv, ray_depth, map_depth)`, with kind one of `RELIEFLAB_LINEAR`,
//! `RELIEFLAB_BINARY`, `RELIEFLAB_SECANT`, `RELIEFLAB_CONE`, `RELIEFLAB_SHADOW`. Each
//! shader defines it empty when it is not defined already (so its arguments vanish and the
//! file compiles on its own, and every other mode is unchanged); in `probe` mode the
//! harness defines it first ([`PROBE_PRELUDE`]) to keep the fetch whose number is the
//! uniform `relieflab_probe_index`, and writes it as the fragment's colour after `main`.
//! [`Renderer::probe`](super::Renderer::probe) draws one pixel once per index: the
//! sequence of fetches the real shader made there.
//!
//! Float targets are cleared to [`NO_HIT`], which no hit can produce (depth is in [0, 1]
//! and fetches are never negative).

/// What a frame's pixels hold. The discriminants are the values of `RELIEFLAB_OUTPUT`;
/// they are written out so that reordering the variants changes nothing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "native", derive(clap::ValueEnum))]
pub enum OutputMode {
    /// The picture.
    Color = 0,
    /// (u, v, depth, fetches) of the hit, as floats (OpenEXR from `render`).
    Hit = 1,
    /// Height-map fetches per pixel (a heat map).
    Steps = 2,
    /// The shading normal at the hit, packed as a normal map.
    Normal = 3,
    /// The light reaching the hit: white lit, black in shadow.
    Shadow = 4,
    /// One fetch of one pixel, for `relieflab inspect` (not a picture: not in
    /// [`OutputMode::ALL`], the menus or `--output`).
    #[cfg_attr(feature = "native", value(skip))]
    Probe = 5,
}

/// What a probed fetch was for (the `kind` of `RELIEFLAB_PROBE`), in the order of their
/// values in the shaders.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FetchKind {
    /// A step of a linear search (relief, POM, steep parallax; parallax's one read).
    Linear = 0,
    /// A halving of a binary search.
    Binary = 1,
    /// A secant (POM's segment) or other refinement by interpolation.
    Secant = 2,
    /// A cone step (cone step mapping, relaxed cones).
    Cone = 3,
    /// A sample of the shadow ray toward the light.
    Shadow = 4,
}

impl FetchKind {
    pub const ALL: [FetchKind; 5] =
        [FetchKind::Linear, FetchKind::Binary, FetchKind::Secant, FetchKind::Cone, FetchKind::Shadow];

    /// The kind's value in `RELIEFLAB_PROBE`'s encoding.
    pub fn of_value(value: u32) -> Option<FetchKind> {
        FetchKind::ALL.get(value as usize).copied()
    }

    /// Its name in the CSV and on plots.
    pub fn name(self) -> &'static str {
        match self {
            FetchKind::Linear => "linear",
            FetchKind::Binary => "binary",
            FetchKind::Secant => "secant",
            FetchKind::Cone => "cone",
            FetchKind::Shadow => "shadow",
        }
    }
}

/// The uniform that says which fetch the probe keeps.
pub const PROBE_INDEX: &str = "relieflab_probe_index";

/// What the harness puts before a fragment shader's code in `probe` mode (after its
/// `#version` and the mode's defines): the kinds, the kept sample, `RELIEFLAB_PROBE`.
/// The sample's fourth component is `2·kind + map_depth` (the depth read clamped to
/// [0, 1]); −1 when the pixel made fewer fetches than the index.
pub const PROBE_PRELUDE: &str = "\
const float RELIEFLAB_LINEAR = 0.0;
const float RELIEFLAB_BINARY = 1.0;
const float RELIEFLAB_SECANT = 2.0;
const float RELIEFLAB_CONE = 3.0;
const float RELIEFLAB_SHADOW = 4.0;
uniform float relieflab_probe_index;
float relieflab_probe_count = 0.0;
vec4 relieflab_probe_sample = vec4(0.0, 0.0, 0.0, -1.0);
void relieflab_probe(float kind, vec2 uv, float ray_depth, float map_depth)
{
    if (relieflab_probe_count == relieflab_probe_index)
        relieflab_probe_sample = vec4(uv, ray_depth, 2.0 * kind + clamp(map_depth, 0.0, 1.0));
    relieflab_probe_count += 1.0;
}
#define RELIEFLAB_PROBE(kind, uv, ray_depth, map_depth) relieflab_probe(kind, uv, ray_depth, map_depth)
";

/// What `main` is followed by in `probe` mode: the kept sample is the fragment's colour.
pub const PROBE_OUTPUT: &str = "gl_FragColor = relieflab_probe_sample;";

/// How a mode's pixels become a picture a person looks at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Picture {
    /// The pixels are colours already (clamped to [0, 1]).
    AsIs,
    /// Channel `channel` on a heat scale from 0 to `top` (None: the largest value), with
    /// its `unit` under the scale.
    Heat { channel: usize, top: Option<f32>, unit: &'static str },
}

/// The clear value of `hit` and `steps` targets: a pixel no fragment wrote.
pub const NO_HIT: f32 = -1.0;

impl OutputMode {
    /// Every mode, in the order menus list them.
    pub const ALL: [OutputMode; 5] =
        [OutputMode::Color, OutputMode::Hit, OutputMode::Steps, OutputMode::Normal, OutputMode::Shadow];

    /// The define that carries the mode's value.
    pub const DEFINE: &'static str = "RELIEFLAB_OUTPUT";

    /// The name on the command line and in scripts.
    pub fn name(self) -> &'static str {
        match self {
            OutputMode::Color => "color",
            OutputMode::Hit => "hit",
            OutputMode::Steps => "steps",
            OutputMode::Normal => "normal",
            OutputMode::Shadow => "shadow",
            OutputMode::Probe => "probe",
        }
    }

    /// What the viewer's menu calls it.
    pub fn title(self) -> &'static str {
        match self {
            OutputMode::Color => "picture",
            OutputMode::Hit => "hit depth",
            OutputMode::Steps => "steps: heat map of height-map fetches",
            OutputMode::Normal => "normals at the hit",
            OutputMode::Shadow => "shadow mask",
            OutputMode::Probe => "probe: one pixel's fetches",
        }
    }

    /// What a pixel holds, in a sentence (`relieflab list`, `--help`).
    pub fn doc(self) -> &'static str {
        match self {
            OutputMode::Color => "the shaded colour (PNG)",
            OutputMode::Hit => {
                "(u, v, depth, fetches) of the hit as floats, -1 where nothing was drawn (OpenEXR)"
            }
            OutputMode::Steps => "height-map fetches per pixel (a heat-map PNG with its scale)",
            OutputMode::Normal => "the shading normal at the hit, tangent space, packed as a normal map",
            OutputMode::Shadow => "the light reaching the hit: white lit, black in shadow",
            OutputMode::Probe => "one height-map fetch: (u, v, ray depth, 2 kind + depth read), for inspect",
        }
    }

    /// The value of [`OutputMode::DEFINE`] for this mode.
    pub fn value(self) -> u32 {
        self as u32
    }

    /// The mode's own define, e.g. `RELIEFLAB_OUTPUT_HIT`, which shaders test.
    pub fn define(self) -> String {
        format!("{}_{}", Self::DEFINE, self.name().to_ascii_uppercase())
    }

    /// The defines the harness inserts for this mode, in order.
    pub fn defines(self) -> [(String, String); 2] {
        let value = self.value().to_string();
        [(Self::DEFINE.to_owned(), value.clone()), (self.define(), value)]
    }

    /// Whether `effect`'s shaders can draw this mode: the colour always; the others only
    /// when a shader tests [`OutputMode::DEFINE`] (the catalog's techniques do; imported
    /// RenderMonkey effects and most users' own shaders do not, and would draw their
    /// colour as if it were hits).
    pub fn drawn_by(self, effect: &crate::effect::Effect) -> bool {
        self == OutputMode::Color
            || effect
                .passes
                .iter()
                .any(|p| p.vertex.text.contains(Self::DEFINE) || p.fragment.text.contains(Self::DEFINE))
    }

    /// Whether the mode's pixels are floats beyond [0, 1] (an RGBA32F target).
    pub fn is_float(self) -> bool {
        matches!(self, OutputMode::Hit | OutputMode::Steps | OutputMode::Probe)
    }

    /// The file `relieflab render --output` writes: OpenEXR for the raw hits, PNG else.
    pub fn file_format(self) -> crate::files::Format {
        match self {
            OutputMode::Hit => crate::files::Format::Exr,
            _ => crate::files::Format::Png,
        }
    }

    /// How the mode's pixels are shown.
    pub fn picture(self) -> Picture {
        match self {
            OutputMode::Steps => Picture::Heat { channel: 0, top: None, unit: "fetches" },
            // Channel 2 is the depth: 0 at the polygon, 1 at the deepest.
            OutputMode::Hit => Picture::Heat { channel: 2, top: Some(1.0), unit: "depth" },
            OutputMode::Color | OutputMode::Normal | OutputMode::Shadow | OutputMode::Probe => Picture::AsIs,
        }
    }

    /// What a heat-map caption says the picture shows.
    pub fn quantity(self) -> &'static str {
        match self {
            OutputMode::Steps => "height-map fetches",
            OutputMode::Hit => "hit depth",
            OutputMode::Color => "colour",
            OutputMode::Normal => "normals at the hit",
            OutputMode::Shadow => "shadow mask",
            OutputMode::Probe => "fetches",
        }
    }

    /// The mode of this name.
    pub fn parse(name: &str) -> Option<OutputMode> {
        OutputMode::ALL.into_iter().find(|m| m.name() == name)
    }

    /// The names, for messages.
    pub fn names() -> Vec<&'static str> {
        OutputMode::ALL.iter().map(|m| m.name()).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_mode_is_listed_once_with_its_own_value_and_define() {
        for (k, a) in OutputMode::ALL.iter().enumerate() {
            assert_eq!(OutputMode::parse(a.name()), Some(*a));
            for b in &OutputMode::ALL[k + 1..] {
                assert_ne!(a.value(), b.value());
                assert_ne!(a.define(), b.define());
            }
        }
        assert_eq!(OutputMode::Hit.define(), "RELIEFLAB_OUTPUT_HIT");
    }
}
