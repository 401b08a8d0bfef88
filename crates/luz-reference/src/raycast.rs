//! Ray casting of a scene's triangles in view space, with the triangles binned to screen
//! tiles by their projected bounding boxes.

use crate::fragment::shade;
use glam::{DMat3, DVec3, DVec4};
use luz_model::Shading;
use luz_scene::{Fog, Material, Scene, ViewLights};

/// Side of a screen tile, pixels.
const TILE: u32 = 16;
/// Barycentric tolerance: rays through a shared edge hit one of its two triangles.
const BARY_EPS: f64 = 1e-12;

/// What a ray hit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    /// Index of the mesh in `Scene::meshes`.
    pub mesh: u32,
    /// Face id of the triangle (see `luz_scene::MeshData::face_ids`).
    pub face: u32,
    /// Index of the triangle within its mesh.
    pub triangle: u32,
    /// View-space depth −P.z (the ray parameter: rays have direction z = −1).
    pub depth: f64,
    /// View-space position P of the hit.
    pub position: DVec3,
    /// Unit normal: the barycentric interpolation of the view-space vertex normals (normal
    /// matrix applied, not normalized per vertex), normalized.
    pub normal: DVec3,
    /// Perspective-correct barycentric coordinates of the hit (weights of the triangle's
    /// first, second and third vertex).
    pub barycentric: DVec3,
    /// The triangle's index among the tracer's triangles.
    pub id: u32,
}

/// A front-facing view-space triangle.
#[derive(Debug, Clone)]
struct Tri {
    a: DVec3,
    e1: DVec3,
    e2: DVec3,
    n: [DVec3; 3],
    /// The colour lit at each vertex (per-vertex shading only).
    vertex_colors: [DVec3; 3],
    /// Screen-space bounding box (min x, min y, max x, max y), in pixels, with a margin.
    bbox: [f64; 4],
    mesh: u32,
    face: u32,
    index: u32,
    /// Its index in `Tracer::tris`.
    id: u32,
}

/// A scene prepared for ray casting: view-space triangles, tiles, lights, materials.
#[derive(Debug, Clone)]
pub struct Tracer {
    width: u32,
    height: u32,
    /// tan(fov/2)·aspect and tan(fov/2): the image plane at z = −1 spans ±these.
    tan_x: f64,
    tan_y: f64,
    near: f64,
    far: f64,
    tris: Vec<Tri>,
    tiles_x: u32,
    tiles_y: u32,
    tiles: Vec<Vec<u32>>,
    materials: Vec<Material>,
    ambient: DVec3,
    lights: ViewLights,
    fog: Option<Fog>,
    shading: Shading,
}

impl Tracer {
    /// Transforms every mesh of `scene` to view space (f64), culls back faces and triangles
    /// wholly outside the depth range, and bins the rest to screen tiles. Hits are shaded per
    /// fragment.
    pub fn new(scene: &Scene) -> Tracer {
        Tracer::with_shading(scene, Shading::Fragment)
    }

    /// As [`Tracer::new`], shading hits as `shading` says: per fragment (the interpolated
    /// normal, normalized, lit at the hit), or per vertex (each vertex lit with its own
    /// normal, normalized, and the colours interpolated with the hit's perspective-correct
    /// barycentric weights: Gouraud, as the `vertex` tier draws).
    pub fn with_shading(scene: &Scene, shading: Shading) -> Tracer {
        let (w, h) = (scene.width, scene.height);
        let tan_y = (scene.camera.fov_radians() / 2.0).tan();
        let tan_x = tan_y * scene.aspect();
        let (near, far) = (scene.camera.near, scene.camera.far);
        let view = scene.view_matrix();
        let tiles_x = w.div_ceil(TILE);
        let tiles_y = h.div_ceil(TILE);
        let mut tracer = Tracer {
            width: w,
            height: h,
            tan_x,
            tan_y,
            near,
            far,
            tris: Vec::new(),
            tiles_x,
            tiles_y,
            tiles: vec![Vec::new(); (tiles_x * tiles_y) as usize],
            materials: scene.meshes.iter().map(|m| m.material).collect(),
            ambient: scene.ambient,
            lights: scene.lights_in_view_space(),
            fog: scene.fog,
            shading,
        };
        for (mi, mesh) in scene.meshes.iter().enumerate() {
            let mv = view * mesh.model_matrix();
            let nm = DMat3::from_mat4(mv).inverse().transpose();
            let data = mesh.shape.mesh();
            let pos: Vec<DVec3> = data
                .positions
                .iter()
                .map(|&p| (mv * DVec4::from((p, 1.0))).truncate())
                .collect();
            let nrm: Vec<DVec3> = data.normals.iter().map(|&n| nm * n).collect();
            for t in 0..data.triangle_count() {
                let i = &data.indices[3 * t..3 * t + 3];
                let (ia, ib, ic) = (i[0] as usize, i[1] as usize, i[2] as usize);
                let (a, b, c) = (pos[ia], pos[ib], pos[ic]);
                let e1 = b - a;
                let e2 = c - a;
                // Front facing: the geometric (CCW) normal points towards the eye at the origin.
                if e1.cross(e2).dot(a) >= 0.0 {
                    continue;
                }
                let zs = [a.z, b.z, c.z];
                if zs.iter().all(|&z| -z < near) || zs.iter().all(|&z| -z > far) {
                    continue;
                }
                let Some(bbox) = tracer.screen_bbox([a, b, c]) else {
                    continue;
                };
                let id = tracer.tris.len() as u32;
                let n = [nrm[ia], nrm[ib], nrm[ic]];
                let vertex_colors = match shading {
                    Shading::Fragment => [DVec3::ZERO; 3],
                    Shading::Vertex => {
                        let lit = |p: DVec3, n: DVec3| tracer.shade_at(mi, p, n.normalize());
                        [lit(a, n[0]), lit(b, n[1]), lit(c, n[2])]
                    }
                };
                tracer.tris.push(Tri {
                    a,
                    e1,
                    e2,
                    n,
                    vertex_colors,
                    bbox,
                    mesh: mi as u32,
                    face: data.face_ids[t],
                    index: t as u32,
                    id,
                });
                tracer.add_to_tiles(id, bbox);
            }
        }
        tracer
    }

    /// Triangle `id` listed in every tile its screen box `bbox` meets.
    fn add_to_tiles(&mut self, id: u32, bbox: [f64; 4]) {
        let (tx0, ty0) = self.tile_of(bbox[0], bbox[1]);
        let (tx1, ty1) = self.tile_of(bbox[2], bbox[3]);
        for ty in ty0..=ty1 {
            for tx in tx0..=tx1 {
                self.tiles[(ty * self.tiles_x + tx) as usize].push(id);
            }
        }
    }

    /// The screen box (x0, y0, x1, y1, in pixels, a pixel of margin) a front-facing view-space
    /// triangle `v` can cover, or `None` when it is off the screen. A triangle that crosses the
    /// near plane is tested everywhere: the projection of its visible part is not bounded by
    /// its vertices'.
    fn screen_bbox(&self, v: [DVec3; 3]) -> Option<[f64; 4]> {
        let bbox = if v.iter().all(|p| -p.z >= self.near) {
            let mut bb = [
                f64::INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::NEG_INFINITY,
            ];
            for p in v {
                let (sx, sy) = self.to_screen(p);
                bb = [bb[0].min(sx), bb[1].min(sy), bb[2].max(sx), bb[3].max(sy)];
            }
            [bb[0] - 1.0, bb[1] - 1.0, bb[2] + 1.0, bb[3] + 1.0]
        } else {
            [
                f64::NEG_INFINITY,
                f64::NEG_INFINITY,
                f64::INFINITY,
                f64::INFINITY,
            ]
        };
        let off = bbox[2] < 0.0
            || bbox[3] < 0.0
            || bbox[0] > f64::from(self.width)
            || bbox[1] > f64::from(self.height);
        (!off).then_some(bbox)
    }

    /// Screen position (pixels, x right, y down, 0..width and 0..height) of a view-space
    /// point in front of the camera.
    fn to_screen(&self, v: DVec3) -> (f64, f64) {
        let ndc_x = v.x / (-v.z) / self.tan_x;
        let ndc_y = v.y / (-v.z) / self.tan_y;
        (
            (ndc_x + 1.0) * 0.5 * f64::from(self.width),
            (1.0 - ndc_y) * 0.5 * f64::from(self.height),
        )
    }

    /// The tile holding screen position (sx, sy), clamped to the grid.
    fn tile_of(&self, sx: f64, sy: f64) -> (u32, u32) {
        let t = |s: f64, n: u32| {
            let f = (s / f64::from(TILE)).floor();
            if f.is_nan() || f < 0.0 {
                0
            } else {
                (f.min(f64::from(n - 1))) as u32
            }
        };
        (t(sx, self.tiles_x), t(sy, self.tiles_y))
    }

    /// Number of front-facing triangles kept.
    pub fn triangle_count(&self) -> usize {
        self.tris.len()
    }

    /// Casts the ray through screen position (sx, sy) in pixels (x right, y down; the centre
    /// of pixel (x, y) is (x + 0.5, y + 0.5)): NDC x = 2·sx/W − 1, y = 1 − 2·sy/H.
    pub fn trace_pixel(&self, sx: f64, sy: f64) -> Option<Hit> {
        let (w, h) = (f64::from(self.width), f64::from(self.height));
        if !(0.0..=w).contains(&sx) || !(0.0..=h).contains(&sy) {
            return self.trace_all(sx, sy);
        }
        let (tx, ty) = self.tile_of(sx, sy);
        let list = &self.tiles[(ty * self.tiles_x + tx) as usize];
        self.nearest(list.iter().map(|&i| &self.tris[i as usize]), sx, sy)
    }

    /// As [`Tracer::trace_pixel`], but tests every triangle (no tiles): slow, for checks.
    pub fn trace_all(&self, sx: f64, sy: f64) -> Option<Hit> {
        self.nearest(self.tris.iter(), sx, sy)
    }

    fn nearest<'t>(&self, tris: impl Iterator<Item = &'t Tri>, sx: f64, sy: f64) -> Option<Hit> {
        let ndc_x = 2.0 * sx / f64::from(self.width) - 1.0;
        let ndc_y = 1.0 - 2.0 * sy / f64::from(self.height);
        let d = DVec3::new(ndc_x * self.tan_x, ndc_y * self.tan_y, -1.0);
        let mut best: Option<(f64, f64, f64, &Tri)> = None;
        for tri in tris {
            let bb = &tri.bbox;
            if sx < bb[0] || sx > bb[2] || sy < bb[1] || sy > bb[3] {
                continue;
            }
            // Möller–Trumbore, ray from the origin.
            let pvec = d.cross(tri.e2);
            let det = tri.e1.dot(pvec);
            if det <= 0.0 {
                continue;
            }
            let inv = 1.0 / det;
            let tvec = -tri.a;
            let u = tvec.dot(pvec) * inv;
            if !(-BARY_EPS..=1.0 + BARY_EPS).contains(&u) {
                continue;
            }
            let qvec = tvec.cross(tri.e1);
            let v = d.dot(qvec) * inv;
            if v < -BARY_EPS || u + v > 1.0 + BARY_EPS {
                continue;
            }
            let t = tri.e2.dot(qvec) * inv;
            if !(self.near..=self.far).contains(&t) {
                continue;
            }
            if best.is_none_or(|b| t < b.0) {
                best = Some((t, u, v, tri));
            }
        }
        best.map(|(t, u, v, tri)| {
            let w0 = 1.0 - u - v;
            let n = w0 * tri.n[0] + u * tri.n[1] + v * tri.n[2];
            let normal = match n.try_normalize() {
                Some(n) => n,
                None => tri.e1.cross(tri.e2).normalize(),
            };
            Hit {
                mesh: tri.mesh,
                face: tri.face,
                triangle: tri.index,
                depth: t,
                position: t * d,
                normal,
                barycentric: DVec3::new(w0, u, v),
                id: tri.id,
            }
        })
    }

    /// The shaded colour of a hit (the spec's shading, clamp and fog), or the background
    /// (the fog colour, black without fog).
    pub fn color_of(&self, hit: Option<&Hit>) -> DVec3 {
        match (hit, self.shading) {
            (Some(h), Shading::Fragment) => self.shade_at(h.mesh as usize, h.position, h.normal),
            (Some(h), Shading::Vertex) => {
                let c = &self.tris[h.id as usize].vertex_colors;
                let w = h.barycentric;
                w.x * c[0] + w.y * c[1] + w.z * c[2]
            }
            (None, _) => self.background(),
        }
    }

    /// The spec's shading of mesh `mesh`'s material at view-space `p` with unit normal `n`.
    fn shade_at(&self, mesh: usize, p: DVec3, n: DVec3) -> DVec3 {
        shade(
            &self.materials[mesh],
            self.ambient,
            &self.lights,
            self.fog.as_ref(),
            p,
            n,
        )
    }

    /// The background colour: the fog colour, or black without fog.
    pub fn background(&self) -> DVec3 {
        self.fog.map_or(DVec3::ZERO, |f| f.color)
    }
}
