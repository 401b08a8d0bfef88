//! The meshes of the shapes: winding, normals, face ids, no degenerate triangles.

use glam::DVec3;
use luz_scene::{MeshData, Shape};
use std::collections::HashMap;

fn shapes() -> Vec<Shape> {
    vec![
        Shape::Cube,
        Shape::Sphere {
            segments: 64,
            rings: 32,
        },
        Shape::Sphere {
            segments: 3,
            rings: 2,
        },
        Shape::Sphere {
            segments: 7,
            rings: 5,
        },
        Shape::Plane { subdivisions: 16 },
        Shape::Plane { subdivisions: 1 },
    ]
}

fn check_common(m: &MeshData) {
    assert_eq!(m.positions.len(), m.normals.len());
    assert_eq!(m.indices.len() % 3, 0);
    assert_eq!(m.face_ids.len(), m.triangle_count());
    for &i in &m.indices {
        assert!((i as usize) < m.positions.len());
    }
    for n in &m.normals {
        assert!((n.length() - 1.0).abs() < 1e-12);
    }
    for t in 0..m.triangle_count() {
        let g = m.geometric_normal(t);
        // No degenerate triangles.
        assert!(g.length() > 1e-9, "triangle {t} is degenerate");
        // The CCW normal agrees with every vertex normal.
        for k in 0..3 {
            let n = m.normals[m.indices[3 * t + k] as usize];
            assert!(g.dot(n) > 0.0, "triangle {t}: {g} vs vertex normal {n}");
        }
    }
}

/// Every directed edge is matched by its reverse exactly once: a closed, consistently wound
/// surface.
fn check_closed(m: &MeshData) {
    let mut edges: HashMap<(DVecKey, DVecKey), i32> = HashMap::new();
    for t in 0..m.triangle_count() {
        let tri = m.triangle(t);
        for k in 0..3 {
            let (a, b) = (key(tri[k]), key(tri[(k + 1) % 3]));
            *edges.entry((a, b)).or_insert(0) += 1;
        }
    }
    for (&(a, b), &n) in &edges {
        assert_eq!(n, 1, "edge used twice in the same direction");
        assert_eq!(edges.get(&(b, a)), Some(&1), "open edge");
    }
}

type DVecKey = (i64, i64, i64);
fn key(v: DVec3) -> DVecKey {
    let q = |x: f64| (x * 1e9).round() as i64;
    (q(v.x), q(v.y), q(v.z))
}

#[test]
fn all_shapes_have_consistent_normals() {
    for s in shapes() {
        check_common(&s.mesh());
    }
}

#[test]
fn closed_meshes_wind_outwards() {
    for s in shapes() {
        if matches!(s, Shape::Plane { .. }) {
            continue;
        }
        let m = s.mesh();
        check_closed(&m);
        for t in 0..m.triangle_count() {
            let [a, b, c] = m.triangle(t);
            let centroid = (a + b + c) / 3.0;
            assert!(
                m.geometric_normal(t).dot(centroid) > 0.0,
                "{s:?} triangle {t}"
            );
        }
    }
}

#[test]
fn cube() {
    let m = Shape::Cube.mesh();
    assert_eq!(m.positions.len(), 24);
    assert_eq!(m.triangle_count(), 12);
    for f in 0..6 {
        assert_eq!(m.face_ids.iter().filter(|&&x| x == f).count(), 2);
    }
    let normals = [
        DVec3::X,
        -DVec3::X,
        DVec3::Y,
        -DVec3::Y,
        DVec3::Z,
        -DVec3::Z,
    ];
    for t in 0..12 {
        let n = normals[m.face_ids[t] as usize];
        assert!((m.geometric_normal(t).normalize() - n).length() < 1e-12);
        for p in m.triangle(t) {
            assert_eq!(p.abs(), DVec3::ONE);
            assert_eq!(p.dot(n), 1.0);
        }
    }
}

#[test]
fn sphere() {
    let m = Shape::Sphere {
        segments: 64,
        rings: 32,
    }
    .mesh();
    assert_eq!(m.positions.len(), 64 * 31 + 2);
    assert_eq!(m.triangle_count(), 2 * 64 * 31);
    assert!(m.face_ids.iter().all(|&f| f == 0));
    for (p, n) in m.positions.iter().zip(&m.normals) {
        assert!((p.length() - 1.0).abs() < 1e-12);
        assert!((*p - *n).length() < 1e-12);
    }
    let ys: Vec<f64> = m.positions.iter().map(|p| p.y).collect();
    assert_eq!(ys.iter().cloned().fold(f64::MIN, f64::max), 1.0);
    assert_eq!(ys.iter().cloned().fold(f64::MAX, f64::min), -1.0);
}

#[test]
fn plane() {
    let m = Shape::Plane { subdivisions: 16 }.mesh();
    assert_eq!(m.positions.len(), 17 * 17);
    assert_eq!(m.triangle_count(), 2 * 16 * 16);
    assert!(m.face_ids.iter().all(|&f| f == 0));
    let mut area = 0.0;
    for t in 0..m.triangle_count() {
        let g = m.geometric_normal(t);
        assert!(g.x == 0.0 && g.z == 0.0 && g.y > 0.0);
        area += g.length() / 2.0;
    }
    assert!((area - 4.0).abs() < 1e-12);
    for p in &m.positions {
        assert_eq!(p.y, 0.0);
        assert!(p.x.abs() <= 1.0 && p.z.abs() <= 1.0);
    }
}
