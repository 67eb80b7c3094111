//! Frame times: the GPU's (timer queries where they mean something, else `glFinish` and
//! the wall clock), medians over frames, and the pre-warp's CPU time.

use std::time::Instant;

use anyhow::Result;
use glow::HasContext;

use crate::assets::{self, Material, Mesh};
use crate::effect::Effect;
use crate::gl::{ColorFormat, Framebuffer};
use crate::render::{Renderer, Scene};

use super::*;

/// How frames are timed: `GL_TIME_ELAPSED` queries on a GPU that has them; on llvmpipe,
/// whose timer queries are unreliable (about 1/70 of wall time), `glFinish` and the wall
/// clock.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Clock {
    TimerQuery,
    WallClock,
}

impl Clock {
    pub fn for_context(info: &crate::gl::GlInfo, gl: &glow::Context) -> Clock {
        let timer = gl.supported_extensions().contains("GL_ARB_timer_query");
        if timer && !info.renderer.contains("llvmpipe") {
            Clock::TimerQuery
        } else {
            Clock::WallClock
        }
    }

    pub fn describe(self) -> &'static str {
        match self {
            Clock::TimerQuery => "GL_TIME_ELAPSED queries",
            Clock::WallClock => "glFinish + wall clock",
        }
    }
}

/// The median time of `frames` frames of each effect, in milliseconds. The effects take
/// turns frame by frame, so that a change in the machine's load falls on all of them alike.
#[allow(clippy::too_many_arguments)]
pub(super) fn median_frame_ms(
    renderer: &mut Renderer,
    entries: &[Entry],
    material: &Material,
    mesh: &Mesh,
    scene: &Scene,
    size: u32,
    frames: usize,
    clock: Clock,
) -> Result<Vec<f64>> {
    let prepared = entries
        .iter()
        .map(|e| renderer.prepare(e.effect, material, mesh, &e.values))
        .collect::<Result<Vec<_>, _>>()?;
    let target = Framebuffer::new(renderer.gl(), size, size, ColorFormat::Rgba8)?;
    target.bind();
    let mut times = vec![Vec::with_capacity(frames); entries.len()];
    let gl = renderer.gl().clone();
    // SAFETY: a query object of the current context, deleted below.
    let query = match clock {
        Clock::TimerQuery => Some(unsafe { gl.create_query() }.map_err(anyhow::Error::msg)?),
        Clock::WallClock => None,
    };
    for round in 0..=frames {
        for (k, (entry, prepared)) in entries.iter().zip(&prepared).enumerate() {
            let start = Instant::now();
            // SAFETY: a query around one frame's commands, then waiting for its result.
            let ms = unsafe {
                if let Some(q) = query {
                    gl.begin_query(glow::TIME_ELAPSED, q);
                }
                renderer.draw(prepared, scene, &entry.values, size, size)?;
                match query {
                    Some(q) => {
                        gl.end_query(glow::TIME_ELAPSED);
                        gl.get_query_parameter_u32(q, glow::QUERY_RESULT) as f64 / 1e6
                    }
                    None => {
                        gl.finish();
                        start.elapsed().as_secs_f64() * 1000.0
                    }
                }
            };
            // Round 0 warms up (first use of the program and its textures).
            if round > 0 {
                times[k].push(ms);
            }
        }
    }
    if let Some(q) = query {
        // SAFETY: ours, no longer in use.
        unsafe { gl.delete_query(q) };
    }
    // SAFETY: unbinding our target.
    unsafe { renderer.gl().bind_framebuffer(glow::FRAMEBUFFER, None) };
    Ok(times
        .into_iter()
        .map(|mut t| {
            t.sort_by(f64::total_cmp);
            t[t.len() / 2]
        })
        .collect())
}

/// Relief texture mapping pre-warps on the CPU once per new eye, which its frame time (the
/// GPU's, the eye held still) leaves out: the warp's own median time on the first material,
/// beside texture mapping's frame, as a line for the table.
pub(super) fn prewarp_cost(effects: &[Effect], materials: &[&str], runs: usize) -> Result<Option<String>> {
    use crate::render::prewarp::Relief;
    if !effects.iter().any(|e| e.id == "relief_texture") {
        return Ok(None);
    }
    let material = Material::resolve(materials[0])?;
    let plane = assets::resolve_model("plane")?;
    let relief = Relief::new(&plane, &material).map_err(anyhow::Error::msg)?;
    let mut times = Vec::new();
    for k in 0..runs.max(3) {
        let eye = camera_at(45.0).eye() + glam::Vec3::X * (k as f32 * 0.01);
        let start = Instant::now();
        let warped = relief.warp(&[&relief.color, &relief.color], eye, 0.06);
        times.push(start.elapsed().as_secs_f64() * 1000.0);
        std::hint::black_box(warped);
    }
    times.sort_by(f64::total_cmp);
    Ok(Some(format!(
        "`relief_texture`'s frame time leaves out its CPU pre-warp, done once per new eye: {:.1} ms (median of {}) \
         for colour and normals at {}x{} on this machine's CPU, single-threaded.",
        times[times.len() / 2],
        times.len(),
        relief.width,
        relief.height
    )))
}
