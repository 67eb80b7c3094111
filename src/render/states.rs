//! A pass's fixed-function states, applied before it draws.

use glow::HasContext;

use crate::effect::Cull;

/// Sets every fixed-function state a pass may set: what `st` says, OpenGL's default for the
/// rest, whatever the host left bound (egui leaves blending on, which would blend the `hit`
/// output — alpha = fetches — with the background).
pub(super) unsafe fn apply_states(gl: &glow::Context, st: &crate::effect::RenderStates) {
    match st.blending() {
        None => gl.disable(glow::BLEND),
        Some(([src, dst], [src_a, dst_a])) => {
            gl.enable(glow::BLEND);
            gl.blend_func_separate(src.gl(), dst.gl(), src_a.gl(), dst_a.gl());
        }
    }
    gl.blend_equation(st.blend_equation.gl());
    let [r, g, b, a] = st.blend_color;
    gl.blend_color(r, g, b, a);
    gl.depth_mask(st.depth_write);
    gl.depth_func(st.depth_func.gl());
    gl.depth_range_f32(st.depth_range[0], st.depth_range[1]);
    let [r, g, b, a] = st.color_write;
    gl.color_mask(r, g, b, a);
    if st.depth_test {
        gl.enable(glow::DEPTH_TEST);
    } else {
        gl.disable(glow::DEPTH_TEST);
    }
    match st.cull {
        Cull::None => gl.disable(glow::CULL_FACE),
        Cull::Back | Cull::Front | Cull::Both => {
            gl.enable(glow::CULL_FACE);
            gl.cull_face(match st.cull {
                Cull::Front => glow::FRONT,
                Cull::Both => glow::FRONT_AND_BACK,
                _ => glow::BACK,
            });
        }
    }
    gl.front_face(match st.front_face {
        crate::effect::FrontFace::Ccw => glow::CCW,
        crate::effect::FrontFace::Cw => glow::CW,
    });
    // OpenGL ES (WebGL2) fills every polygon: it has no polygon mode, nor offsets for lines
    // and points.
    let es = gl.version().is_embedded;
    if !es {
        gl.polygon_mode(
            glow::FRONT_AND_BACK,
            match st.polygon_mode {
                crate::effect::PolygonMode::Fill => glow::FILL,
                crate::effect::PolygonMode::Line => glow::LINE,
                crate::effect::PolygonMode::Point => glow::POINT,
            },
        );
    }
    match st.stencil {
        Some(t) => {
            gl.enable(glow::STENCIL_TEST);
            gl.stencil_func(t.func.gl(), t.reference as i32, t.mask as u32);
            gl.stencil_op(t.fail.gl(), t.depth_fail.gl(), t.pass.gl());
            gl.stencil_mask(t.write_mask as u32);
        }
        None => {
            gl.disable(glow::STENCIL_TEST);
            gl.stencil_mask(0xff);
        }
    }
    gl.line_width(st.line_width);
    let all = [glow::POLYGON_OFFSET_FILL, glow::POLYGON_OFFSET_LINE, glow::POLYGON_OFFSET_POINT];
    let offset = if es { &all[..1] } else { &all[..] };
    match st.polygon_offset {
        Some([factor, units]) => {
            offset.iter().for_each(|cap| gl.enable(*cap));
            gl.polygon_offset(factor, units);
        }
        None => offset.iter().for_each(|cap| gl.disable(*cap)),
    }
}
