//! Catmull-Clark subdivision meshes as the pipeline sees them: the control
//! mesh of a RIB `SubdivisionMesh "catmull-clark"` with its tags and
//! primitive variables, positions already in camera space.
//!
//! The host has validated the topology (indices in range, no degenerate
//! faces, manifold edges, consistent orientation) and the primitive
//! variable sizes, so [`crate::cpu::subdiv::Mesh::from_scene`] cannot fail on a
//! mesh the host built. The f64 reference that refines and evaluates these
//! meshes is [`crate::cpu::subdiv`].

/// One `SubdivisionMesh "catmull-clark"`.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct SubdivisionMesh {
    /// Vertices per face (`nvertices`), each at least 3.
    pub face_vertex_counts: Vec<u32>,
    /// The faces' vertex indices, face after face (`vertices`), into
    /// [`SubdivisionMesh::positions`]. A face's corners are in this order;
    /// corner `c` of face `f` is `vertex_indices[face_start(f) + c]`, its
    /// "face-vertex" (facevarying) index is `face_start(f) + c`.
    pub vertex_indices: Vec<u32>,
    /// `P`, one per vertex, in camera space.
    pub positions: Vec<[f32; 3]>,
    pub tags: SubdivTags,
    /// Texture coordinates from `st`, or `s` and `t`, if the RIB gives them.
    pub st: Option<PrimVar2>,
    /// `Cs` given on the primitive (else the attributes' colour applies).
    pub color: Option<PrimColor>,
    /// Index into [`crate::Scene::attributes`].
    pub attributes: u32,
}

impl SubdivisionMesh {
    /// Number of faces.
    pub fn face_count(&self) -> usize {
        self.face_vertex_counts.len()
    }

    /// Number of face-vertices (corners of all faces): the count of a
    /// facevarying variable.
    pub fn face_vertex_count(&self) -> usize {
        self.vertex_indices.len()
    }
}

/// The `SubdivisionMesh` tags the renderer understands.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct SubdivTags {
    /// `"hole"`: faces that are refined (their vertices shape their
    /// neighbours) but not rendered.
    pub holes: Vec<u32>,
    /// `"crease"`: chains of vertices whose consecutive edges get a
    /// sharpness.
    pub creases: Vec<Crease>,
    /// `"corner"`: vertices with a sharpness.
    pub corners: Vec<Corner>,
    pub interpolate_boundary: InterpolateBoundary,
    /// `"facevaryinginterpolateboundary"`, the RIB integer as given (see
    /// [`crate::cpu::subdiv`] for how facevarying data is refined).
    pub facevarying_interpolate_boundary: i32,
    /// `"creasemethod"`.
    pub crease_method: CreaseMethod,
}

/// An edge chain `vertices[0] – vertices[1] – …` with one sharpness for all
/// of its edges. Any sharpness `>= 10` (RenderMan writes 10, 16 or `inf`) is
/// infinitely sharp; fractional values blend the smooth and sharp rules.
#[derive(Clone, Debug, PartialEq)]
pub struct Crease {
    pub vertices: Vec<u32>,
    pub sharpness: f32,
}

/// A vertex sharpness (`"corner"` tag).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Corner {
    pub vertex: u32,
    pub sharpness: f32,
}

/// `"interpolateboundary"`, with RenderMan's numbering (OpenSubdiv numbers
/// the two sharp modes the other way round).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum InterpolateBoundary {
    /// No tag or `0`: faces touching the boundary have no limit surface and
    /// are not drawn (their vertices still shape the interior).
    #[default]
    None,
    /// `1`: boundary edges are infinitely sharp and boundary vertices with a
    /// single face are corners.
    EdgesAndCorners,
    /// `2`: boundary edges are infinitely sharp; corners stay smooth (a
    /// single-face boundary vertex uses the crease rule).
    EdgesOnly,
}

/// How semi-sharp creases lose sharpness from one level to the next.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum CreaseMethod {
    /// Sharpness decreases by 1 per level.
    #[default]
    Normal,
    /// Chaikin: an edge's child sharpness is `3/4` its own plus `1/4` the
    /// average of the other semi-sharp edges at the vertex, minus 1.
    Chaikin,
}

/// Storage class of a subdivision mesh primitive variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interpolation {
    /// One value for the mesh.
    Constant,
    /// One value per face.
    Uniform,
    /// One value per vertex, interpolated linearly (bilinearly refined).
    Varying,
    /// One value per vertex, refined with the surface's own rules.
    Vertex,
    /// One value per face-vertex (corner of a face), refined per face so
    /// that seams may separate faces sharing a vertex.
    FaceVarying,
}

impl Interpolation {
    /// Values a mesh with `vertices` vertices, `faces` faces and
    /// `face_vertices` corners needs.
    pub fn count(self, vertices: usize, faces: usize, face_vertices: usize) -> usize {
        match self {
            Interpolation::Constant => 1,
            Interpolation::Uniform => faces,
            Interpolation::Varying | Interpolation::Vertex => vertices,
            Interpolation::FaceVarying => face_vertices,
        }
    }
}

/// A two-component primitive variable (texture coordinates).
#[derive(Clone, Debug, PartialEq)]
pub struct PrimVar2 {
    /// Vertex, Varying or FaceVarying for `st`.
    pub interpolation: Interpolation,
    pub values: Vec<[f32; 2]>,
}

/// A colour primitive variable (`Cs`).
#[derive(Clone, Debug, PartialEq)]
pub struct PrimColor {
    pub interpolation: Interpolation,
    pub values: Vec<[f32; 3]>,
}
