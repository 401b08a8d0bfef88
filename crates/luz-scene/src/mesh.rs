//! The shapes a scene can hold and their triangle meshes (object space, f64).

use glam::{DVec3, dvec3};
use std::f64::consts::PI;

/// Default number of segments (around the Y axis) of a sphere.
pub const DEFAULT_SEGMENTS: u32 = 64;
/// Default number of rings (pole to pole) of a sphere.
pub const DEFAULT_RINGS: u32 = 32;
/// Default number of quads along each side of a plane.
pub const DEFAULT_SUBDIVISIONS: u32 = 16;

/// Smallest and largest accepted `segments`.
pub const SEGMENTS_RANGE: (u32, u32) = (3, 4096);
/// Smallest and largest accepted `rings`.
pub const RINGS_RANGE: (u32, u32) = (2, 4096);
/// Smallest and largest accepted `subdivisions`.
pub const SUBDIVISIONS_RANGE: (u32, u32) = (1, 4096);

/// A shape in object space.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Shape {
    /// Cube of side 2 (vertices at ±1), 24 vertices with flat outward face normals,
    /// 12 triangles. Face ids: 0 = +X, 1 = −X, 2 = +Y, 3 = −Y, 4 = +Z, 5 = −Z.
    Cube,
    /// UV sphere of radius 1 centred at the origin, poles on ±Y, smooth normals (the
    /// normal is the position). `segments` around the Y axis, `rings` from pole to pole;
    /// one triangle per segment at each pole (no degenerate triangles).
    /// `segments · (rings − 1) + 2` vertices, `2 · segments · (rings − 1)` triangles.
    Sphere { segments: u32, rings: u32 },
    /// Square in the XZ plane, x and z in [−1, 1], normal +Y, each side split in
    /// `subdivisions` quads (two triangles each). Front face seen from +Y.
    Plane { subdivisions: u32 },
}

/// A triangle mesh in object space.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MeshData {
    /// Vertex positions.
    pub positions: Vec<DVec3>,
    /// Vertex normals (unit length), one per position.
    pub normals: Vec<DVec3>,
    /// Three indices per triangle, counter-clockwise seen from the front (outside).
    pub indices: Vec<u32>,
    /// One per triangle: the cube's face (0..6), 0 for the smooth sphere and plane.
    pub face_ids: Vec<u32>,
}

impl MeshData {
    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// The three corners of triangle `t`.
    pub fn triangle(&self, t: usize) -> [DVec3; 3] {
        let i = &self.indices[3 * t..3 * t + 3];
        [
            self.positions[i[0] as usize],
            self.positions[i[1] as usize],
            self.positions[i[2] as usize],
        ]
    }

    /// The (unnormalized) geometric normal of triangle `t`, (b − a) × (c − a): it points to
    /// the side from which the triangle is counter-clockwise.
    pub fn geometric_normal(&self, t: usize) -> DVec3 {
        let [a, b, c] = self.triangle(t);
        (b - a).cross(c - a)
    }
}

impl Shape {
    /// The shape's name in scene files.
    pub fn name(&self) -> &'static str {
        match self {
            Shape::Cube => "cube",
            Shape::Sphere { .. } => "sphere",
            Shape::Plane { .. } => "plane",
        }
    }

    /// Number of distinct face ids (6 for the cube, 1 otherwise).
    pub fn face_count(&self) -> u32 {
        match self {
            Shape::Cube => 6,
            _ => 1,
        }
    }

    /// The triangle mesh of the shape, in object space.
    pub fn mesh(&self) -> MeshData {
        match *self {
            Shape::Cube => cube(),
            Shape::Sphere { segments, rings } => sphere(segments, rings),
            Shape::Plane { subdivisions } => plane(subdivisions),
        }
    }
}

fn cube() -> MeshData {
    // (normal, u, v) with u × v = normal; corners n ± u ± v.
    let x = DVec3::X;
    let y = DVec3::Y;
    let z = DVec3::Z;
    let faces = [
        (x, y, z),
        (-x, z, y),
        (y, z, x),
        (-y, x, z),
        (z, x, y),
        (-z, y, x),
    ];
    let mut m = MeshData::default();
    for (f, (n, u, v)) in faces.into_iter().enumerate() {
        debug_assert_eq!(u.cross(v), n);
        let base = m.positions.len() as u32;
        for c in [n - u - v, n + u - v, n + u + v, n - u + v] {
            m.positions.push(c);
            m.normals.push(n);
        }
        m.indices
            .extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
        m.face_ids.extend_from_slice(&[f as u32, f as u32]);
    }
    m
}

fn sphere(segments: u32, rings: u32) -> MeshData {
    let segments = segments.max(3);
    let rings = rings.max(2);
    let mut m = MeshData::default();
    let mut push = |p: DVec3| {
        m.positions.push(p);
        m.normals.push(p);
    };
    push(DVec3::Y); // north pole: index 0
    for i in 1..rings {
        let theta = PI * f64::from(i) / f64::from(rings);
        let (st, ct) = theta.sin_cos();
        for j in 0..segments {
            let phi = 2.0 * PI * f64::from(j) / f64::from(segments);
            let (sp, cp) = phi.sin_cos();
            push(dvec3(st * sp, ct, st * cp));
        }
    }
    push(-DVec3::Y); // south pole: last index
    let south = m.positions.len() as u32 - 1;
    let ring = |i: u32, j: u32| 1 + (i - 1) * segments + (j % segments);
    for j in 0..segments {
        m.indices
            .extend_from_slice(&[0, ring(1, j), ring(1, j + 1)]);
    }
    for i in 1..rings - 1 {
        for j in 0..segments {
            let (a0, a1) = (ring(i, j), ring(i, j + 1));
            let (b0, b1) = (ring(i + 1, j), ring(i + 1, j + 1));
            m.indices.extend_from_slice(&[a0, b0, a1, a1, b0, b1]);
        }
    }
    for j in 0..segments {
        m.indices
            .extend_from_slice(&[south, ring(rings - 1, j + 1), ring(rings - 1, j)]);
    }
    m.face_ids = vec![0; m.indices.len() / 3];
    m
}

fn plane(subdivisions: u32) -> MeshData {
    let n = subdivisions.max(1);
    let mut m = MeshData::default();
    for i in 0..=n {
        let x = -1.0 + 2.0 * f64::from(i) / f64::from(n);
        for k in 0..=n {
            let z = -1.0 + 2.0 * f64::from(k) / f64::from(n);
            m.positions.push(dvec3(x, 0.0, z));
            m.normals.push(DVec3::Y);
        }
    }
    let v = |i: u32, k: u32| i * (n + 1) + k;
    for i in 0..n {
        for k in 0..n {
            let (a, b, c, d) = (v(i, k), v(i, k + 1), v(i + 1, k), v(i + 1, k + 1));
            m.indices.extend_from_slice(&[a, b, c, c, b, d]);
        }
    }
    m.face_ids = vec![0; m.indices.len() / 3];
    m
}
