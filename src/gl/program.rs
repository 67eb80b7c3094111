//! GLSL programs. The loader may insert `#define`s after a file's `#version` line; it then
//! emits `#line` so that the driver's messages keep the file's own line numbers, and every
//! error names the file, the stage and the line, with the numbered source around it.

use std::fmt;

use super::Stage;
use std::path::{Path, PathBuf};

use glow::HasContext;

use super::Gl;

/// Shader text and the file it came from (used in messages only).
#[derive(Debug, Clone)]
pub struct ShaderSource {
    pub path: PathBuf,
    pub text: String,
}

impl ShaderSource {
    pub fn new(path: impl Into<PathBuf>, text: impl Into<String>) -> Self {
        ShaderSource { path: path.into(), text: text.into() }
    }

    /// Reads a shader file ([`crate::files::read_text`]: a regular file of bounded size).
    pub fn read(path: &Path) -> Result<Self, crate::files::ReadError> {
        Ok(ShaderSource { path: path.to_owned(), text: crate::files::read_text(path)? })
    }
}

/// A failed compile or link.
#[derive(Debug, Clone)]
pub enum ShaderError {
    Compile {
        file: PathBuf,
        stage: Stage,
        /// Line in the file as written, when the driver's log names one.
        line: Option<u32>,
        log: String,
        /// The numbered source lines around `line`.
        excerpt: String,
    },
    Link {
        vertex: PathBuf,
        fragment: PathBuf,
        log: String,
    },
    /// The file requires (`#extension NAME : require`) what this driver does not have.
    Extension {
        file: PathBuf,
        stage: Stage,
        line: u32,
        extension: String,
        renderer: String,
    },
}

impl ShaderError {
    pub fn line(&self) -> Option<u32> {
        match self {
            ShaderError::Compile { line, .. } => *line,
            ShaderError::Extension { line, .. } => Some(*line),
            ShaderError::Link { .. } => None,
        }
    }
}

impl fmt::Display for ShaderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ShaderError::Compile { file, stage, line, log, excerpt } => {
                match line {
                    Some(l) => write!(f, "{}:{l}: {stage} shader failed to compile", file.display())?,
                    None => write!(f, "{}: {stage} shader failed to compile", file.display())?,
                }
                write!(f, "\n{}", log.trim_end())?;
                if !excerpt.is_empty() {
                    write!(f, "\n{excerpt}")?;
                }
                Ok(())
            }
            ShaderError::Extension { file, stage, line, extension, renderer } => write!(
                f,
                "{}:{line}: the {stage} shader requires {extension}, which this driver ({renderer}) \
                 does not offer",
                file.display()
            ),
            ShaderError::Link { vertex, fragment, log } => write!(
                f,
                "{} + {}: program failed to link\n{}",
                vertex.display(),
                fragment.display(),
                log.trim_end()
            ),
        }
    }
}

impl std::error::Error for ShaderError {}

/// Inserts `#define NAME VALUE` lines after the `#version` line (or at the top when there
/// is none) and a `#line` directive so the driver counts lines as the file does.
pub fn with_defines(text: &str, defines: &[(String, String)]) -> String {
    if defines.is_empty() {
        return text.to_owned();
    }
    let mut out = String::with_capacity(text.len() + 32 * defines.len());
    let (head, rest, next_line) = match text.split_once('\n') {
        Some((first, rest)) if first.trim_start().starts_with("#version") => (first, rest, 2),
        _ => ("", text, 1),
    };
    if !head.is_empty() {
        out.push_str(head);
        out.push('\n');
    }
    for (name, value) in defines {
        out.push_str(&format!("#define {name} {value}\n"));
    }
    out.push_str(&line_directive(head, next_line));
    out.push_str(rest);
    out
}

/// The `#line` directive, with its newline, after which the next line is numbered
/// `next_line`, in the language `version_line` (a `#version` line, or none) names: GLSL up
/// to 1.50 and ES 1.00 number the line *after* `#line N` as N + 1; GLSL 3.30 and later and
/// ES 3.00 and later as N. Mesa follows each version's rule.
pub fn line_directive(version_line: &str, next_line: usize) -> String {
    let mut words = version_line.trim_start().strip_prefix("#version").unwrap_or("").split_whitespace();
    let version: u32 = words.next().and_then(|v| v.parse().ok()).unwrap_or(110);
    let es = words.next() == Some("es");
    let as_n = version >= 330 || (es && version >= 300);
    format!("#line {}\n", if as_n { next_line } else { next_line - 1 })
}

/// Inserts `prelude` (whole lines of code) after the `#version` line and any `#extension`
/// directives (which must come before code), or at the top, and a `#line` directive after
/// it so that the file's own lines keep their numbers. Defines added later by
/// [`with_defines`] come before it.
pub fn with_prelude(text: &str, prelude: &str) -> String {
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    let directive_at = |k: usize, word: &str| lines.get(k).is_some_and(|l| l.trim_start().starts_with(word));
    let version_line = if directive_at(0, "#version") { lines[0] } else { "" };
    // The lines kept before the prelude: the version line, then up to the last #extension.
    let head = match (0..lines.len()).rev().find(|&k| directive_at(k, "#extension")) {
        Some(k) => k + 1,
        None => usize::from(directive_at(0, "#version")),
    };
    let mut out = String::with_capacity(text.len() + prelude.len() + 16);
    for line in &lines[..head] {
        out.push_str(line);
    }
    if head > 0 && !out.ends_with('\n') {
        out.push('\n');
    }
    out.push_str(prelude);
    if !prelude.ends_with('\n') {
        out.push('\n');
    }
    out.push_str(&line_directive(version_line, head + 1));
    for line in &lines[head..] {
        out.push_str(line);
    }
    out
}

/// Finds the line number in one info-log line: Mesa `0:12(5):`, NVIDIA `0(12) :`,
/// AMD/glslang `ERROR: 0:12:`.
pub fn parse_log_line(log_line: &str) -> Option<u32> {
    let s = log_line.trim_start();
    let s = s.strip_prefix("ERROR:").or_else(|| s.strip_prefix("WARNING:")).unwrap_or(s).trim_start();
    let digits = s.bytes().take_while(u8::is_ascii_digit).count();
    if digits == 0 {
        return None;
    }
    let rest = &s[digits..];
    let rest = rest.strip_prefix(':').or_else(|| rest.strip_prefix('('))?;
    let n = rest.bytes().take_while(u8::is_ascii_digit).count();
    rest[..n].parse().ok()
}

/// The first line number any error line of the log names.
fn first_error_line(log: &str) -> Option<u32> {
    let errors = log.lines().filter(|l| l.to_ascii_lowercase().contains("error"));
    errors.chain(log.lines()).find_map(parse_log_line)
}

/// `text`'s lines `line-3 ..= line+3`, numbered `012: `, the offending one marked.
pub fn excerpt(text: &str, line: u32) -> String {
    let line = line as usize;
    let first = line.saturating_sub(3).max(1);
    text.lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l))
        .filter(|(n, _)| *n >= first && *n <= line + 3)
        .map(|(n, l)| format!("{}{n:03}: {l}", if n == line { ">" } else { " " }))
        .collect::<Vec<_>>()
        .join("\n")
}

/// An active uniform or attribute as the driver reports it.
#[derive(Debug, Clone)]
pub struct ActiveVar {
    pub name: String,
    /// GL type enum, e.g. `glow::FLOAT_VEC3`.
    pub gl_type: u32,
    pub size: i32,
}

/// A linked program. Deleted on drop.
pub struct Program {
    gl: Gl,
    pub raw: glow::Program,
    pub uniforms: Vec<ActiveVar>,
    pub attributes: Vec<ActiveVar>,
}

impl Program {
    /// Compiles and links `vertex` + `fragment`, inserting `defines` into both.
    pub fn build(
        gl: &Gl,
        vertex: &ShaderSource,
        fragment: &ShaderSource,
        defines: &[(String, String)],
    ) -> Result<Program, ShaderError> {
        // SAFETY: all calls below operate on objects created here on a current context.
        unsafe {
            let vs = compile(gl, Stage::Vertex, vertex, defines)?;
            let fs = match compile(gl, Stage::Fragment, fragment, defines) {
                Ok(fs) => fs,
                Err(e) => {
                    gl.delete_shader(vs);
                    return Err(e);
                }
            };
            let raw = gl.create_program().map_err(|log| ShaderError::Link {
                vertex: vertex.path.clone(),
                fragment: fragment.path.clone(),
                log,
            })?;
            gl.attach_shader(raw, vs);
            gl.attach_shader(raw, fs);
            gl.link_program(raw);
            gl.detach_shader(raw, vs);
            gl.detach_shader(raw, fs);
            gl.delete_shader(vs);
            gl.delete_shader(fs);
            if !gl.get_program_link_status(raw) {
                let log = gl.get_program_info_log(raw);
                gl.delete_program(raw);
                return Err(ShaderError::Link {
                    vertex: vertex.path.clone(),
                    fragment: fragment.path.clone(),
                    log,
                });
            }
            let uniforms = (0..gl.get_active_uniforms(raw))
                .filter_map(|i| gl.get_active_uniform(raw, i))
                .map(|u| ActiveVar {
                    // Arrays are reported as `name[0]`.
                    name: u.name.trim_end_matches("[0]").to_owned(),
                    gl_type: u.utype,
                    size: u.size,
                })
                .collect();
            let attributes = (0..gl.get_active_attributes(raw))
                .filter_map(|i| gl.get_active_attribute(raw, i))
                .map(|a| ActiveVar { name: a.name, gl_type: a.atype, size: a.size })
                .collect();
            Ok(Program { gl: gl.clone(), raw, uniforms, attributes })
        }
    }

    pub fn uniform_location(&self, name: &str) -> Option<glow::UniformLocation> {
        // SAFETY: valid program.
        unsafe { self.gl.get_uniform_location(self.raw, name) }
    }

    pub fn attribute_location(&self, name: &str) -> Option<u32> {
        // SAFETY: valid program.
        unsafe { self.gl.get_attrib_location(self.raw, name) }
    }

    pub fn bind(&self) {
        // SAFETY: valid program.
        unsafe { self.gl.use_program(Some(self.raw)) }
    }
}

impl Drop for Program {
    fn drop(&mut self) {
        // SAFETY: we own the program; its context is current in the closure.
        self.gl.with_current(|gl| unsafe { gl.delete_program(self.raw) });
    }
}

/// The extensions `text` requires: (line, name) of each `#extension NAME : require`.
pub fn required_extensions(text: &str) -> Vec<(u32, String)> {
    text.lines()
        .enumerate()
        .filter_map(|(i, line)| {
            let rest = line.trim_start().strip_prefix('#')?.trim_start().strip_prefix("extension")?;
            let (name, behaviour) = rest.split_once(':')?;
            (behaviour.trim() == "require").then(|| (i as u32 + 1, name.trim().to_owned()))
        })
        .collect()
}

unsafe fn compile(
    gl: &Gl,
    stage: Stage,
    source: &ShaderSource,
    defines: &[(String, String)],
) -> Result<glow::Shader, ShaderError> {
    // OpenGL ES 3.00 (WebGL2) has GLSL 1.x's texture-LOD extension in core, and compiles
    // the ES 3.00 form of the shader (`es3`).
    let es = gl.version().is_embedded;
    // Say plainly when the driver lacks a required extension, rather than relay its log.
    for (line, extension) in required_extensions(&source.text) {
        if es && extension == super::es3::IN_CORE {
            continue;
        }
        if !gl.supported_extensions().contains(&extension) {
            return Err(ShaderError::Extension {
                file: source.path.clone(),
                stage,
                line,
                extension,
                renderer: gl.get_parameter_string(glow::RENDERER),
            });
        }
    }
    let fail = |log: String| {
        let line = first_error_line(&log);
        ShaderError::Compile {
            file: source.path.clone(),
            stage,
            line,
            excerpt: line.map(|l| excerpt(&source.text, l)).unwrap_or_default(),
            log,
        }
    };
    let shader = gl.create_shader(stage.gl_enum()).map_err(fail)?;
    // Legacy built-ins (ftransform, gl_ModelViewMatrix, gl_Vertex, ...) and GLSL ES 1.00
    // become what this context can compile; the line numbers stay the file's.
    let text = super::legacy::translate(&source.text, stage);
    let text = text.as_deref().unwrap_or(&source.text);
    let text = if es { std::borrow::Cow::Owned(super::es3::to_es300(text, stage)) } else { text.into() };
    gl.shader_source(shader, &with_defines(&text, defines));
    gl.compile_shader(shader);
    if gl.get_shader_compile_status(shader) {
        Ok(shader)
    } else {
        let log = gl.get_shader_info_log(shader);
        gl.delete_shader(shader);
        Err(fail(log))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_lines_of_three_vendors() {
        assert_eq!(parse_log_line("0:12(5): error: `x' undeclared"), Some(12));
        assert_eq!(parse_log_line("0(7) : error C0000: syntax error"), Some(7));
        assert_eq!(parse_log_line("ERROR: 0:31: 'foo' : undeclared identifier"), Some(31));
        assert_eq!(parse_log_line("error: no line here"), None);
    }

    #[test]
    fn a_prelude_goes_after_version_and_extensions_and_the_lines_keep_their_numbers() {
        let src = "#version 110\n#extension GL_ARB_shader_texture_lod : require\nvoid main(){}\n";
        let out = with_prelude(src, "float p;\n");
        assert_eq!(
            out,
            "#version 110\n#extension GL_ARB_shader_texture_lod : require\nfloat p;\n#line 2\nvoid main(){}\n"
        );
        assert_eq!(with_prelude("void main(){}\n", "float p;"), "float p;\n#line 0\nvoid main(){}\n");
        assert_eq!(with_prelude("#version 330\nx\n", "p\n"), "#version 330\np\n#line 2\nx\n");
    }

    #[test]
    fn defines_go_after_version_with_a_line_directive() {
        let src = "#version 120\nvoid main(){}\n";
        let out = with_defines(src, &[("MODE".into(), "2".into())]);
        assert_eq!(out, "#version 120\n#define MODE 2\n#line 1\nvoid main(){}\n");
        let modern = with_defines("#version 330\nvoid main(){}\n", &[("A".into(), "1".into())]);
        assert_eq!(modern, "#version 330\n#define A 1\n#line 2\nvoid main(){}\n");
        // ES 3.00 counts as GLSL 3.30 does; ES 1.00 as 1.x.
        let es3 = with_defines("#version 300 es\nvoid main(){}\n", &[("A".into(), "1".into())]);
        assert_eq!(es3, "#version 300 es\n#define A 1\n#line 2\nvoid main(){}\n");
        let es1 = with_defines("#version 100\nvoid main(){}\n", &[("A".into(), "1".into())]);
        assert_eq!(es1, "#version 100\n#define A 1\n#line 1\nvoid main(){}\n");
        assert_eq!(with_defines(src, &[]), src);
    }

    #[test]
    fn required_extensions_are_found_with_their_lines() {
        let text =
            "#version 110\n#extension GL_ARB_shader_texture_lod : require\n# extension GL_X : enable\n";
        assert_eq!(required_extensions(text), vec![(2, "GL_ARB_shader_texture_lod".to_owned())]);
    }

    #[test]
    fn excerpt_marks_the_line() {
        let text = "a\nb\nc\nd\ne\nf\ng\nh";
        let e = excerpt(text, 5);
        assert!(e.contains(">005: e"), "{e}");
        assert!(e.starts_with(" 002: b"), "{e}");
        assert!(e.ends_with(" 008: h"), "{e}");
    }
}
