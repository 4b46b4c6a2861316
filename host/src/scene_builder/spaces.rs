//! `CoordinateSystem`: named spaces for shaders (`transform("name", P)`,
//! `point "name" (...)`) and for displacement bounds.

use super::rsl::matrix_f32;
use super::SceneBuilder;
use crate::diag::{Location, RiResult};
use reyes_pipeline::string_hash;

impl SceneBuilder {
    /// Names the current transform; a later definition of a name replaces
    /// the earlier one (RISpec: coordinate systems are global).
    pub(super) fn coordinate_system_request(&mut self, _at: &Location, name: &str) -> RiResult {
        if self.ignoring_world {
            return Ok(());
        }
        let m = self.current_to_camera();
        self.named_spaces.insert(name.to_string(), m);
        let hash = string_hash(name);
        let named = &mut self.scene.spaces.named;
        named.retain(|(h, _)| *h != hash);
        named.push((hash, matrix_f32(&m)));
        Ok(())
    }
}
