//! The half-edge structure of a polygon mesh, with boundary half-edges.
//!
//! Face `f`'s half-edges are `face_start[f] .. face_start[f + 1]`, in the
//! face's corner order: half-edge `face_start[f] + c` leaves corner `c`
//! towards corner `c + 1`, so face half-edge indices are the face-vertex
//! (facevarying) indices of the input. After them come the boundary
//! half-edges (`face == NONE`): one opposite every face half-edge that has no
//! neighbour, linked into loops that run against the faces' orientation.
//! Every half-edge therefore has a twin.

use std::collections::HashMap;
use std::fmt;

/// "No such element" in the index arrays.
pub const NONE: u32 = u32::MAX;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct HalfEdge {
    /// The vertex it leaves.
    pub origin: u32,
    /// The opposite half-edge (same edge, other direction); always present.
    pub twin: u32,
    pub next: u32,
    pub prev: u32,
    /// Its face, or [`NONE`] for a boundary half-edge.
    pub face: u32,
    /// Its (undirected) edge.
    pub edge: u32,
}

/// Why a face list is not a manifold, consistently oriented polygon mesh.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum TopologyError {
    /// A face with fewer than 3 corners.
    TooFewVertices { face: usize, count: usize },
    /// Face-vertex `position` (an index into the vertex index list) names a
    /// vertex that does not exist.
    IndexOutOfRange {
        position: usize,
        index: i64,
        vertices: usize,
    },
    /// A face uses a vertex twice (at face-vertex `position`).
    RepeatedVertex {
        face: usize,
        vertex: u32,
        position: usize,
    },
    /// The edge `a`–`b` is used by more than two faces.
    NonManifoldEdge { a: u32, b: u32, faces: Vec<usize> },
    /// Two faces run along the edge `a`→`b` in the same direction: their
    /// orientations disagree.
    InconsistentOrientation { a: u32, b: u32, faces: [usize; 2] },
    /// The faces around `vertex` do not form one fan (a "bowtie" vertex).
    NonManifoldVertex { vertex: u32 },
    /// The face-vertex counts add up to `expected`, but `found` indices are given.
    IndexCount { expected: usize, found: usize },
}

impl fmt::Display for TopologyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TopologyError::TooFewVertices { face, count } => {
                write!(f, "face {face} has {count} vertices (at least 3 needed)")
            }
            TopologyError::IndexOutOfRange {
                position,
                index,
                vertices,
            } => write!(
                f,
                "vertex index {index} (entry {position}) is out of range: the mesh has {vertices} vertices"
            ),
            TopologyError::RepeatedVertex { face, vertex, .. } => {
                write!(f, "face {face} uses vertex {vertex} more than once")
            }
            TopologyError::NonManifoldEdge { a, b, faces } => write!(
                f,
                "non-manifold edge {a}-{b}: it is used by {} faces ({}), at most 2 allowed",
                faces.len(),
                faces
                    .iter()
                    .map(|x| x.to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            TopologyError::InconsistentOrientation { a, b, faces } => write!(
                f,
                "faces {} and {} both run along edge {a}->{b}: their orientations are inconsistent",
                faces[0], faces[1]
            ),
            TopologyError::NonManifoldVertex { vertex } => write!(
                f,
                "non-manifold vertex {vertex}: its faces do not form a single fan"
            ),
            TopologyError::IndexCount { expected, found } => write!(
                f,
                "the face vertex counts add up to {expected} but {found} vertex indices are given"
            ),
        }
    }
}

impl std::error::Error for TopologyError {}

/// A validated half-edge mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct Topology {
    pub vertex_count: usize,
    /// `faces + 1` entries: face `f`'s half-edges are
    /// `face_start[f] .. face_start[f + 1]`.
    pub face_start: Vec<u32>,
    pub half_edges: Vec<HalfEdge>,
    /// One outgoing half-edge per vertex, [`NONE`] for a vertex no face
    /// uses. For a boundary vertex it is the face half-edge whose twin is a
    /// boundary half-edge, so that [`Topology::ring`] starts at the boundary.
    pub vertex_out: Vec<u32>,
    /// One half-edge per edge (the face half-edge with the smaller index).
    pub edge_half: Vec<u32>,
}

/// The half-edges and faces around a vertex, in rotation order:
/// `faces[i]` has the corners `v, dest(out[i]), …, dest(out[i + 1])` (its
/// half-edge `out[i]` leaves `v`), so consecutive faces share `out[i + 1]`'s
/// edge. For an interior vertex `out.len() == faces.len()` (and the last
/// face wraps round to `out[0]`); for a boundary vertex `out` has one more
/// entry, and `out[0]`'s and the last `out`'s edges are the boundary edges.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Ring {
    pub out: Vec<u32>,
    pub faces: Vec<u32>,
}

impl Ring {
    pub fn is_boundary(&self) -> bool {
        self.out.len() != self.faces.len()
    }

    /// The number of incident edges.
    pub fn valence(&self) -> usize {
        self.out.len()
    }
}

impl Topology {
    /// Builds and validates the half-edge mesh of `counts` faces over
    /// `indices` (RIB `nvertices` and `vertices`) with `vertex_count`
    /// vertices.
    pub fn new(
        vertex_count: usize,
        counts: &[u32],
        indices: &[i64],
    ) -> Result<Topology, TopologyError> {
        let expected: usize = counts.iter().map(|&c| c as usize).sum();
        if expected != indices.len() {
            return Err(TopologyError::IndexCount {
                expected,
                found: indices.len(),
            });
        }
        let mut face_start = Vec::with_capacity(counts.len() + 1);
        let mut start = 0usize;
        for (face, &count) in counts.iter().enumerate() {
            if count < 3 {
                return Err(TopologyError::TooFewVertices {
                    face,
                    count: count as usize,
                });
            }
            face_start.push(start as u32);
            start += count as usize;
        }
        face_start.push(start as u32);
        let mut verts = Vec::with_capacity(indices.len());
        for (position, &index) in indices.iter().enumerate() {
            if index < 0 || index as u64 >= vertex_count as u64 {
                return Err(TopologyError::IndexOutOfRange {
                    position,
                    index,
                    vertices: vertex_count,
                });
            }
            verts.push(index as u32);
        }
        for face in 0..counts.len() {
            let (s, e) = (face_start[face] as usize, face_start[face + 1] as usize);
            for i in s..e {
                if verts[s..i].contains(&verts[i]) {
                    return Err(TopologyError::RepeatedVertex {
                        face,
                        vertex: verts[i],
                        position: i,
                    });
                }
            }
        }
        let corners = verts.len();
        let mut half_edges = Vec::with_capacity(corners * 5 / 4 + 4);
        let mut face_of = vec![0u32; corners];
        for face in 0..counts.len() {
            let (s, e) = (face_start[face] as usize, face_start[face + 1] as usize);
            for i in s..e {
                face_of[i] = face as u32;
                let next = if i + 1 == e { s } else { i + 1 };
                let prev = if i == s { e - 1 } else { i - 1 };
                half_edges.push(HalfEdge {
                    origin: verts[i],
                    twin: NONE,
                    next: next as u32,
                    prev: prev as u32,
                    face: face as u32,
                    edge: NONE,
                });
            }
        }
        let dest = |h: &[HalfEdge], i: usize| h[h[i].next as usize].origin;
        // Undirected edge → its index; edges are numbered in the order of
        // their first half-edge.
        let mut by_edge: HashMap<(u32, u32), u32> = HashMap::with_capacity(corners);
        let mut edge_half: Vec<u32> = Vec::with_capacity(corners / 2 + 4);
        for i in 0..corners {
            let (a, b) = (half_edges[i].origin, dest(&half_edges, i));
            let key = (a.min(b), a.max(b));
            match by_edge.get(&key) {
                None => {
                    by_edge.insert(key, edge_half.len() as u32);
                    half_edges[i].edge = edge_half.len() as u32;
                    edge_half.push(i as u32);
                }
                Some(&e) => {
                    let h0 = edge_half[e as usize] as usize;
                    if half_edges[h0].twin != NONE {
                        let faces: Vec<usize> = (0..corners)
                            .filter(|&j| {
                                let (c, d) = (half_edges[j].origin, dest(&half_edges, j));
                                (c.min(d), c.max(d)) == key
                            })
                            .map(|j| face_of[j] as usize)
                            .collect();
                        return Err(TopologyError::NonManifoldEdge {
                            a: key.0,
                            b: key.1,
                            faces,
                        });
                    }
                    if half_edges[h0].origin == a {
                        return Err(TopologyError::InconsistentOrientation {
                            a,
                            b,
                            faces: [face_of[h0] as usize, face_of[i] as usize],
                        });
                    }
                    half_edges[h0].twin = i as u32;
                    half_edges[i].twin = h0 as u32;
                    half_edges[i].edge = e;
                }
            }
        }
        // Boundary half-edges opposite the unmatched face half-edges.
        let mut boundary_out: HashMap<u32, u32> = HashMap::new();
        for i in 0..corners {
            if half_edges[i].twin != NONE {
                continue;
            }
            let b = half_edges.len() as u32;
            let origin = dest(&half_edges, i);
            if boundary_out.insert(origin, b).is_some() {
                return Err(TopologyError::NonManifoldVertex { vertex: origin });
            }
            let edge = half_edges[i].edge;
            half_edges[i].twin = b;
            half_edges.push(HalfEdge {
                origin,
                twin: i as u32,
                next: NONE,
                prev: NONE,
                face: NONE,
                edge,
            });
        }
        // A boundary half-edge b→a continues with the one leaving a.
        for b in corners..half_edges.len() {
            let to = half_edges[half_edges[b].twin as usize].origin;
            let next = boundary_out[&to];
            half_edges[b].next = next;
            half_edges[next as usize].prev = b as u32;
        }
        let mut vertex_out = vec![NONE; vertex_count];
        let mut out_count = vec![0u32; vertex_count];
        for (i, h) in half_edges.iter().enumerate().take(corners) {
            out_count[h.origin as usize] += 1;
            if vertex_out[h.origin as usize] == NONE {
                vertex_out[h.origin as usize] = i as u32;
            }
        }
        for (&v, &b) in &boundary_out {
            // The face half-edge leaving v whose twin is a boundary one is
            // the twin of the boundary half-edge arriving at v.
            let arriving = half_edges[b as usize].prev;
            vertex_out[v as usize] = half_edges[arriving as usize].twin;
        }
        let topology = Topology {
            vertex_count,
            face_start,
            half_edges,
            vertex_out,
            edge_half,
        };
        // Every face half-edge leaving a vertex must be reached by one walk
        // around it, or its faces form several fans.
        for (v, &count) in out_count.iter().enumerate() {
            if topology.vertex_out[v] != NONE
                && topology.ring(v as u32).faces.len() != count as usize
            {
                return Err(TopologyError::NonManifoldVertex { vertex: v as u32 });
            }
        }
        Ok(topology)
    }

    pub fn face_count(&self) -> usize {
        self.face_start.len() - 1
    }

    pub fn edge_count(&self) -> usize {
        self.edge_half.len()
    }

    /// Face-vertices (corners of all faces): the face half-edges.
    pub fn corner_count(&self) -> usize {
        *self
            .face_start
            .last()
            .expect("face_start has faces + 1 entries") as usize
    }

    /// Corners of face `f`.
    pub fn face_size(&self, f: usize) -> usize {
        (self.face_start[f + 1] - self.face_start[f]) as usize
    }

    /// The vertices of face `f` in order.
    pub fn face_vertices(&self, f: usize) -> impl Iterator<Item = u32> + '_ {
        (self.face_start[f]..self.face_start[f + 1]).map(|h| self.half_edges[h as usize].origin)
    }

    pub fn he(&self, h: u32) -> &HalfEdge {
        &self.half_edges[h as usize]
    }

    /// The vertex half-edge `h` points to.
    pub fn dest(&self, h: u32) -> u32 {
        self.he(self.he(h).next).origin
    }

    /// Whether edge `e` has a face on one side only.
    pub fn is_boundary_edge(&self, e: usize) -> bool {
        let h = self.edge_half[e];
        self.he(self.he(h).twin).face == NONE
    }

    /// The two vertices of edge `e`.
    pub fn edge_vertices(&self, e: usize) -> [u32; 2] {
        let h = self.edge_half[e];
        [self.he(h).origin, self.dest(h)]
    }

    /// The faces and outgoing half-edges around `v` (see [`Ring`]); empty
    /// for an unused vertex.
    pub fn ring(&self, v: u32) -> Ring {
        let mut ring = Ring::default();
        let start = self.vertex_out[v as usize];
        if start == NONE {
            return ring;
        }
        let mut h = start;
        loop {
            ring.out.push(h);
            let he = self.he(h);
            if he.face == NONE {
                // The boundary half-edge leaving v: the last edge.
                break;
            }
            ring.faces.push(he.face);
            // Limit the walk in case of a broken structure.
            if ring.faces.len() > self.half_edges.len() {
                break;
            }
            h = self.he(he.prev).twin;
            if h == start {
                break;
            }
        }
        ring
    }

    /// Whether `v` is on the boundary (an unused vertex is not).
    pub fn is_boundary_vertex(&self, v: u32) -> bool {
        let h = self.vertex_out[v as usize];
        h != NONE && self.he(self.he(h).twin).face == NONE
    }
}
