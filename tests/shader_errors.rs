//! A broken shader names its file, its stage and the line as written in the file, with
//! the numbered source around it — also when the loader inserted `#define`s.

mod common;

use relieflab::effect::{manifest, EffectError};
use relieflab::gl::{Program, ShaderError, ShaderSource, Stage};
use relieflab::render::Values;

fn fixture(name: &str) -> std::path::PathBuf {
    common::root().join("tests/fixtures/broken").join(name)
}

fn compile_error(defines: &[(String, String)]) -> ShaderError {
    let (context, _) = common::renderer();
    let vs = ShaderSource::read(&fixture("broken.vert")).unwrap();
    let fs = ShaderSource::read(&fixture("broken.frag")).unwrap();
    match Program::build(&context.gl, &vs, &fs, defines) {
        Ok(_) => panic!("broken.frag compiled"),
        Err(e) => e,
    }
}

fn assert_line_10(e: &ShaderError) {
    match e {
        ShaderError::Compile { file, stage, line, excerpt, .. } => {
            assert!(file.ends_with("broken/broken.frag"), "{}", file.display());
            assert_eq!(*stage, Stage::Fragment);
            assert_eq!(*line, Some(10), "{e}");
            assert!(excerpt.contains(">010:     gl_FragColor = color * undeclared_factor;"), "{excerpt}");
            assert!(excerpt.contains(" 007:     vec4 color = tint;"), "{excerpt}");
        }
        other => panic!("expected a compile error, got {other}"),
    }
    let text = e.to_string();
    assert!(text.contains("broken.frag:10: fragment shader failed to compile"), "{text}");
}

#[test]
fn error_names_file_stage_and_line() {
    assert_line_10(&compile_error(&[]));
}

#[test]
fn inserted_defines_keep_the_files_line_numbers() {
    let defines: Vec<(String, String)> = (0..5).map(|i| (format!("EXTRA_{i}"), i.to_string())).collect();
    assert_line_10(&compile_error(&defines));
}

#[test]
fn a_vertex_error_names_the_vertex_stage() {
    let (context, _) = common::renderer();
    let text =
        "#version 110\nattribute vec4 rm_Vertex;\nvoid main()\n{\n    gl_Position = rm_Vertex * oops;\n}\n";
    let vs = ShaderSource::new("inline.vert", text);
    let fs = ShaderSource::read(&fixture("broken.vert")).unwrap();
    match Program::build(&context.gl, &vs, &fs, &[]) {
        Err(ShaderError::Compile { file, stage, line, .. }) => {
            assert_eq!(file.to_str(), Some("inline.vert"));
            assert_eq!(stage, Stage::Vertex);
            assert_eq!(line, Some(5));
        }
        Err(other) => panic!("expected a vertex compile error, got {other}"),
        Ok(_) => panic!("compiled"),
    }
}

#[test]
fn a_link_error_names_both_files() {
    let (context, _) = common::renderer();
    // Both compile; the fragment shader reads a varying the vertex shader never writes.
    let vs = ShaderSource::read(&fixture("broken.vert")).unwrap();
    let fs = ShaderSource::new(
        "reads_missing.frag",
        "#version 110\nvarying vec2 never_written;\nvoid main()\n{\n    gl_FragColor = vec4(never_written, 0.0, 1.0);\n}\n",
    );
    match Program::build(&context.gl, &vs, &fs, &[]) {
        Err(e @ ShaderError::Link { .. }) => {
            let text = e.to_string();
            assert!(text.contains("broken.vert + reads_missing.frag: program failed to link"), "{text}");
        }
        Err(other) => panic!("expected a link error, got {other}"),
        Ok(_) => panic!("linked"),
    }
}

#[test]
fn the_renderer_reports_a_techniques_broken_shader() {
    let effect = manifest::load(&common::root().join("tests/fixtures/broken")).unwrap();
    let (_context, mut renderer) = common::renderer();
    let material = relieflab::assets::Material::resolve("tiles").unwrap();
    let mesh = relieflab::assets::resolve_model("plane").unwrap();
    match renderer.prepare(&effect, &material, &mesh, &Values::new()) {
        Err(relieflab::render::RenderError::Effect(EffectError::Shader(e))) => assert_line_10(&e),
        Err(other) => panic!("expected a shader error, got {other}"),
        Ok(_) => panic!("the broken technique prepared"),
    }
}

#[test]
fn glsl_330_counts_line_directives_the_newer_way() {
    let (context, _) = common::renderer();
    let vs = ShaderSource::new(
        "modern.vert",
        "#version 330 compatibility\nin vec4 rm_Vertex;\nvoid main()\n{\n    gl_Position = rm_Vertex;\n}\n",
    );
    let fs = ShaderSource::new(
        "modern.frag",
        "#version 330 compatibility\nout vec4 c;\nvoid main()\n{\n    c = nope;\n}\n",
    );
    match Program::build(&context.gl, &vs, &fs, &[("MODE".into(), "1".into())]) {
        Err(ShaderError::Compile { line, stage, .. }) => {
            assert_eq!(stage, Stage::Fragment);
            assert_eq!(line, Some(5));
        }
        Err(other) => panic!("expected a compile error, got {other}"),
        Ok(_) => panic!("compiled"),
    }
}

#[test]
fn a_missing_extension_is_named_with_file_and_line() {
    let (context, _) = common::renderer();
    let vs = ShaderSource::new(
        "lod.vert",
        "#version 110\nattribute vec4 rm_Vertex;\nvoid main()\n{\n    gl_Position = rm_Vertex;\n}\n",
    );
    let fs = ShaderSource::new(
        "lod.frag",
        "#version 110\n// needs a made-up extension\n#extension GL_RELIEFLAB_imaginary : require\nvoid main()\n{\n    gl_FragColor = vec4(1.0);\n}\n",
    );
    match Program::build(&context.gl, &vs, &fs, &[]) {
        Err(e @ ShaderError::Extension { .. }) => {
            let text = e.to_string();
            assert!(
                text.starts_with("lod.frag:3: the fragment shader requires GL_RELIEFLAB_imaginary"),
                "{text}"
            );
            assert!(text.contains("does not offer"), "{text}");
        }
        Err(other) => panic!("expected an extension error, got {other}"),
        Ok(_) => panic!("compiled"),
    }
    // The one the thesis's steep parallax needs is there on Mesa, and that shader builds.
    let effect = common::technique("steep_parallax");
    let pass = &effect.passes[0];
    assert!(glow::HasContext::supported_extensions(&*context.gl).contains("GL_ARB_shader_texture_lod"));
    Program::build(&context.gl, &pass.vertex, &pass.fragment, &[]).unwrap();
}
