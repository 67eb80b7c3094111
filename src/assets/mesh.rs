//! Triangle meshes with RenderMonkey's streams (`rm_Vertex`, `rm_Normal`, `rm_TexCoord0`,
//! `rm_Tangent`, `rm_Binormal`). Tangents come from MikkTSpace (`bevy_mikktspace`) and are
//! then made orthonormal to the normal; the binormal is `sign · (N × T)`.

use std::collections::HashMap;
use std::path::Path;

use glam::Vec3;

use super::AssetError;

/// RenderMonkey's default stream names, the attribute names our shaders use.
pub const STREAMS: [&str; 5] = ["rm_Vertex", "rm_Normal", "rm_TexCoord0", "rm_Tangent", "rm_Binormal"];

#[derive(Debug, Clone, Default)]
pub struct Mesh {
    pub name: String,
    pub positions: Vec<[f32; 3]>,
    pub normals: Vec<[f32; 3]>,
    pub uvs: Vec<[f32; 2]>,
    pub tangents: Vec<[f32; 3]>,
    pub binormals: Vec<[f32; 3]>,
    pub indices: Vec<u32>,
}

impl Mesh {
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

    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// Loads an OBJ file (triangulated). Normals are generated when the file has none;
    /// a file without texture coordinates is an error, as every technique needs them.
    pub fn load_obj(path: &Path) -> Result<Mesh, AssetError> {
        let options = tobj::LoadOptions { triangulate: true, single_index: true, ..Default::default() };
        let (models, _) = tobj::load_obj(path, &options)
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
        if indices.is_empty() {
            return Err(AssetError::file(path, "OBJ holds no triangles"));
        }
        if let Some(bad) = indices.iter().find(|&&i| i as usize >= positions.len()) {
            return Err(AssetError::file(path, format!("face index {bad} out of range")));
        }
        if let Some(i) = positions.iter().flatten().position(|v| !v.is_finite()) {
            return Err(AssetError::file(path, format!("vertex {} is not finite", i / 3 + 1)));
        }
        let name = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        let mut mesh = Mesh { name, positions, normals, uvs, indices, ..Default::default() };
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

    fn normalize_normals(&mut self) {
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

        let mut welded = Mesh { name: self.name.clone(), ..Default::default() };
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
