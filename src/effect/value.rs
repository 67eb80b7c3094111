//! Values of artist-editable variables and the types a manifest may declare.

use std::fmt;

/// The declared type of an artist-editable variable (RenderMonkey's `float`, `int`,
/// `bool`, `vec2`…`vec4`, and `color`, an RGBA `vec4` shown as a colour picker).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ValueType {
    Float,
    Int,
    Bool,
    Vec2,
    Vec3,
    Vec4,
    Color,
    /// Column-major matrices: 4, 9 or 16 numbers (RenderMonkey's matrix variables).
    Mat2,
    Mat3,
    Mat4,
    /// Integer and boolean vectors (`ivec3`, `bvec2`), given as numbers (0 is false).
    IVec2,
    IVec3,
    IVec4,
    BVec2,
    BVec3,
    BVec4,
}

pub const TYPE_NAMES: [&str; 16] = [
    "float", "int", "bool", "vec2", "vec3", "vec4", "color", "mat2", "mat3", "mat4", "ivec2", "ivec3",
    "ivec4", "bvec2", "bvec3", "bvec4",
];

impl ValueType {
    pub fn parse(name: &str) -> Option<ValueType> {
        Some(match name {
            "float" => ValueType::Float,
            "int" => ValueType::Int,
            "bool" => ValueType::Bool,
            "vec2" => ValueType::Vec2,
            "vec3" => ValueType::Vec3,
            "vec4" => ValueType::Vec4,
            "color" => ValueType::Color,
            "mat2" => ValueType::Mat2,
            "mat3" => ValueType::Mat3,
            "mat4" => ValueType::Mat4,
            "ivec2" => ValueType::IVec2,
            "ivec3" => ValueType::IVec3,
            "ivec4" => ValueType::IVec4,
            "bvec2" => ValueType::BVec2,
            "bvec3" => ValueType::BVec3,
            "bvec4" => ValueType::BVec4,
            _ => return None,
        })
    }

    pub fn name(self) -> &'static str {
        match self {
            ValueType::Float => "float",
            ValueType::Int => "int",
            ValueType::Bool => "bool",
            ValueType::Vec2 => "vec2",
            ValueType::Vec3 => "vec3",
            ValueType::Vec4 => "vec4",
            ValueType::Color => "color",
            ValueType::Mat2 => "mat2",
            ValueType::Mat3 => "mat3",
            ValueType::Mat4 => "mat4",
            ValueType::IVec2 => "ivec2",
            ValueType::IVec3 => "ivec3",
            ValueType::IVec4 => "ivec4",
            ValueType::BVec2 => "bvec2",
            ValueType::BVec3 => "bvec3",
            ValueType::BVec4 => "bvec4",
        }
    }

    /// Number of float components of one value (1 for the scalars).
    pub fn width(self) -> usize {
        self.components().unwrap_or(1)
    }

    /// Number of float components of a vector type.
    fn components(self) -> Option<usize> {
        match self {
            ValueType::Vec2 | ValueType::IVec2 | ValueType::BVec2 => Some(2),
            ValueType::Vec3 | ValueType::IVec3 | ValueType::BVec3 => Some(3),
            ValueType::Vec4 | ValueType::Color | ValueType::IVec4 | ValueType::BVec4 => Some(4),
            ValueType::Mat2 => Some(4),
            ValueType::Mat3 => Some(9),
            ValueType::Mat4 => Some(16),
            _ => None,
        }
    }

    /// GLSL uniform types (GL enums) a variable of this type may feed.
    pub fn gl_types(self) -> &'static [u32] {
        match self {
            ValueType::Float => &[glow::FLOAT],
            ValueType::Int => &[glow::INT],
            ValueType::Bool => &[glow::BOOL, glow::INT],
            ValueType::Vec2 => &[glow::FLOAT_VEC2],
            ValueType::Vec3 => &[glow::FLOAT_VEC3],
            ValueType::Vec4 => &[glow::FLOAT_VEC4],
            ValueType::Color => &[glow::FLOAT_VEC4, glow::FLOAT_VEC3],
            ValueType::Mat2 => &[glow::FLOAT_MAT2],
            ValueType::Mat3 => &[glow::FLOAT_MAT3],
            ValueType::Mat4 => &[glow::FLOAT_MAT4],
            ValueType::IVec2 => &[glow::INT_VEC2],
            ValueType::IVec3 => &[glow::INT_VEC3],
            ValueType::IVec4 => &[glow::INT_VEC4],
            ValueType::BVec2 => &[glow::BOOL_VEC2, glow::INT_VEC2],
            ValueType::BVec3 => &[glow::BOOL_VEC3, glow::INT_VEC3],
            ValueType::BVec4 => &[glow::BOOL_VEC4, glow::INT_VEC4],
        }
    }

    /// Converts a TOML value; vectors are arrays of numbers, a colour may omit alpha.
    pub fn from_toml(self, v: &toml::Value) -> Result<Value, ValueError> {
        match (self, v) {
            (ValueType::Float, v) => toml_number(v).map(Value::Float),
            (ValueType::Int, toml::Value::Integer(i)) => {
                i32::try_from(*i).map(Value::Int).map_err(|_| ValueError::IntRange(*i))
            }
            (ValueType::Bool, toml::Value::Boolean(b)) => Ok(Value::Bool(*b)),
            (t, toml::Value::Array(items)) if t.components().is_some() => {
                let floats = items.iter().map(toml_number).collect::<Result<Vec<f32>, _>>()?;
                self.value_of_components(&floats)
            }
            (t, v) => Err(ValueError::WrongType { ty: t.name(), found: v.to_string() }),
        }
    }

    fn value_of_components(self, c: &[f32]) -> Result<Value, ValueError> {
        let want = self.components().unwrap_or(1);
        match (self, c.len()) {
            (ValueType::Color, 3) => Ok(Value::Vector(vec![c[0], c[1], c[2], 1.0])),
            (_, n) if n == want => Ok(Value::Vector(c.to_vec())),
            (ValueType::Color, n) => Err(ValueError::ColorComponents(n)),
            (_, n) => Err(ValueError::Components { ty: self.name(), want, found: n }),
        }
    }

    /// Parses command-line text: `0.5`, `3`, `true`, `0.1,0.2,0.3`.
    ///
    /// ```
    /// use relieflab::effect::{Value, ValueType};
    /// assert_eq!(ValueType::Float.parse_text("0.5"), Ok(Value::Float(0.5)));
    /// // A colour given as RGB gets alpha 1.
    /// assert_eq!(ValueType::Color.parse_text("1,0,0"), Ok(Value::Vector(vec![1.0, 0.0, 0.0, 1.0])));
    /// assert!(ValueType::Vec3.parse_text("1,2").is_err());
    /// ```
    pub fn parse_text(self, text: &str) -> Result<Value, ValueError> {
        let text = text.trim();
        match self {
            ValueType::Float => Ok(Value::Float(crate::number::parse(text)?)),
            ValueType::Int => text.parse().map(Value::Int).map_err(|_| ValueError::NotAnInt(text.to_owned())),
            ValueType::Bool => match text {
                "true" | "1" | "on" => Ok(Value::Bool(true)),
                "false" | "0" | "off" => Ok(Value::Bool(false)),
                _ => Err(ValueError::NotABool(text.to_owned())),
            },
            _ => {
                let floats = text.split(',').map(crate::number::parse).collect::<Result<Vec<_>, _>>()?;
                self.value_of_components(&floats)
            }
        }
    }
}

/// A finite number from TOML (integer or float).
pub fn toml_number(v: &toml::Value) -> Result<f32, ValueError> {
    match v {
        toml::Value::Float(f) if (*f as f32).is_finite() => Ok(*f as f32),
        toml::Value::Float(f) => Err(ValueError::NotFinite(*f)),
        toml::Value::Integer(i) => Ok(*i as f32),
        _ => Err(ValueError::NotANumber(v.to_string())),
    }
}

/// What is wrong with a variable's value (a manifest's, or `--set`'s).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ValueError {
    #[error(transparent)]
    Number(#[from] crate::number::NumberError),
    #[error("{0} is not a finite number")]
    NotFinite(f64),
    #[error("expected a number, found {0}")]
    NotANumber(String),
    #[error("{0} does not fit an int")]
    IntRange(i64),
    #[error("`{0}` is not an int")]
    NotAnInt(String),
    #[error("`{0}` is not a bool (true/false)")]
    NotABool(String),
    #[error("expected a {ty} value, found {found}")]
    WrongType { ty: &'static str, found: String },
    #[error("a color takes 3 or 4 components (r,g,b or r,g,b,a), found {0}")]
    ColorComponents(usize),
    #[error("a {ty} takes {want} components, found {found}")]
    Components { ty: &'static str, want: usize, found: usize },
    #[error("{value} is below the minimum {min}")]
    BelowMinimum { value: String, min: String },
    #[error("{value} is above the maximum {max}")]
    AboveMaximum { value: String, max: String },
}

/// A variable's value.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Float(f32),
    Int(i32),
    Bool(bool),
    /// vec2, vec3, vec4 or colour components.
    Vector(Vec<f32>),
}

impl Value {
    /// The components as floats (bool: 0/1).
    pub fn components(&self) -> Vec<f32> {
        match self {
            Value::Float(f) => vec![*f],
            Value::Int(i) => vec![*i as f32],
            Value::Bool(b) => vec![if *b { 1.0 } else { 0.0 }],
            Value::Vector(v) => v.clone(),
        }
    }

    pub fn as_f32(&self) -> f32 {
        self.components()[0]
    }
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Float(x) => write!(f, "{x}"),
            Value::Int(i) => write!(f, "{i}"),
            Value::Bool(b) => write!(f, "{b}"),
            Value::Vector(v) => {
                let parts: Vec<String> = v.iter().map(|x| x.to_string()).collect();
                write!(f, "({})", parts.join(", "))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_and_toml_agree() {
        let t = ValueType::Vec3;
        let a = t.parse_text("0.5, 1, 2").unwrap();
        let b = t.from_toml(&toml::Value::Array(vec![0.5.into(), 1.into(), 2.0.into()])).unwrap();
        assert_eq!(a, b);
        assert_eq!(
            ValueType::Vec3.parse_text("1,2"),
            Err(ValueError::Components { ty: "vec3", want: 3, found: 2 })
        );
        assert_eq!(ValueType::Color.parse_text("0.5"), Err(ValueError::ColorComponents(1)));
        assert!(matches!(
            ValueType::Float.from_toml(&toml::Value::Float(f64::NAN)),
            Err(ValueError::NotFinite(f)) if f.is_nan()
        ));
        assert!(matches!(
            ValueType::Vec2.parse_text("1,inf"),
            Err(ValueError::Number(crate::number::NumberError::NotFinite(_)))
        ));
        assert_eq!(ValueType::Color.parse_text("1,0,0").unwrap(), Value::Vector(vec![1.0, 0.0, 0.0, 1.0]));
        assert!(ValueType::Int.from_toml(&toml::Value::Float(1.5)).is_err());
    }
}
