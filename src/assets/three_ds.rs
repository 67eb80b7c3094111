//! 3D Studio (`.3ds`) meshes, the model format of RenderMonkey workspaces: the chunks that
//! hold geometry — main (0x4D4D) → editor (0x3D3D) → named object (0x4000) → triangle
//! mesh (0x4100) with its vertices (0x4110), faces (0x4120) and texture coordinates
//! (0x4140) — every object's triangles in one mesh, in the file's own coordinates.
//! Materials, lights, cameras and keyframes are passed over. Normals are made smooth
//! (the file has none), tangents by MikkTSpace, as for OBJ files.

use std::path::Path;

use super::mesh::Mesh;
use super::AssetError;

const MAIN: u16 = 0x4d4d;
const EDITOR: u16 = 0x3d3d;
const OBJECT: u16 = 0x4000;
const TRIANGLES: u16 = 0x4100;
const VERTICES: u16 = 0x4110;
const FACES: u16 = 0x4120;
const MAPPING: u16 = 0x4140;

/// A cursor over little-endian bytes that fails instead of reading past its end.
struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len()).ok_or_else(|| {
            format!("the file ends at byte {} inside a chunk that needs {n} more", self.bytes.len())
        })?;
        let out = &self.bytes[self.at..end];
        self.at = end;
        Ok(out)
    }

    fn u16(&mut self) -> Result<u16, String> {
        Ok(u16::from_le_bytes(self.take(2)?.try_into().expect("2 bytes")))
    }

    fn u32(&mut self) -> Result<u32, String> {
        Ok(u32::from_le_bytes(self.take(4)?.try_into().expect("4 bytes")))
    }

    fn f32(&mut self) -> Result<f32, String> {
        Ok(f32::from_le_bytes(self.take(4)?.try_into().expect("4 bytes")))
    }
}

/// The chunks in `bytes[from..to]`: (id, start of its data, end).
fn chunks(bytes: &[u8], from: usize, to: usize) -> Result<Vec<(u16, usize, usize)>, String> {
    let mut out = Vec::new();
    let mut at = from;
    while at + 6 <= to {
        let mut r = Reader { bytes, at };
        let id = r.u16()?;
        let length = r.u32()? as usize;
        if length < 6 || at + length > to {
            return Err(format!(
                "chunk 0x{id:04x} at byte {at} claims {length} bytes, past its parent's end"
            ));
        }
        out.push((id, at + 6, at + length));
        at += length;
    }
    Ok(out)
}

#[derive(Default)]
struct Object {
    positions: Vec<[f32; 3]>,
    uvs: Vec<[f32; 2]>,
    triangles: Vec<[u32; 3]>,
}

fn triangle_mesh(bytes: &[u8], from: usize, to: usize) -> Result<Object, String> {
    let mut object = Object::default();
    for (id, start, end) in chunks(bytes, from, to)? {
        let mut r = Reader { bytes: &bytes[..end], at: start };
        match id {
            VERTICES => {
                let n = r.u16()? as usize;
                for _ in 0..n {
                    let p = [r.f32()?, r.f32()?, r.f32()?];
                    if !p.iter().all(|c| c.is_finite() && c.abs() <= super::mesh::MAX_COORDINATE) {
                        return Err(format!(
                            "vertex {} is not a finite point: {p:?}",
                            object.positions.len()
                        ));
                    }
                    object.positions.push(p);
                }
            }
            FACES => {
                let n = r.u16()? as usize;
                for _ in 0..n {
                    let face = [r.u16()? as u32, r.u16()? as u32, r.u16()? as u32];
                    let _flags = r.u16()?;
                    object.triangles.push(face);
                }
            }
            MAPPING => {
                let n = r.u16()? as usize;
                for _ in 0..n {
                    let (u, v) = (r.f32()?, r.f32()?);
                    object
                        .uvs
                        .push([if u.is_finite() { u } else { 0.0 }, if v.is_finite() { v } else { 0.0 }]);
                }
            }
            _ => {}
        }
    }
    Ok(object)
}

/// Reads `path` as a 3DS file into one mesh, or says what it is instead.
pub fn load(path: &Path) -> Result<Mesh, AssetError> {
    let fail = |m: String| AssetError::file(path, m);
    let bytes = crate::files::read_bounded(path, crate::files::MAX_BINARY_BYTES)
        .map_err(|e| fail(format!("cannot read 3DS: {e}")))?;
    let top = chunks(&bytes, 0, bytes.len()).map_err(|e| fail(format!("not a 3DS file: {e}")))?;
    let Some(&(MAIN, main_start, main_end)) = top.first() else {
        return Err(fail("not a 3DS file: it does not start with the main chunk (0x4D4D)".into()));
    };
    let mut mesh = Mesh {
        name: path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default(),
        ..Default::default()
    };
    let mut without_uvs = 0;
    let editor = chunks(&bytes, main_start, main_end).map_err(&fail)?;
    for (_, start, end) in editor.into_iter().filter(|c| c.0 == EDITOR) {
        for (_, ostart, oend) in
            chunks(&bytes, start, end).map_err(&fail)?.into_iter().filter(|c| c.0 == OBJECT)
        {
            // The object's name, NUL-terminated, then its sub-chunks.
            let name_end = bytes[ostart..oend].iter().position(|b| *b == 0).map_or(oend, |k| ostart + k + 1);
            for (_, tstart, tend) in
                chunks(&bytes, name_end, oend).map_err(&fail)?.into_iter().filter(|c| c.0 == TRIANGLES)
            {
                let object = triangle_mesh(&bytes, tstart, tend).map_err(&fail)?;
                let base = mesh.positions.len() as u32;
                let n = object.positions.len();
                if let Some(t) = object.triangles.iter().find(|t| t.iter().any(|&i| i as usize >= n)) {
                    return Err(fail(format!("a face refers to vertex {t:?} of an object with {n}")));
                }
                if object.uvs.len() == n {
                    mesh.uvs.extend(object.uvs);
                } else {
                    without_uvs += 1;
                    mesh.uvs.extend(std::iter::repeat_n([f32::NAN; 2], n));
                }
                mesh.positions.extend(object.positions);
                mesh.indices.extend(object.triangles.iter().flatten().map(|i| i + base));
            }
        }
    }
    if mesh.drawable_triangles() == 0 {
        return Err(fail("nothing to draw: no triangle mesh with a face that has an area".into()));
    }
    if without_uvs > 0 {
        // Texture coordinates projected from above (x, y over the model's box).
        let (lo, hi) = mesh.bounds();
        let size = (hi - lo).max(glam::Vec3::splat(1e-6));
        for (uv, p) in mesh.uvs.iter_mut().zip(&mesh.positions) {
            if uv[0].is_nan() {
                *uv = [(p[0] - lo.x) / size.x, (p[1] - lo.y) / size.y];
            }
        }
        mesh.warnings.push(format!(
            "{}: {without_uvs} object(s) without texture coordinates: projected from the x-y plane",
            path.display()
        ));
    }
    mesh.normals = vec![[0.0; 3]; mesh.positions.len()];
    mesh.generate_normals();
    mesh.normalize_normals();
    mesh.generate_tangents();
    Ok(mesh)
}

/// A 3DS file of one object (the chunks [`load`] reads), for tests and fixtures.
pub fn write(
    name: &str,
    positions: &[[f32; 3]],
    uvs: Option<&[[f32; 2]]>,
    triangles: &[[u16; 3]],
) -> Vec<u8> {
    fn chunk(id: u16, body: &[u8]) -> Vec<u8> {
        let mut out = id.to_le_bytes().to_vec();
        out.extend(((body.len() + 6) as u32).to_le_bytes());
        out.extend(body);
        out
    }
    let mut vertices = (positions.len() as u16).to_le_bytes().to_vec();
    vertices.extend(positions.iter().flatten().flat_map(|c| c.to_le_bytes()));
    let mut faces = (triangles.len() as u16).to_le_bytes().to_vec();
    faces.extend(triangles.iter().flat_map(|t| [t[0], t[1], t[2], 0].into_iter().flat_map(u16::to_le_bytes)));
    let mut mesh = chunk(VERTICES, &vertices);
    mesh.extend(chunk(FACES, &faces));
    if let Some(uvs) = uvs {
        let mut mapping = (uvs.len() as u16).to_le_bytes().to_vec();
        mapping.extend(uvs.iter().flatten().flat_map(|c| c.to_le_bytes()));
        mesh.extend(chunk(MAPPING, &mapping));
    }
    let mut object = name.as_bytes().to_vec();
    object.push(0);
    object.extend(chunk(TRIANGLES, &mesh));
    chunk(MAIN, &chunk(EDITOR, &chunk(OBJECT, &object)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_3ds_object_loads_with_its_uvs_and_damage_is_named() {
        let dir = std::env::temp_dir().join(format!("relieflab-3ds-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let quad = [[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [2.0, 1.0, 0.0], [0.0, 1.0, 0.0]];
        let uvs = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let path = dir.join("quad.3ds");
        std::fs::write(&path, write("Quad", &quad, Some(&uvs), &[[0, 1, 2], [0, 2, 3]])).unwrap();
        let mesh = load(&path).unwrap();
        assert_eq!(mesh.positions.len(), 4);
        assert_eq!(mesh.indices, [0, 1, 2, 0, 2, 3]);
        assert_eq!(mesh.uvs[2], [1.0, 1.0]);
        assert!(mesh.normals.iter().all(|n| (n[2] - 1.0).abs() < 1e-5), "{:?}", mesh.normals);
        assert_eq!(mesh.tangents.len(), 4);
        assert!(mesh.warnings.is_empty());
        // Without a mapping chunk: projected, said.
        std::fs::write(&path, write("Quad", &quad, None, &[[0, 1, 2], [0, 2, 3]])).unwrap();
        let mesh = load(&path).unwrap();
        assert_eq!(mesh.uvs[2], [1.0, 1.0]);
        assert!(mesh.warnings[0].contains("without texture coordinates"));
        // Damage: cut short, a face past the vertices, not a 3DS at all.
        let whole = write("Quad", &quad, Some(&uvs), &[[0, 1, 2], [0, 2, 9]]);
        std::fs::write(&path, &whole).unwrap();
        assert!(load(&path).err().unwrap().to_string().contains("a face refers to vertex"));
        std::fs::write(&path, &whole[..whole.len() - 10]).unwrap();
        let e = load(&path).err().unwrap().to_string();
        assert!(e.contains("quad.3ds") && e.contains("past its parent's end"), "{e}");
        std::fs::write(&path, b"solid ascii stl").unwrap();
        assert!(load(&path).err().unwrap().to_string().contains("not a 3DS file"));
    }
}
