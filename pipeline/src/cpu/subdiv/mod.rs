//! Catmull-Clark subdivision surfaces in f64: the reference the GPU patch
//! kinds are held against.
//!
//! - [`topology`]: the half-edge mesh (with boundary half-edges) and its
//!   validation errors.
//! - [`mesh`]: one level of a mesh (positions, sharpness, hole and
//!   no-limit face flags, primitive variables, face domains), built from a
//!   [`crate::SubdivisionMesh`].
//! - [`refine`]: one Catmull-Clark step with creases, corners, Chaikin and
//!   facevarying data.
//! - [`limit`]: limit positions and tangents of vertices.
//! - [`eval`]: exact evaluation at any (face, u, v).
//! - [`tessellate`]: dense limit-surface triangles (for silhouettes).
//!
//! # The (u, v) parameterization
//!
//! The surface is parameterized over the faces of the **once-refined**
//! mesh, which are all quads. Control face `f` with corners `0 .. n-1`
//! (its vertex indices in RIB order) has `n` level-1 faces; the one at
//! corner `k` has index `h = face_start(f) + k` (the face-vertex index of
//! that corner in the RIB `vertices` array) and corners
//!
//! ```text
//!   (0, 0): the vertex point of corner k
//!   (1, 0): the edge point of the edge corner k → corner k + 1
//!   (1, 1): the face point of f
//!   (0, 1): the edge point of the edge corner k - 1 → corner k
//! ```
//!
//! so `u` runs from the corner towards the next corner's edge and `v`
//! towards the previous corner's edge, and `∂P/∂u × ∂P/∂v` points to the
//! side from which the control face's corners run counter-clockwise. For a
//! control quad with its own (s, t) (corner 0 at (0, 0), corner 1 at
//! (1, 0), corner 3 at (0, 1)), level-1 face `k` covers the quadrant at
//! corner `k` with
//!
//! ```text
//!   k = 0: (s, t) = (u/2,         v/2)
//!   k = 1: (s, t) = (1 - v/2,     u/2)
//!   k = 2: (s, t) = (1 - u/2,     1 - v/2)
//!   k = 3: (s, t) = (v/2,         1 - u/2)
//! ```
//!
//! (see [`mesh::child_at`] for the inverse). Every later step splits a quad
//! the same way: child `k` has its corner 0 at the parent's corner `k`, its
//! `u` towards the parent's corner `k + 1` and its `v` towards corner
//! `k - 1` ([`mesh::CHILD_FRAMES`]); [`mesh::Domain`] keeps each refined
//! face's place in its level-1 face.

pub mod eval;
pub mod limit;
pub mod mesh;
pub mod refine;
pub mod tessellate;
pub mod topology;

pub use eval::Surface;
pub use limit::{limit_positions, vertex_limit, LimitPoint};
pub use mesh::{Mesh, MeshError, Options, Primvar};
pub use refine::{refine, refine_levels, refine_stencils};
pub use tessellate::{tessellate, Tessellation};
pub use topology::{Topology, TopologyError};

#[cfg(test)]
mod tests;
