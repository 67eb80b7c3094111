//! Built-in meshes and OBJ loading: MikkTSpace tangents are orthonormal to the normal with
//! the right handedness, and awkward input gets generated normals or a clear error.

mod common;

use glam::{Vec2, Vec3};
use relieflab::assets::{self, shapes, Mesh};

fn v(a: [f32; 3]) -> Vec3 {
    Vec3::from(a)
}

#[test]
fn tangent_frames_are_orthonormal_and_follow_u_and_v() {
    for name in shapes::BUILTIN {
        let mesh = assets::resolve_model(name).unwrap();
        assert!(mesh.triangle_count() > 0, "{name}");
        for i in 0..mesh.positions.len() {
            let (t, b, n) = (v(mesh.tangents[i]), v(mesh.binormals[i]), v(mesh.normals[i]));
            for (what, x) in [("T", t), ("B", b), ("N", n)] {
                assert!((x.length() - 1.0).abs() < 1e-4, "{name} vertex {i}: |{what}| = {}", x.length());
            }
            assert!(
                t.dot(n).abs() < 1e-4 && b.dot(n).abs() < 1e-4 && t.dot(b).abs() < 1e-3,
                "{name} vertex {i}: not orthogonal"
            );
        }
        // Handedness: across each well-shaped triangle, T points along +u and B along +v.
        let (mut checked, mut wrong) = (0, 0);
        for tri in mesh.indices.chunks_exact(3) {
            let [a, b, c] = [0, 1, 2].map(|k| tri[k] as usize);
            let (p0, p1, p2) = (v(mesh.positions[a]), v(mesh.positions[b]), v(mesh.positions[c]));
            let (t0, t1, t2) = (Vec2::from(mesh.uvs[a]), Vec2::from(mesh.uvs[b]), Vec2::from(mesh.uvs[c]));
            let (e1, e2, d1, d2) = (p1 - p0, p2 - p0, t1 - t0, t2 - t0);
            let det = d1.x * d2.y - d2.x * d1.y;
            if det.abs() < 1e-6 || e1.cross(e2).length() < 1e-6 {
                continue;
            }
            let dp_du = (e1 * d2.y - e2 * d1.y) / det;
            let dp_dv = (e2 * d1.x - e1 * d2.x) / det;
            checked += 1;
            if v(mesh.tangents[a]).dot(dp_du) <= 0.0 || v(mesh.binormals[a]).dot(dp_dv) <= 0.0 {
                wrong += 1;
            }
        }
        assert!(checked > 0, "{name}");
        assert_eq!(wrong, 0, "{name}: {wrong} of {checked} triangles have a frame against their UVs");
    }
}

#[test]
fn the_plane_frame_is_x_y_z() {
    let mesh = assets::resolve_model("plane").unwrap();
    for i in 0..mesh.positions.len() {
        assert!((v(mesh.tangents[i]) - Vec3::X).length() < 1e-6);
        assert!((v(mesh.binormals[i]) - Vec3::Y).length() < 1e-6);
        assert!((v(mesh.normals[i]) - Vec3::Z).length() < 1e-6);
    }
}

#[test]
fn builtin_normals_point_outward() {
    // Convex shapes: every normal. The teapot's handle and spout face its body: most.
    for (name, share) in [("sphere", 1.0), ("cube", 1.0), ("torus", 0.6), ("teapot", 0.75)] {
        let mesh = assets::resolve_model(name).unwrap();
        let (lo, hi) = mesh.bounds();
        let centre = (lo + hi) / 2.0;
        let outward = mesh
            .positions
            .iter()
            .zip(&mesh.normals)
            .filter(|(p, n)| (v(**p) - centre).dot(v(**n)) > 0.0)
            .count();
        assert!(
            outward as f32 >= share * mesh.positions.len() as f32,
            "{name}: only {outward} of {} face out",
            mesh.positions.len()
        );
    }
}

#[test]
fn an_obj_without_normals_gets_generated_ones() {
    let dir = common::scratch("no-normals");
    let path = dir.join("quad.obj");
    std::fs::write(
        &path,
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3 4/4\n",
    )
    .unwrap();
    let mesh = Mesh::load_obj(&path).unwrap();
    assert_eq!(mesh.triangle_count(), 2);
    for n in &mesh.normals {
        assert!((v(*n) - Vec3::Z).length() < 1e-6, "{n:?}");
    }
}

#[test]
fn an_obj_without_uvs_is_an_error_naming_the_file() {
    let dir = common::scratch("no-uvs");
    let path = dir.join("bare.obj");
    std::fs::write(&path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    let text = Mesh::load_obj(&path).unwrap_err().to_string();
    assert!(text.contains("bare.obj") && text.contains("no texture coordinates"), "{text}");
}

#[test]
fn broken_and_missing_obj_files_are_errors() {
    let dir = common::scratch("bad-obj");
    let path = dir.join("bad.obj");
    std::fs::write(&path, "v 0 0 0\nvt 0 0\nf 1/1 7/7 9/9\n").unwrap();
    let text = Mesh::load_obj(&path).unwrap_err().to_string();
    assert!(text.contains("bad.obj"), "{text}");
    let text = Mesh::load_obj(&dir.join("absent.obj")).unwrap_err().to_string();
    assert!(text.contains("absent.obj"), "{text}");
    let text = assets::resolve_model("icosahedron").unwrap_err().to_string();
    assert!(text.contains("unknown model `icosahedron`") && text.contains("teapot"), "{text}");
}

#[test]
fn degenerate_triangles_never_give_nan_tangents() {
    let dir = common::scratch("degenerate");
    let path = dir.join("degenerate.obj");
    // A good triangle, one with all UVs equal, and one with all positions equal.
    std::fs::write(
        &path,
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 2 0\nv 3 2 0\nv 2 3 0\n\
         vt 0 0\nvt 1 0\nvt 0 1\nvt 0.5 0.5\n\
         vn 0 0 1\n\
         f 1/1/1 2/2/1 3/3/1\nf 4/4/1 5/4/1 6/4/1\nf 1/1/1 1/2/1 1/3/1\n",
    )
    .unwrap();
    let mesh = Mesh::load_obj(&path).unwrap();
    for i in 0..mesh.positions.len() {
        let (t, b) = (v(mesh.tangents[i]), v(mesh.binormals[i]));
        assert!(t.is_finite() && b.is_finite(), "vertex {i}: {t} {b}");
        assert!((t.length() - 1.0).abs() < 1e-4 && (b.length() - 1.0).abs() < 1e-4);
        assert!(t.dot(Vec3::Z).abs() < 1e-4);
    }
}
