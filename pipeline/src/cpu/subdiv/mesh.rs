//! One level of a subdivision mesh in f64: topology, positions, sharpness,
//! face flags, primitive variables and each face's (u, v) domain.

use super::topology::{Topology, TopologyError, NONE};
use crate::subdiv_mesh::{CreaseMethod, InterpolateBoundary, Interpolation, SubdivisionMesh};
use glam::DVec3;
use std::collections::HashMap;
use std::fmt;

/// RenderMan and OpenSubdiv treat sharpness 10 and above as infinite.
pub const INFINITE_SHARPNESS: f64 = 10.0;

/// Sharpness as stored: values `>= 10` (and `inf`) become `f64::INFINITY`,
/// negative and NaN values 0.
pub fn normalize_sharpness(s: f64) -> f64 {
    if s >= INFINITE_SHARPNESS {
        f64::INFINITY
    } else if s > 0.0 {
        s
    } else {
        0.0
    }
}

/// The scheme options a mesh carries from level to level.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Options {
    pub interpolate_boundary: InterpolateBoundary,
    pub crease_method: CreaseMethod,
    /// The RIB `facevaryinginterpolateboundary` value (see
    /// [`super::refine`] for what each does).
    pub facevarying_boundary: i32,
}

/// A primitive variable refined along with the mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct Primvar {
    pub name: String,
    pub interpolation: Interpolation,
    /// Numbers per value.
    pub stride: usize,
    /// `count * stride` numbers (count per [`Interpolation::count`]).
    pub values: Vec<f64>,
}

/// Where a face lies in the (u, v) square of its level-1 ancestor (see the
/// module docs of [`super`]): the face's own point `(s, t)` is at
/// `origin + s * du + t * dv` in level-1 face `level1_face`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Domain {
    /// [`NONE`] on the control mesh (level 0), whose faces are not domains.
    pub level1_face: u32,
    pub origin: [f64; 2],
    pub du: [f64; 2],
    pub dv: [f64; 2],
}

impl Domain {
    pub const BASE: Domain = Domain {
        level1_face: NONE,
        origin: [0.0; 2],
        du: [1.0, 0.0],
        dv: [0.0, 1.0],
    };

    /// The level-1 (u, v) of this face's `(s, t)`.
    pub fn map(&self, s: f64, t: f64) -> [f64; 2] {
        [
            self.origin[0] + s * self.du[0] + t * self.dv[0],
            self.origin[1] + s * self.du[1] + t * self.dv[1],
        ]
    }

    /// The domain of quad child `k` (at corner `k`) of a face with this
    /// domain; level-1 faces are children of control faces.
    pub fn child(&self, level1_face: u32, k: usize) -> Domain {
        if self.level1_face == NONE {
            return Domain {
                level1_face,
                ..Domain::BASE
            };
        }
        // Child k's corner 0 is the parent's corner k; its u runs towards
        // the parent's corner k + 1, its v towards corner k - 1 (see the
        // module docs), each over half the parent.
        let (o, du, dv) = CHILD_FRAMES[k];
        Domain {
            level1_face: self.level1_face,
            origin: self.map(o[0], o[1]),
            du: scale_vec(self, du),
            dv: scale_vec(self, dv),
        }
    }
}

/// Quad child `k`'s origin and axes in its parent's (s, t).
pub const CHILD_FRAMES: [([f64; 2], [f64; 2], [f64; 2]); 4] = [
    ([0.0, 0.0], [0.5, 0.0], [0.0, 0.5]),
    ([1.0, 0.0], [0.0, 0.5], [-0.5, 0.0]),
    ([1.0, 1.0], [-0.5, 0.0], [0.0, -0.5]),
    ([0.0, 1.0], [0.0, -0.5], [0.5, 0.0]),
];

fn scale_vec(d: &Domain, v: [f64; 2]) -> [f64; 2] {
    [
        v[0] * d.du[0] + v[1] * d.dv[0],
        v[0] * d.du[1] + v[1] * d.dv[1],
    ]
}

/// Which quad child of a quad holds its point `(s, t)`, and the point in
/// the child's own (u, v) (the inverse of [`CHILD_FRAMES`]).
pub fn child_at(s: f64, t: f64) -> (usize, f64, f64) {
    match (s >= 0.5, t >= 0.5) {
        (false, false) => (0, 2.0 * s, 2.0 * t),
        (true, false) => (1, 2.0 * t, 2.0 * (1.0 - s)),
        (true, true) => (2, 2.0 * (1.0 - s), 2.0 * (1.0 - t)),
        (false, true) => (3, 2.0 * (1.0 - t), 2.0 * s),
    }
}

/// A mesh that cannot be refined: a topology error, or a tag naming a
/// face, vertex or edge that does not exist.
#[derive(Clone, Debug, PartialEq)]
pub enum MeshError {
    Topology(TopologyError),
    /// A `crease` tag (number `tag`) names vertices `a`, `b` that share no edge.
    CreaseNotAnEdge {
        tag: usize,
        a: u32,
        b: u32,
    },
    /// A `corner` or `crease` tag names vertex `vertex`, which does not exist.
    TagVertex {
        tag: usize,
        vertex: u32,
    },
    /// A `hole` tag names face `face`, which does not exist.
    HoleFace {
        face: u32,
    },
    /// `P` does not have one point per vertex, or a primitive variable has
    /// the wrong number of values.
    PrimvarSize {
        name: String,
        expected: usize,
        found: usize,
    },
}

impl fmt::Display for MeshError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MeshError::Topology(e) => e.fmt(f),
            MeshError::CreaseNotAnEdge { tag, a, b } => write!(
                f,
                "crease {tag}: vertices {a} and {b} are not joined by an edge of the mesh"
            ),
            MeshError::TagVertex { tag, vertex } => {
                write!(f, "tag {tag}: vertex {vertex} does not exist")
            }
            MeshError::HoleFace { face } => write!(f, "hole: face {face} does not exist"),
            MeshError::PrimvarSize {
                name,
                expected,
                found,
            } => write!(f, "{name:?} needs {expected} values, got {found}"),
        }
    }
}

impl std::error::Error for MeshError {}

impl From<TopologyError> for MeshError {
    fn from(e: TopologyError) -> Self {
        MeshError::Topology(e)
    }
}

/// One level of a Catmull-Clark mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct Mesh {
    pub topology: Topology,
    pub points: Vec<DVec3>,
    /// Per edge; boundary edges are infinitely sharp (as in OpenSubdiv:
    /// `interpolateboundary` decides only whether boundary faces are drawn
    /// and whether boundary corners are sharp).
    pub edge_sharpness: Vec<f64>,
    pub vertex_sharpness: Vec<f64>,
    /// Per face: a `hole` face or a descendant of one.
    pub hole: Vec<bool>,
    /// Per face: no limit surface (`interpolateboundary 0` and the control
    /// face touches the boundary), or a descendant of such a face.
    pub no_limit: Vec<bool>,
    pub domains: Vec<Domain>,
    pub primvars: Vec<Primvar>,
    pub options: Options,
    /// Refinement steps since the control mesh.
    pub level: u32,
}

/// A crease edge or chain for [`Mesh::new`].
#[derive(Clone, Debug, PartialEq)]
pub struct CreaseChain {
    pub vertices: Vec<u32>,
    pub sharpness: f64,
}

impl Mesh {
    /// The control mesh of a scene's subdivision mesh.
    pub fn from_scene(mesh: &SubdivisionMesh) -> Result<Mesh, MeshError> {
        let points: Vec<DVec3> = mesh
            .positions
            .iter()
            .map(|p| DVec3::new(p[0].into(), p[1].into(), p[2].into()))
            .collect();
        let creases: Vec<CreaseChain> = mesh
            .tags
            .creases
            .iter()
            .map(|c| CreaseChain {
                vertices: c.vertices.clone(),
                sharpness: c.sharpness.into(),
            })
            .collect();
        let corners: Vec<(u32, f64)> = mesh
            .tags
            .corners
            .iter()
            .map(|c| (c.vertex, c.sharpness.into()))
            .collect();
        let options = Options {
            interpolate_boundary: mesh.tags.interpolate_boundary,
            crease_method: mesh.tags.crease_method,
            facevarying_boundary: mesh.tags.facevarying_interpolate_boundary,
        };
        let indices: Vec<i64> = mesh.vertex_indices.iter().map(|&i| i64::from(i)).collect();
        let mut m = Mesh::new(
            &mesh.face_vertex_counts,
            &indices,
            points,
            &creases,
            &corners,
            &mesh.tags.holes,
            options,
        )?;
        if let Some(st) = &mesh.st {
            m.add_primvar(Primvar {
                name: "st".into(),
                interpolation: st.interpolation,
                stride: 2,
                values: st.values.iter().flat_map(|v| v.map(f64::from)).collect(),
            })?;
        }
        if let Some(cs) = &mesh.color {
            m.add_primvar(Primvar {
                name: "Cs".into(),
                interpolation: cs.interpolation,
                stride: 3,
                values: cs.values.iter().flat_map(|v| v.map(f64::from)).collect(),
            })?;
        }
        Ok(m)
    }

    /// Builds a control mesh: `counts` and `indices` are RIB's `nvertices`
    /// and `vertices`, `points` one per vertex.
    pub fn new(
        counts: &[u32],
        indices: &[i64],
        points: Vec<DVec3>,
        creases: &[CreaseChain],
        corners: &[(u32, f64)],
        holes: &[u32],
        options: Options,
    ) -> Result<Mesh, MeshError> {
        let topology = Topology::new(points.len(), counts, indices)?;
        let nv = points.len();
        let edge_lookup = edge_map(&topology);
        let mut edge_sharpness = vec![0.0; topology.edge_count()];
        for (tag, chain) in creases.iter().enumerate() {
            for &v in &chain.vertices {
                if v as usize >= nv {
                    return Err(MeshError::TagVertex { tag, vertex: v });
                }
            }
            for w in chain.vertices.windows(2) {
                let (a, b) = (w[0], w[1]);
                let Some(&e) = edge_lookup.get(&(a.min(b), a.max(b))) else {
                    return Err(MeshError::CreaseNotAnEdge { tag, a, b });
                };
                edge_sharpness[e as usize] = normalize_sharpness(chain.sharpness);
            }
        }
        let mut vertex_sharpness = vec![0.0; nv];
        for (tag, &(v, s)) in corners.iter().enumerate() {
            if v as usize >= nv {
                return Err(MeshError::TagVertex { tag, vertex: v });
            }
            vertex_sharpness[v as usize] = normalize_sharpness(s);
        }
        let faces = topology.face_count();
        let mut hole = vec![false; faces];
        for &f in holes {
            if f as usize >= faces {
                return Err(MeshError::HoleFace { face: f });
            }
            hole[f as usize] = true;
        }
        let mut no_limit = vec![false; faces];
        for (e, s) in edge_sharpness.iter_mut().enumerate() {
            if topology.is_boundary_edge(e) {
                *s = f64::INFINITY;
            }
        }
        for v in 0..nv as u32 {
            if !topology.is_boundary_vertex(v) {
                continue;
            }
            let ring = topology.ring(v);
            match options.interpolate_boundary {
                InterpolateBoundary::None => {
                    for &f in &ring.faces {
                        no_limit[f as usize] = true;
                    }
                }
                InterpolateBoundary::EdgesAndCorners if ring.faces.len() == 1 => {
                    vertex_sharpness[v as usize] = f64::INFINITY;
                }
                _ => {}
            }
        }
        Ok(Mesh {
            topology,
            points,
            edge_sharpness,
            vertex_sharpness,
            hole,
            no_limit,
            domains: vec![Domain::BASE; faces],
            primvars: Vec::new(),
            options,
            level: 0,
        })
    }

    /// Adds a primitive variable after checking its size.
    pub fn add_primvar(&mut self, p: Primvar) -> Result<(), MeshError> {
        let t = &self.topology;
        let expected = p
            .interpolation
            .count(t.vertex_count, t.face_count(), t.corner_count())
            * p.stride;
        if p.values.len() != expected {
            return Err(MeshError::PrimvarSize {
                name: p.name.clone(),
                expected,
                found: p.values.len(),
            });
        }
        self.primvars.push(p);
        Ok(())
    }

    pub fn primvar(&self, name: &str) -> Option<&Primvar> {
        self.primvars.iter().find(|p| p.name == name)
    }

    /// Whether face `f` is drawn: not a hole and with a limit surface.
    pub fn renderable(&self, f: usize) -> bool {
        !self.hole[f] && !self.no_limit[f]
    }

    /// Sharpness of the edge of half-edge `h`.
    pub fn half_edge_sharpness(&self, h: u32) -> f64 {
        self.edge_sharpness[self.topology.he(h).edge as usize]
    }

    /// `V - E + F`.
    pub fn euler_characteristic(&self) -> i64 {
        let t = &self.topology;
        let used = t.vertex_out.iter().filter(|&&h| h != NONE).count() as i64;
        used - t.edge_count() as i64 + t.face_count() as i64
    }

    /// The mesh of the given faces only (positions, sharpness, flags and
    /// domains copied; primitive variables dropped), and for each of its
    /// vertices the vertex it came from. Edges that become boundary edges
    /// turn infinitely sharp, which changes the rules only at vertices whose
    /// faces are not all included.
    pub fn extract(&self, faces: &[u32]) -> (Mesh, Vec<u32>) {
        let t = &self.topology;
        let mut new_of = HashMap::new();
        let mut old_of = Vec::new();
        let mut counts = Vec::with_capacity(faces.len());
        let mut indices = Vec::new();
        for &f in faces {
            counts.push(t.face_size(f as usize) as u32);
            for v in t.face_vertices(f as usize) {
                let n = *new_of.entry(v).or_insert_with(|| {
                    old_of.push(v);
                    old_of.len() as u32 - 1
                });
                indices.push(i64::from(n));
            }
        }
        let topology = Topology::new(old_of.len(), &counts, &indices)
            .expect("a subset of a valid mesh's faces is valid");
        let mut edge_sharpness = vec![0.0; topology.edge_count()];
        for (i, &f) in faces.iter().enumerate() {
            let (s_old, s_new) = (t.face_start[f as usize], topology.face_start[i]);
            for c in 0..t.face_size(f as usize) as u32 {
                let e_new = topology.he(s_new + c).edge as usize;
                edge_sharpness[e_new] = self.half_edge_sharpness(s_old + c);
            }
        }
        for (e, s) in edge_sharpness.iter_mut().enumerate() {
            if topology.is_boundary_edge(e) {
                *s = f64::INFINITY;
            }
        }
        let pick = |v: &[bool]| faces.iter().map(|&f| v[f as usize]).collect::<Vec<_>>();
        let mesh = Mesh {
            points: old_of.iter().map(|&v| self.points[v as usize]).collect(),
            vertex_sharpness: old_of
                .iter()
                .map(|&v| self.vertex_sharpness[v as usize])
                .collect(),
            edge_sharpness,
            hole: pick(&self.hole),
            no_limit: pick(&self.no_limit),
            domains: faces.iter().map(|&f| self.domains[f as usize]).collect(),
            primvars: Vec::new(),
            options: self.options,
            level: self.level,
            topology,
        };
        (mesh, old_of)
    }

    /// The faces that share a vertex with any of `vertices`, in ascending
    /// order.
    pub fn faces_around(&self, vertices: impl IntoIterator<Item = u32>) -> Vec<u32> {
        let mut faces: Vec<u32> = vertices
            .into_iter()
            .flat_map(|v| self.topology.ring(v).faces)
            .collect();
        faces.sort_unstable();
        faces.dedup();
        faces
    }
}

/// Undirected vertex pair → edge index.
pub fn edge_map(t: &Topology) -> HashMap<(u32, u32), u32> {
    (0..t.edge_count())
        .map(|e| {
            let [a, b] = t.edge_vertices(e);
            ((a.min(b), a.max(b)), e as u32)
        })
        .collect()
}
