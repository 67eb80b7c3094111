//! Vertex and index buffers of a mesh, bound to a program's attributes by name.

use glow::HasContext;

use super::{program::Program, Gl, GlError};

struct Stream {
    name: String,
    components: i32,
    buffer: glow::Buffer,
}

/// The stream name of "no data": the attribute reads the constant (0, 0, 0, 1).
pub const CONSTANT_STREAM: &str = "constant";
/// The stream name of vertex colours (not an identifier, so that no attribute reads it by
/// its own name), which no model here has: the attribute reads opaque white, as a model
/// without colours gives (RenderMonkey's colour stream channel).
pub const COLOR_STREAM: &str = "colour: white";

/// The constant a stream without data gives, if `stream` is one.
pub fn constant_stream(stream: &str) -> Option<[f32; 4]> {
    match stream {
        CONSTANT_STREAM => Some([0.0, 0.0, 0.0, 1.0]),
        COLOR_STREAM => Some([1.0; 4]),
        _ => None,
    }
}

/// A mesh on the GPU: one buffer per named stream, one index buffer. Deleted on drop.
pub struct GpuMesh {
    gl: Gl,
    streams: Vec<Stream>,
    indices: glow::Buffer,
    count: i32,
}

impl GpuMesh {
    /// `streams`: (attribute name, components per vertex, interleaved-free data).
    pub fn new(gl: &Gl, streams: &[(&str, usize, &[f32])], indices: &[u32]) -> Result<GpuMesh, GlError> {
        // SAFETY: buffers created and filled here.
        unsafe {
            let mut out = Vec::new();
            for (name, components, data) in streams {
                let buffer = gl.create_buffer().map_err(GlError::Resource)?;
                gl.bind_buffer(glow::ARRAY_BUFFER, Some(buffer));
                let bytes: Vec<u8> = data.iter().flat_map(|f| f.to_ne_bytes()).collect();
                gl.buffer_data_u8_slice(glow::ARRAY_BUFFER, &bytes, glow::STATIC_DRAW);
                out.push(Stream { name: name.to_string(), components: *components as i32, buffer });
            }
            let index_buffer = gl.create_buffer().map_err(GlError::Resource)?;
            gl.bind_buffer(glow::ELEMENT_ARRAY_BUFFER, Some(index_buffer));
            let bytes: Vec<u8> = indices.iter().flat_map(|i| i.to_ne_bytes()).collect();
            gl.buffer_data_u8_slice(glow::ELEMENT_ARRAY_BUFFER, &bytes, glow::STATIC_DRAW);
            gl.bind_buffer(glow::ARRAY_BUFFER, None);
            Ok(GpuMesh { gl: gl.clone(), streams: out, indices: index_buffer, count: indices.len() as i32 })
        }
    }

    pub fn has_stream(&self, name: &str) -> bool {
        self.streams.iter().any(|s| s.name == name)
    }

    pub fn stream_names(&self) -> Vec<&str> {
        self.streams.iter().map(|s| s.name.as_str()).collect()
    }

    /// Draws the triangles with `program`, feeding each active attribute from the stream
    /// `streams` maps it to (attribute name → stream name), or else the stream of the same
    /// name. An attribute no stream provides is an error naming it.
    pub fn draw(&self, program: &Program, streams: &[(String, String)]) -> Result<(), super::GlError> {
        let gl = &self.gl;
        let mut enabled = Vec::new();
        // SAFETY: buffers and program are alive; attribute arrays are disabled afterwards.
        unsafe {
            for attribute in &program.attributes {
                if attribute.name.starts_with("gl_") {
                    continue;
                }
                if let Some([x, y, z, w]) = super::legacy::constant_attribute(&attribute.name) {
                    if let Some(location) = program.attribute_location(&attribute.name) {
                        gl.vertex_attrib_4_f32(location, x, y, z, w);
                    }
                    continue;
                }
                let wanted = streams
                    .iter()
                    .find(|(a, _)| *a == attribute.name)
                    .map(|(_, s)| s.as_str())
                    .or_else(|| super::legacy::stream_of(&attribute.name))
                    .unwrap_or(attribute.name.as_str());
                // An attribute mapped to no data (an imported workspace's custom per-vertex
                // value): the constant (0, 0, 0, 1), as an unset vertex attribute reads.
                if let Some([x, y, z, w]) = constant_stream(wanted) {
                    if let Some(location) = program.attribute_location(&attribute.name) {
                        gl.vertex_attrib_4_f32(location, x, y, z, w);
                    }
                    continue;
                }
                let stream = self.streams.iter().find(|s| s.name == wanted).ok_or_else(|| {
                    super::GlError::Resource(format!(
                        "attribute `{}` is not a stream this mesh provides (it has: {})",
                        attribute.name,
                        self.stream_names().join(", ")
                    ))
                })?;
                let Some(location) = program.attribute_location(&attribute.name) else {
                    continue;
                };
                gl.bind_buffer(glow::ARRAY_BUFFER, Some(stream.buffer));
                gl.enable_vertex_attrib_array(location);
                gl.vertex_attrib_pointer_f32(location, stream.components, glow::FLOAT, false, 0, 0);
                enabled.push(location);
            }
            gl.bind_buffer(glow::ELEMENT_ARRAY_BUFFER, Some(self.indices));
            gl.draw_elements(glow::TRIANGLES, self.count, glow::UNSIGNED_INT, 0);
            for location in enabled {
                gl.disable_vertex_attrib_array(location);
            }
            gl.bind_buffer(glow::ARRAY_BUFFER, None);
        }
        Ok(())
    }
}

impl Drop for GpuMesh {
    fn drop(&mut self) {
        // SAFETY: we own the buffers; their context is current in the closure.
        self.gl.with_current(|gl| unsafe {
            for s in &self.streams {
                gl.delete_buffer(s.buffer);
            }
            gl.delete_buffer(self.indices);
        });
    }
}
