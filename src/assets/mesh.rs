//! Triangle meshes with RenderMonkey's streams (`rm_Vertex`, `rm_Normal`, `rm_TexCoord0`,
//! `rm_Tangent`, `rm_Binormal`). Tangents come from MikkTSpace (`bevy_mikktspace`) and are
//! then made orthonormal to the normal; the binormal is `sign · (N × T)`.

use std::collections::HashMap;
use std::path::Path;

use glam::Vec3;

use super::AssetError;

/// RenderMonkey's default stream names, the attribute names our shaders use.
pub const STREAMS: [&str; 5] = ["rm_Vertex", "rm_Normal", "rm_TexCoord0", "rm_Tangent", "rm_Binormal"];

/// A triangle mesh with the streams the shaders read (`rm_Vertex`, `rm_Normal`,
/// `rm_TexCoord0`, `rm_Tangent`, `rm_Binormal`), one entry per vertex in each.
#[derive(Debug, Clone, Default)]
pub struct Mesh {
    /// A built-in's name or the file it came from.
    pub name: String,
    /// Object-space positions.
    pub positions: Vec<[f32; 3]>,
    /// Unit normals.
    pub normals: Vec<[f32; 3]>,
    /// Texture coordinates.
    pub uvs: Vec<[f32; 2]>,
    /// MikkTSpace tangents, along +u.
    pub tangents: Vec<[f32; 3]>,
    /// Binormals, along +v (N × T, signed by MikkTSpace's handedness).
    pub binormals: Vec<[f32; 3]>,
    /// Three vertex indices per triangle, counter-clockwise from the front.
    pub indices: Vec<u32>,
    /// Things worth telling the user that do not stop rendering (the program prints them).
    pub warnings: Vec<String>,
}

impl Mesh {
    /// The mesh as Wavefront OBJ text (positions, texture coordinates, normals, one face per
    /// triangle): what `relieflab export` writes for a model that is no built-in, and what
    /// [`crate::assets::resolve_model`] reads back as the same triangles.
    pub fn to_obj(&self) -> String {
        let triangles: Vec<[u32; 3]> = self.indices.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect();
        let header = format!("{} ({} triangles), written by relieflab", self.name, self.triangle_count());
        write_obj(&header, &self.positions, &self.uvs, &self.normals, &triangles)
    }

    /// The streams as (name, components, flat data), in [`STREAMS`] order.
    pub fn streams(&self) -> Vec<(&'static str, usize, &[f32])> {
        vec![
            (STREAMS[0], 3, self.positions.as_flattened()),
            (STREAMS[1], 3, self.normals.as_flattened()),
            (STREAMS[2], 2, self.uvs.as_flattened()),
            (STREAMS[3], 3, self.tangents.as_flattened()),
            (STREAMS[4], 3, self.binormals.as_flattened()),
        ]
    }

    /// Every triangle cut into `n`² (its edges into `n` parts), every stream interpolated
    /// linearly (normals, tangents and binormals renormalised): the fine grid displacement
    /// mapping moves (§2.2). Neighbouring triangles get the same points along a shared edge,
    /// so nothing cracks when the points move by a function of position and uv.
    pub fn subdivided(&self, n: u32) -> Mesh {
        let n = n.max(1);
        if n == 1 {
            return self.clone();
        }
        let per_side = (n + 1) as usize;
        let per_triangle = per_side * (per_side + 1) / 2;
        let triangles = self.indices.len() / 3;
        let mut out = Mesh {
            name: format!("{} cut {n}×", self.name),
            warnings: self.warnings.clone(),
            ..Mesh::default()
        };
        out.positions.reserve(triangles * per_triangle);
        let lerp3 = |v: &[[f32; 3]], t: &[u32], a: f32, b: f32| -> Vec3 {
            let [p, q, r] = [0, 1, 2].map(|k| Vec3::from(v[t[k] as usize]));
            p * (1.0 - a - b) + q * a + r * b
        };
        for t in self.indices.chunks_exact(3) {
            let base = out.positions.len() as u32;
            // Points (i, j) with i + j ≤ n at barycentric (1 - i/n - j/n, i/n, j/n), row by row.
            let mut row_start = Vec::with_capacity(per_side);
            for j in 0..=n {
                row_start.push(out.positions.len() as u32 - base);
                for i in 0..=(n - j) {
                    let (a, b) = (i as f32 / n as f32, j as f32 / n as f32);
                    out.positions.push(lerp3(&self.positions, t, a, b).to_array());
                    out.normals.push(lerp3(&self.normals, t, a, b).normalize_or_zero().to_array());
                    out.tangents.push(lerp3(&self.tangents, t, a, b).normalize_or_zero().to_array());
                    out.binormals.push(lerp3(&self.binormals, t, a, b).normalize_or_zero().to_array());
                    let [p, q, r] = [0, 1, 2].map(|k| glam::Vec2::from(self.uvs[t[k] as usize]));
                    out.uvs.push((p * (1.0 - a - b) + q * a + r * b).to_array());
                }
            }
            let at = |i: u32, j: u32| base + row_start[j as usize] + i;
            for j in 0..n {
                for i in 0..(n - j) {
                    out.indices.extend([at(i, j), at(i + 1, j), at(i, j + 1)]);
                    if i + 1 < n - j {
                        out.indices.extend([at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)]);
                    }
                }
            }
        }
        out
    }

    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// Triangles that cover some area: not collinear, not a sliver thinner than a
    /// ten-millionth of its longest edge.
    pub fn drawable_triangles(&self) -> usize {
        self.indices
            .chunks_exact(3)
            .filter(|t| {
                let [a, b, c] = [0, 1, 2].map(|k| Vec3::from(self.positions[t[k] as usize]));
                let longest =
                    (b - a).length_squared().max((c - b).length_squared()).max((a - c).length_squared());
                let area2 = (b - a).cross(c - a).length();
                longest > 0.0 && area2.is_finite() && area2 > 1e-7 * longest
            })
            .count()
    }

    /// Loads an OBJ file (triangulated). Normals are generated when the file has none;
    /// a file without texture coordinates is an error, as every technique needs them.
    pub fn load_obj(path: &Path) -> Result<Mesh, AssetError> {
        let fail = |m: String| AssetError::file(path, m);
        if crate::files::is_dir(path) {
            return Err(fail("is a folder, not an OBJ file".into()));
        }
        let bytes = crate::files::read_bounded(path, crate::files::MAX_BINARY_BYTES)
            .map_err(|e| fail(format!("cannot read OBJ: {e}")))?;
        let text = obj_text(&bytes).map_err(fail)?;
        Mesh::parse_obj(path, text)
    }

    /// Parses OBJ `text`; `path` names it in messages and gives the mesh its name. Every
    /// syntax error names its line; the mesh must have at least one triangle that draws.
    pub fn parse_obj(path: &Path, text: &str) -> Result<Mesh, AssetError> {
        let stats =
            check_obj(text).map_err(|(line, m)| AssetError::file(path, format!("line {line}: {m}")))?;
        // Points and lines (and faces of one or two corners) would become zero-area
        // triangles: leave them out.
        let options = tobj::LoadOptions {
            triangulate: true,
            single_index: true,
            ignore_points: true,
            ignore_lines: true,
        };
        // Materials (`mtllib`) are not used: the technique's material textures the mesh.
        let (models, _) = tobj::load_obj_buf(&mut std::io::Cursor::new(text.as_bytes()), &options, |_| {
            Err(tobj::LoadError::OpenFileFailed)
        })
        .map_err(|e| AssetError::file(path, format!("cannot read OBJ: {e}")))?;
        let mut positions = Vec::new();
        let mut normals = Vec::new();
        let mut uvs = Vec::new();
        let mut indices = Vec::new();
        let mut any_missing_normals = false;
        for model in &models {
            let m = &model.mesh;
            let base = positions.len() as u32;
            let count = m.positions.len() / 3;
            if m.texcoords.len() / 2 != count {
                return Err(AssetError::file(
                    path,
                    format!(
                        "object `{}` has no texture coordinates (vt); relief techniques need UVs",
                        model.name
                    ),
                ));
            }
            positions.extend(m.positions.chunks_exact(3).map(|p| [p[0], p[1], p[2]]));
            uvs.extend(m.texcoords.chunks_exact(2).map(|t| [t[0], t[1]]));
            if m.normals.len() / 3 == count {
                normals.extend(m.normals.chunks_exact(3).map(|n| [n[0], n[1], n[2]]));
            } else {
                any_missing_normals = true;
                normals.extend(std::iter::repeat_n([0.0; 3], count));
            }
            indices.extend(m.indices.iter().map(|i| i + base));
        }
        if let Some(bad) = indices.iter().find(|&&i| i as usize >= positions.len()) {
            return Err(AssetError::file(path, format!("face index {bad} out of range")));
        }
        let name = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        let mut mesh = Mesh { name, positions, normals, uvs, indices, ..Default::default() };
        let drawable = mesh.drawable_triangles();
        if drawable == 0 {
            let faces = match (stats.faces, stats.short_faces) {
                (0, _) => "it has no faces (f lines)".to_owned(),
                (n, short) => format!(
                    "none of its {n} face(s) is a triangle with an area ({short} have fewer than 3 corners, \
                     the others are collinear or repeat a point)"
                ),
            };
            return Err(AssetError::file(path, format!("nothing to draw: {faces}")));
        }
        let skipped = stats.short_faces + (mesh.triangle_count() - drawable);
        if skipped > 0 {
            mesh.warnings.push(format!(
                "{}: {skipped} of its faces have fewer than 3 corners or no area and draw nothing",
                path.display()
            ));
        }
        if any_missing_normals {
            mesh.generate_normals();
        }
        mesh.normalize_normals();
        mesh.generate_tangents();
        Ok(mesh)
    }

    /// Area-weighted smooth normals, shared across vertices at the same position.
    pub fn generate_normals(&mut self) {
        let key = |p: &[f32; 3]| p.map(f32::to_bits);
        let mut sums: HashMap<[u32; 3], Vec3> = HashMap::new();
        for tri in self.indices.chunks_exact(3) {
            let [a, b, c] = [0, 1, 2].map(|k| Vec3::from(self.positions[tri[k] as usize]));
            let n = (b - a).cross(c - a); // length = 2 · area
            for &i in tri {
                *sums.entry(key(&self.positions[i as usize])).or_default() += n;
            }
        }
        self.normals = self
            .positions
            .iter()
            .map(|p| sums.get(&key(p)).copied().unwrap_or(Vec3::Z).normalize_or(Vec3::Z).into())
            .collect();
    }

    pub(crate) fn normalize_normals(&mut self) {
        for n in &mut self.normals {
            *n = Vec3::from(*n).normalize_or(Vec3::Z).into();
        }
    }

    /// MikkTSpace tangents per corner, orthonormalised, then vertices welded back.
    /// Degenerate triangles never yield NaN: a vertex without a usable tangent gets an
    /// arbitrary unit vector perpendicular to its normal.
    pub fn generate_tangents(&mut self) {
        let corners = self.indices.len();
        let mut geometry = Corners { mesh: self, tangents: vec![None; corners] };
        // The error type of bevy_mikktspace is uninhabited.
        let _ = bevy_mikktspace::generate_tangents(&mut geometry);
        let tangents = geometry.tangents;

        let mut welded =
            Mesh { name: self.name.clone(), warnings: self.warnings.clone(), ..Default::default() };
        let mut seen: HashMap<[u32; 17], u32> = HashMap::new();
        for (corner, &index) in self.indices.iter().enumerate() {
            let i = index as usize;
            let n = Vec3::from(self.normals[i]);
            let (t, sign) = match tangents[corner] {
                Some((t, sign)) => (t, sign),
                None => (Vec3::ZERO, 1.0),
            };
            let mut t = (t - n * n.dot(t)).normalize_or_zero();
            if !t.is_finite() || t == Vec3::ZERO {
                t = n.any_orthonormal_vector();
            }
            let b = n.cross(t) * sign;
            let vertex =
                (self.positions[i], self.normals[i], self.uvs[i], <[f32; 3]>::from(t), <[f32; 3]>::from(b));
            let mut k = [0u32; 17];
            for (slot, v) in k
                .iter_mut()
                .zip(vertex.0.iter().chain(&vertex.1).chain(&vertex.2).chain(&vertex.3).chain(&vertex.4))
            {
                *slot = v.to_bits();
            }
            let id = *seen.entry(k).or_insert_with(|| {
                welded.positions.push(vertex.0);
                welded.normals.push(vertex.1);
                welded.uvs.push(vertex.2);
                welded.tangents.push(vertex.3);
                welded.binormals.push(vertex.4);
                welded.positions.len() as u32 - 1
            });
            welded.indices.push(id);
        }
        *self = welded;
    }

    /// Axis-aligned bounds (min, max).
    pub fn bounds(&self) -> (Vec3, Vec3) {
        self.positions.iter().fold((Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)), |(lo, hi), p| {
            (lo.min(Vec3::from(*p)), hi.max(Vec3::from(*p)))
        })
    }

    /// For a flat model (a plane, a wall: one extent of its bounds under 1 % of the
    /// largest), the axis (0, 1, 2) it is thin along — its normal's; None for a solid one
    /// or bounds that are not finite.
    pub fn flat_axis(&self) -> Option<usize> {
        let (lo, hi) = self.bounds();
        let e = hi - lo;
        if !e.is_finite() || e.min_element() >= 0.01 * e.max_element() {
            return None;
        }
        (0..3).min_by(|a, b| e[*a].total_cmp(&e[*b]))
    }
}

/// The largest coordinate an OBJ may hold: beyond it, squares of lengths (normals,
/// tangents, the camera) overflow single precision.
pub const MAX_COORDINATE: f32 = 1e18;

/// `bytes` as OBJ text, or what they are instead.
fn obj_text(bytes: &[u8]) -> Result<&str, String> {
    if bytes.is_empty() {
        return Err("the file is empty".into());
    }
    let head = &bytes[..bytes.len().min(4096)];
    if let Ok(format) = image::guess_format(head) {
        return Err(format!("is a {format:?} image, not an OBJ file"));
    }
    if head.contains(&0) {
        return Err("is a binary file, not a text OBJ file".into());
    }
    std::str::from_utf8(bytes).map_err(|e| {
        let line = bytes[..e.valid_up_to()].iter().filter(|&&b| b == b'\n').count() + 1;
        format!("line {line}: not UTF-8 text: is this a binary file rather than an OBJ?")
    })
}

/// What the syntax check counted.
struct ObjStats {
    faces: usize,
    /// Faces (and `l` lines) of one or two corners: nothing to fill.
    short_faces: usize,
}

/// Checks the OBJ lines relieflab reads (`v`, `vt`, `vn`, `f`) before they are parsed:
/// numbers finite and not absurdly large, face corners referring to vertices defined
/// above them. Errors carry the 1-based line number.
fn check_obj(text: &str) -> Result<ObjStats, (usize, String)> {
    let (mut v, mut vt, mut vn) = (0usize, 0usize, 0usize);
    let mut stats = ObjStats { faces: 0, short_faces: 0 };
    for (n, line) in text.lines().enumerate() {
        let n = n + 1;
        let mut words = line.split_whitespace();
        let Some(keyword) = words.next() else { continue };
        let numbers = |what: &str, min: usize, max: usize| -> Result<Vec<f32>, (usize, String)> {
            let values: Vec<&str> = line.split_whitespace().skip(1).collect();
            if values.len() < min {
                return Err((n, format!("{what} needs {min} numbers, found {}", values.len())));
            }
            let values = values[..values.len().min(max)]
                .iter()
                .map(|t| crate::number::parse(t).map_err(|e| (n, format!("{what}: {e}"))))
                .collect::<Result<Vec<f32>, _>>()?;
            if let Some(big) = values.iter().find(|x| x.abs() > MAX_COORDINATE) {
                return Err((n, format!("{what}: {big:e} is too large (at most {MAX_COORDINATE:e})")));
            }
            Ok(values)
        };
        match keyword {
            "v" => {
                numbers("vertex position (v)", 3, 3)?;
                v += 1;
            }
            "vt" => {
                numbers("texture coordinate (vt)", 2, 2)?;
                vt += 1;
            }
            "vn" => {
                numbers("normal (vn)", 3, 3)?;
                vn += 1;
            }
            "f" | "l" => {
                let corners: Vec<&str> = words.collect();
                for corner in &corners {
                    let mut parts = corner.split('/');
                    let kinds = [
                        ("vertex", "vertices", v),
                        ("texture coordinate", "texture coordinates", vt),
                        ("normal", "normals", vn),
                    ];
                    for (k, (what, plural, count)) in kinds.into_iter().enumerate() {
                        let Some(part) = parts.next() else { break };
                        if part.is_empty() && k > 0 {
                            continue;
                        }
                        let index: i64 = part
                            .parse()
                            .map_err(|_| (n, format!("face corner `{corner}`: `{part}` is not an index")))?;
                        let resolved = if index < 0 { count as i64 + index + 1 } else { index };
                        if index == 0 || resolved < 1 || resolved > count as i64 {
                            return Err((
                                n,
                                format!(
                                    "face corner `{corner}` refers to {what} {index}, but only {count} \
                                     {plural} are defined above this line"
                                ),
                            ));
                        }
                    }
                    if parts.next().is_some() {
                        return Err((n, format!("face corner `{corner}` has more than v/vt/vn")));
                    }
                }
                if keyword == "f" {
                    stats.faces += 1;
                }
                if corners.len() < 3 {
                    stats.short_faces += 1;
                }
            }
            _ => {}
        }
    }
    Ok(stats)
}

/// The mesh seen as independent triangle corners, as MikkTSpace wants it.
struct Corners<'a> {
    mesh: &'a Mesh,
    tangents: Vec<Option<(Vec3, f32)>>,
}

impl Corners<'_> {
    fn vertex(&self, face: usize, vert: usize) -> usize {
        self.mesh.indices[face * 3 + vert] as usize
    }
}

impl bevy_mikktspace::Geometry for Corners<'_> {
    fn num_faces(&self) -> usize {
        self.mesh.indices.len() / 3
    }
    fn num_vertices_of_face(&self, _face: usize) -> usize {
        3
    }
    fn position(&self, face: usize, vert: usize) -> [f32; 3] {
        self.mesh.positions[self.vertex(face, vert)]
    }
    fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
        self.mesh.normals[self.vertex(face, vert)]
    }
    fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
        self.mesh.uvs[self.vertex(face, vert)]
    }
    fn set_tangent(&mut self, ts: Option<bevy_mikktspace::TangentSpace>, face: usize, vert: usize) {
        self.tangents[face * 3 + vert] = ts.map(|ts| {
            let e = ts.tangent_encoded();
            (Vec3::new(e[0], e[1], e[2]), if e[3] < 0.0 { -1.0 } else { 1.0 })
        });
    }
}

/// Writes an OBJ with positions, texture coordinates and normals, six decimals, so that
/// regenerating the built-in models is byte-for-byte reproducible.
pub fn write_obj(
    header: &str,
    positions: &[[f32; 3]],
    uvs: &[[f32; 2]],
    normals: &[[f32; 3]],
    triangles: &[[u32; 3]],
) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    for line in header.lines() {
        let _ = writeln!(s, "# {line}");
    }
    let num = |v: f32| {
        let text = format!("{v:.6}");
        if text == "-0.000000" {
            "0.000000".to_owned()
        } else {
            text
        }
    };
    for p in positions {
        let _ = writeln!(s, "v {} {} {}", num(p[0]), num(p[1]), num(p[2]));
    }
    for t in uvs {
        let _ = writeln!(s, "vt {} {}", num(t[0]), num(t[1]));
    }
    for n in normals {
        let _ = writeln!(s, "vn {} {} {}", num(n[0]), num(n[1]), num(n[2]));
    }
    for t in triangles {
        let [a, b, c] = t.map(|i| i + 1);
        let _ = writeln!(s, "f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}");
    }
    s
}
