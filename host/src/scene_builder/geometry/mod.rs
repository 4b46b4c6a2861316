//! The geometric primitives, one file per kind: each converts its request
//! into the scene's camera-space primitives through a [`Primitive`], which
//! holds what every kind needs (the graphics state, the camera, the
//! attribute entries and their default surface, the checks shared by all
//! primitive variables).

mod blobby;
mod curves;
mod nupatch;
mod patches;
mod points;
mod polygons;
mod primvars;
mod quadrics;
mod subdiv;
mod teapot;
mod teapot_data;

use super::frame::Frame;
use super::matrix_f32;
use super::output::Output;
use super::shaders::{displacement_bound, Shaders};
use super::state::GraphicsState;
use crate::diag::{Diagnostic, Location, RiResult};
use crate::rib::{Class, DeclSource, ParamList, ShadingInterpolation};
use glam::DMat4;
use reyes_pipeline::{Attributes, SolidLeaf};

/// One primitive request and the parts it reads and writes.
pub(super) struct Primitive<'a> {
    pub at: &'a Location,
    pub state: &'a GraphicsState,
    pub frame: &'a Frame,
    pub shaders: &'a mut Shaders,
    pub out: &'a mut Output,
    /// The solid and leaf the primitive belongs to (`SolidBegin`), if any.
    pub solid: Option<(u32, u32)>,
    /// Its level-of-detail visibility (`DetailRange`): 1, or less in a
    /// transition (its opacity is scaled by it).
    pub detail: f64,
}

impl Primitive<'_> {
    /// Primitives belong inside the world block; `what` names the request.
    fn require_world(&self, what: &str) -> RiResult {
        if self.frame.in_world() {
            Ok(())
        } else {
            Err(Diagnostic::error(
                self.at,
                format!("{what} outside WorldBegin/WorldEnd"),
            ))
        }
    }

    /// Object to camera space; errors where the transform is projective.
    fn object_to_camera(&self, what: &str) -> RiResult<DMat4> {
        self.frame.object_to_camera(self.state, self.at, what)
    }

    /// The (deduplicated) attributes entry for the current state and a
    /// primitive whose object space is `object_to_camera` (making the
    /// `defaultsurface` instance could warn at the primitive).
    fn attributes(
        &mut self,
        color: [f64; 3],
        opacity: [f64; 3],
        object_to_camera: &DMat4,
    ) -> RiResult<u32> {
        self.attributes_trimmed(color, opacity, object_to_camera, None)
    }

    /// [`Self::attributes`] for a primitive cut by trim loops `trim` (the
    /// scene's trim set and whether the inside is kept).
    fn attributes_trimmed(
        &mut self,
        color: [f64; 3],
        opacity: [f64; 3],
        object_to_camera: &DMat4,
        trim: Option<(u32, bool)>,
    ) -> RiResult<u32> {
        let state = self.state;
        let most = reyes_pipeline::gpu::upload::MAX_LIGHTS_PER_PRIMITIVE;
        if state.lights.len() > most {
            return Err(Diagnostic::error(
                self.at,
                format!(
                    "{} lights are on for this primitive; at most {most} per primitive are supported (switch some off with Illuminate)",
                    state.lights.len()
                ),
            ));
        }
        let surface_shader = match state.surface_shader {
            Some(i) => Some(i),
            None => self
                .shaders
                .default_surface(self.at, self.frame, state, self.out)?,
        };
        let a = Attributes {
            surface: state.surface,
            color: color.map(|x| x as f32),
            opacity: opacity.map(|x| (x * self.detail) as f32),
            shading_rate: state.shading_rate as f32,
            lights: state.lights.clone(),
            surface_shader,
            displacement: state.displacement.map(|(i, _)| i),
            atmosphere: state.atmosphere,
            displacement_bound: displacement_bound(
                state,
                &self.frame.world_to_camera,
                &self.shaders.named_spaces,
                object_to_camera,
            ),
            object_to_camera: matrix_f32(object_to_camera),
            constant_shading: state.shading_interpolation == ShadingInterpolation::Constant,
            solid: self.solid.map(|(solid, leaf)| SolidLeaf {
                solid,
                leaf,
                inward: state.normals_inward(object_to_camera),
            }),
            trim,
            matte: state.matte,
            // per primitive: nothing to build unless a shader asks
            lookups: if self
                .out
                .scene
                .shaders
                .shaders
                .iter()
                .all(|c| c.attributes.is_empty())
            {
                Vec::new()
            } else {
                let asked = super::attribute_lookups::requested(&self.out.scene.shaders);
                super::attribute_lookups::lookups(&asked, state)
            },
        };
        Ok(self.out.attributes_index(a))
    }

    /// Every declared variable of a primitive must have `expected(class)`
    /// elements (undeclared ones warn and are ignored); declared ones that
    /// `supported` does not name warn once as not supported yet.
    fn check_primvar_counts(
        &mut self,
        what: &str,
        params: &ParamList,
        expected: impl Fn(Class) -> (usize, &'static str),
        supported: impl Fn(&str) -> bool,
    ) -> RiResult {
        for p in &params.params {
            if p.source == DeclSource::Inferred {
                self.out.warn_once(
                    format!("primvar {}", p.name),
                    &p.loc,
                    format!(
                        "undeclared primitive variable {:?} ignored (use Declare; reported once)",
                        p.name
                    ),
                );
                continue;
            }
            let (n, why) = expected(p.decl.class);
            if p.elements() != n {
                return Err(Diagnostic::error(
                    &p.loc,
                    format!(
                        "{what} needs {n} {:?} value{} ({}: {why}), got {}",
                        p.name,
                        if n == 1 { "" } else { "s" },
                        p.decl,
                        p.elements()
                    ),
                ));
            }
            if !supported(&p.name) {
                self.out.warn_once(
                    format!("primvar {}", p.name),
                    &p.loc,
                    format!(
                        "primitive variable {:?} is not supported yet; ignored (reported once)",
                        p.name
                    ),
                );
            }
        }
        Ok(())
    }
}
