//! The built-in models, RenderMonkey's defaults: plane, cube, UV sphere, torus and the Utah
//! teapot. `relieflab media` writes them as OBJ files into `media/models/`, and the
//! harness reads them back with tobj like any user model.
//!
//! Conventions: right-handed, Y up, the plane faces +Z. Texture coordinates run so that
//! +u, +v and the outward normal form a right-handed frame (T × B = N).

use glam::{Vec2, Vec3};

use super::{mesh::write_obj, teapot};

/// Geometry before it becomes an OBJ.
#[derive(Debug, Default)]
pub struct Shape {
    pub positions: Vec<[f32; 3]>,
    pub uvs: Vec<[f32; 2]>,
    pub normals: Vec<[f32; 3]>,
    pub triangles: Vec<[u32; 3]>,
}

impl Shape {
    fn push(&mut self, p: Vec3, uv: Vec2, n: Vec3) -> u32 {
        self.positions.push(p.into());
        self.uvs.push(uv.into());
        self.normals.push(n.into());
        self.positions.len() as u32 - 1
    }

    pub fn to_obj(&self, header: &str) -> String {
        write_obj(header, &self.positions, &self.uvs, &self.normals, &self.triangles)
    }
}

/// Names of the built-in models, in the order `relieflab list` shows them.
pub const BUILTIN: [&str; 6] = ["plane", "wall", "cube", "sphere", "torus", "teapot"];

pub fn build(name: &str) -> Option<Shape> {
    Some(match name {
        "plane" => plane(),
        "wall" => wall(),
        "cube" => cube(),
        "sphere" => sphere(64, 32),
        "torus" => torus(96, 32),
        "teapot" => teapot(10),
        _ => return None,
    })
}

/// A 2×2 square in the XY plane facing +Z, UV 0..1 (one texture tile).
pub fn plane() -> Shape {
    let mut s = Shape::default();
    for (x, y) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
        s.push(Vec3::new(x, y, 0.0), Vec2::new((x + 1.0) / 2.0, (y + 1.0) / 2.0), Vec3::Z);
    }
    s.triangles = vec![[0, 1, 2], [0, 2, 3]];
    s
}

/// The wall: the plane made long, [`WALL_TILES`] texture tiles of the plane's size
/// (2 × 2) across and four times as many along +Y, facing +Z — a surface that recedes to
/// the horizon at the steep and grazing views and still fills the picture.
pub fn wall() -> Shape {
    let (across, along) = WALL_TILES;
    let (hx, hy) = (across as f32, along as f32);
    let mut s = Shape::default();
    for (x, y) in [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)] {
        s.push(Vec3::new(x, y, 0.0), Vec2::new((x + hx) / 2.0, (y + hy) / 2.0), Vec3::Z);
    }
    s.triangles = vec![[0, 1, 2], [0, 2, 3]];
    s
}

/// The wall's size in tiles (across, along).
pub const WALL_TILES: (u32, u32) = (4, 16);

/// A cube of side 2 centred at the origin, one texture tile per face.
pub fn cube() -> Shape {
    let mut s = Shape::default();
    // (normal, tangent = +u); the binormal (+v) is N × T.
    let faces = [
        (Vec3::Z, Vec3::X),
        (Vec3::NEG_Z, Vec3::NEG_X),
        (Vec3::X, Vec3::NEG_Z),
        (Vec3::NEG_X, Vec3::Z),
        (Vec3::Y, Vec3::X),
        (Vec3::NEG_Y, Vec3::X),
    ];
    for (n, t) in faces {
        let b = n.cross(t);
        let first = s.positions.len() as u32;
        for (u, v) in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
            let p = n + t * (2.0 * u - 1.0) + b * (2.0 * v - 1.0);
            s.push(p, Vec2::new(u, v), n);
        }
        s.triangles.push([first, first + 1, first + 2]);
        s.triangles.push([first, first + 2, first + 3]);
    }
    s
}

/// Quads of a (columns+1) × (rows+1) vertex grid, counter-clockwise seen from outside.
/// Triangles that collapse to a line or a point (the rows at a sphere's poles) are left out.
fn grid_triangles(s: &mut Shape, columns: u32, rows: u32) {
    let at = |i: u32, j: u32| j * (columns + 1) + i;
    for j in 0..rows {
        for i in 0..columns {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            for tri in [[a, b, c], [a, c, d]] {
                let [pa, pb, pc] = tri.map(|k| Vec3::from(s.positions[k as usize]));
                if (pb - pa).cross(pc - pa).length_squared() > 1e-14 {
                    s.triangles.push(tri);
                }
            }
        }
    }
}

/// A unit UV sphere, Y up; u wraps twice around the equator (0..2) so texels are square
/// there, v runs from the south pole (0) to the north pole (1).
pub fn sphere(segments: u32, rings: u32) -> Shape {
    let mut s = Shape::default();
    for j in 0..=rings {
        let theta = std::f32::consts::PI * j as f32 / rings as f32;
        for i in 0..=segments {
            let phi = std::f32::consts::TAU * i as f32 / segments as f32;
            let n = Vec3::new(theta.sin() * phi.sin(), -theta.cos(), theta.sin() * phi.cos());
            s.push(n, Vec2::new(2.0 * i as f32 / segments as f32, j as f32 / rings as f32), n);
        }
    }
    grid_triangles(&mut s, segments, rings);
    s
}

/// A torus around the Y axis, major radius 0.7, tube radius 0.3; u goes three times
/// around the ring (0..3), v once around the tube.
pub fn torus(segments: u32, sides: u32) -> Shape {
    let (major, minor) = (0.7f32, 0.3f32);
    let mut s = Shape::default();
    for j in 0..=sides {
        let theta = std::f32::consts::TAU * j as f32 / sides as f32;
        for i in 0..=segments {
            let phi = std::f32::consts::TAU * i as f32 / segments as f32;
            let centre = Vec3::new(phi.sin(), 0.0, phi.cos()) * major;
            let n = Vec3::new(theta.cos() * phi.sin(), theta.sin(), theta.cos() * phi.cos());
            let uv = Vec2::new(3.0 * i as f32 / segments as f32, j as f32 / sides as f32);
            s.push(centre + n * minor, uv, n);
        }
    }
    grid_triangles(&mut s, segments, sides);
    s
}

/// Cubic Bernstein weights and their derivatives.
fn bernstein(t: f32) -> ([f32; 4], [f32; 4]) {
    let mt = 1.0 - t;
    (
        [mt * mt * mt, 3.0 * t * mt * mt, 3.0 * t * t * mt, t * t * t],
        [-3.0 * mt * mt, 3.0 * mt * mt - 6.0 * t * mt, 6.0 * t * mt - 3.0 * t * t, 3.0 * t * t],
    )
}

/// Point and partial derivatives of a bicubic patch at (u, v).
fn patch_eval(p: &[Vec3; 16], u: f32, v: f32) -> (Vec3, Vec3, Vec3) {
    let (bu, du) = bernstein(u);
    let (bv, dv) = bernstein(v);
    let (mut pos, mut dpu, mut dpv) = (Vec3::ZERO, Vec3::ZERO, Vec3::ZERO);
    for r in 0..4 {
        for c in 0..4 {
            let cp = p[r * 4 + c];
            pos += cp * bu[c] * bv[r];
            dpu += cp * du[c] * bv[r];
            dpv += cp * bu[c] * dv[r];
        }
    }
    (pos, dpu, dpv)
}

/// The Utah teapot tessellated at `n` × `n` quads per patch, Y up, about 1.9 wide and
/// centred on the origin. Each patch carries its own 0..1 texture tile.
pub fn teapot(n: u32) -> Shape {
    // Newell's data is z-up; turn it Y-up and scale it to the unit sphere's size.
    let scale = 0.3f32;
    let to_world = |p: Vec3| Vec3::new(p.x, p.z - 1.575, -p.y) * scale;
    let mut s = Shape::default();
    for patch in &teapot::PATCHES {
        let cps: [Vec3; 16] =
            std::array::from_fn(|k| to_world(Vec3::from(teapot::VERTICES[patch[k] as usize])));
        let first = s.positions.len() as u32;
        for j in 0..=n {
            for i in 0..=n {
                let (u, v) = (i as f32 / n as f32, j as f32 / n as f32);
                let (p, dpu, dpv) = patch_eval(&cps, u, v);
                let mut normal = dpu.cross(dpv);
                if normal.length_squared() < 1e-12 {
                    // A collapsed edge (lid knob, bottom centre): take the normal just inside.
                    let (_, a, b) = patch_eval(&cps, u.clamp(1e-3, 1.0 - 1e-3), v.clamp(1e-3, 1.0 - 1e-3));
                    normal = a.cross(b);
                }
                // Newell's patches run clockwise and top-down: turn their tile upright.
                s.push(p, Vec2::new(1.0 - u, 1.0 - v), normal.normalize_or(Vec3::Y));
            }
        }
        let row = n + 1;
        for j in 0..n {
            for i in 0..n {
                let a = first + j * row + i;
                let (b, c, d) = (a + 1, a + 1 + row, a + row);
                for tri in [[a, b, c], [a, c, d]] {
                    let [pa, pb, pc] = tri.map(|k| Vec3::from(s.positions[k as usize]));
                    let face = (pb - pa).cross(pc - pa);
                    if face.length_squared() < 1e-14 {
                        continue; // degenerate at a cusp
                    }
                    // Wind every triangle counter-clockwise around its vertex normals.
                    let along: f32 = tri.iter().map(|&k| Vec3::from(s.normals[k as usize]).dot(face)).sum();
                    s.triangles.push(if along < 0.0 { [tri[0], tri[2], tri[1]] } else { tri });
                }
            }
        }
    }
    s
}
