//! Predefined variables: RenderMonkey's semantics, filled by the harness every frame.

/// A RenderMonkey predefined-variable semantic (spelled as RenderMonkey spells it), plus
/// `LightPosition`, relieflab's name for the scene light that `--light` and the viewer move.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Semantic {
    World,
    WorldInverse,
    WorldTranspose,
    WorldInverseTranspose,
    View,
    ViewInverse,
    Projection,
    ViewProjection,
    WorldView,
    WorldViewProjection,
    ViewPosition,
    ViewDirection,
    ViewportDimensions,
    Time0X,
    LightPosition,
}

const ALL: [(Semantic, &str); 15] = [
    (Semantic::World, "World"),
    (Semantic::WorldInverse, "WorldInverse"),
    (Semantic::WorldTranspose, "WorldTranspose"),
    (Semantic::WorldInverseTranspose, "WorldInverseTranspose"),
    (Semantic::View, "View"),
    (Semantic::ViewInverse, "ViewInverse"),
    (Semantic::Projection, "Projection"),
    (Semantic::ViewProjection, "ViewProjection"),
    (Semantic::WorldView, "WorldView"),
    (Semantic::WorldViewProjection, "WorldViewProjection"),
    (Semantic::ViewPosition, "ViewPosition"),
    (Semantic::ViewDirection, "ViewDirection"),
    (Semantic::ViewportDimensions, "ViewportDimensions"),
    (Semantic::Time0X, "Time0_X"),
    (Semantic::LightPosition, "LightPosition"),
];

impl Semantic {
    pub fn parse(name: &str) -> Option<Semantic> {
        ALL.iter().find(|(_, n)| *n == name).map(|(s, _)| *s)
    }

    pub fn name(self) -> &'static str {
        ALL.iter().find(|(s, _)| *s == self).map(|(_, n)| *n).unwrap_or("?")
    }

    pub fn names() -> Vec<&'static str> {
        ALL.iter().map(|(_, n)| *n).collect()
    }

    /// GLSL uniform types (GL enums) this semantic can feed.
    pub fn gl_types(self) -> &'static [u32] {
        use Semantic::*;
        match self {
            ViewPosition | ViewDirection | LightPosition => &[glow::FLOAT_VEC4, glow::FLOAT_VEC3],
            ViewportDimensions => &[glow::FLOAT_VEC2],
            Time0X => &[glow::FLOAT],
            _ => &[glow::FLOAT_MAT4],
        }
    }
}
