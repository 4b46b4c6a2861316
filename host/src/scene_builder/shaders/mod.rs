//! The shaders' part of the graphics state: `Surface`, `Displacement`,
//! `LightSource`, `AreaLightSource`, `Illuminate`, `CoordinateSystem` and
//! `Attribute "displacementbound"`.
//!
//! Every request sets the built-in value (`builtin.rs`, the pipeline's "no
//! shader" baseline); with shaders on it also makes an RSL instance
//! (`rsl.rs`). Any other shader is `defaultsurface`, or a light
//! approximated from its `from`/`to`/`intensity`/`lightcolor`.

mod builtin;
mod displace;
mod rsl;

pub(super) use displace::displacement_bound;
pub(super) use rsl::Dependencies;

use super::frame::Frame;
use super::output::Output;
use super::state::GraphicsState;
use crate::diag::{Location, RiResult};
use crate::rib::{LightHandle, ParamList};
use crate::shading::{ShaderEnv, Strict};
use glam::DMat4;
use reyes_pipeline::{string_hash, ShaderKind, Surface};
use rsl::{Lookup, Shading, Wanted};
use std::collections::HashMap;

/// The other parts a shader request reads or writes.
pub(super) struct Cx<'a> {
    pub frame: &'a Frame,
    pub state: &'a mut GraphicsState,
    pub out: &'a mut Output,
}

/// The shaders' state of one build.
pub(super) struct Shaders {
    /// RSL shading; `None` when shaders are off.
    rsl: Option<Shading>,
    /// Light handles → index into `scene.lights`; `None` for lights whose
    /// shader we do not know (so that `Illuminate` on them stays quiet).
    light_handles: HashMap<LightHandle, Option<u32>>,
    /// `CoordinateSystem` names → their space to camera (also, as f32,
    /// `scene.spaces.named`).
    pub named_spaces: HashMap<String, DMat4>,
}

impl Shaders {
    pub fn new(env: ShaderEnv, strict: Option<Strict>) -> Shaders {
        let mut rsl = env.enabled.then(|| Shading::new(env));
        if let (Some(rsl), Some(strict)) = (rsl.as_mut(), strict) {
            rsl.set_strict(strict);
        }
        Shaders {
            rsl,
            light_handles: HashMap::new(),
            named_spaces: HashMap::new(),
        }
    }

    /// Whether RSL shading is on (primitives without a `Surface` get
    /// `defaultsurface`).
    pub fn rsl_enabled(&self) -> bool {
        self.rsl.is_some()
    }

    /// Whether the world block being built is a depth pass.
    pub fn set_depth_pass(&mut self, on: bool) {
        if let Some(rsl) = &mut self.rsl {
            rsl.depth_pass = on;
        }
    }

    /// Records a file the scene read outside shading (a blobby's depth
    /// map), so that the viewer reloads when it changes.
    pub fn record_dependency(&mut self, path: &std::path::Path) {
        if let Some(rsl) = &mut self.rsl {
            rsl.record(path);
        }
    }

    /// The files recorded so far ([`Dependencies`]).
    pub fn take_dependencies(&mut self) -> Dependencies {
        self.rsl
            .as_mut()
            .map_or_else(Dependencies::default, Shading::take_dependencies)
    }

    fn lookup<'a>(&'a self, frame: &'a Frame, state: &GraphicsState) -> Lookup<'a> {
        Lookup {
            shader_path: &frame.options.shader_path,
            texture_path: &frame.options.texture_path,
            current: frame.current_to_camera(state),
            world_to_camera: frame.world_to_camera,
            named: &self.named_spaces,
        }
    }

    /// An RSL instance of `wanted` for the current state; `Ok(None)`:
    /// shaders are off, or it could not be had (warned).
    fn instance(
        &mut self,
        at: &Location,
        wanted: &Wanted,
        frame: &Frame,
        state: &GraphicsState,
        out: &mut Output,
    ) -> RiResult<Option<rsl::Made>> {
        let Some(mut rsl) = self.rsl.take() else {
            return Ok(None);
        };
        let made = rsl.instance(at, &self.lookup(frame, state), wanted, out);
        self.rsl = Some(rsl);
        made
    }

    /// The standard library's `defaultsurface` instance, whatever the
    /// searchpath: what primitives without a `Surface` (or with one that
    /// failed) get. `None` when shaders are off or it failed.
    pub fn default_surface(
        &mut self,
        at: &Location,
        frame: &Frame,
        state: &GraphicsState,
        out: &mut Output,
    ) -> RiResult<Option<u32>> {
        let Some(mut rsl) = self.rsl.take() else {
            return Ok(None);
        };
        let made = rsl.default_surface(at, &self.lookup(frame, state), out);
        self.rsl = Some(rsl);
        made
    }

    pub fn surface(&mut self, at: &Location, name: &str, params: &ParamList, cx: Cx) -> RiResult {
        cx.state.surface = match builtin::surface(name, params, cx.out)? {
            Some(s) => s,
            None => {
                if self.rsl.is_none() {
                    cx.out.warn_once(
                        format!("surface {name}"),
                        at,
                        format!(
                            "unknown surface shader {name:?}: using \"defaultsurface\" (built-ins: plastic, matte, constant, defaultsurface; reported once)"
                        ),
                    );
                }
                Surface::DefaultSurface
            }
        };
        if self.rsl.is_none() || cx.frame.ignoring_world {
            return Ok(());
        }
        let wanted = Wanted {
            request: "Surface",
            name,
            params,
            kind: ShaderKind::Surface,
            fallback: "using \"defaultsurface\"",
        };
        cx.state.surface_shader = match self.instance(at, &wanted, cx.frame, cx.state, cx.out)? {
            Some(made) => Some(made.index),
            None => self.default_surface(at, cx.frame, cx.state, cx.out)?,
        };
        Ok(())
    }

    pub fn light_source(
        &mut self,
        at: &Location,
        name: &str,
        handle: &LightHandle,
        params: &ParamList,
        cx: Cx,
    ) -> RiResult {
        if cx.frame.ignoring_world {
            return Ok(());
        }
        let known = builtin::known_light(name);
        if known.is_none() && self.rsl.is_none() {
            cx.out.warn_once(
                format!("light {name}"),
                at,
                format!(
                    "unknown light shader {name:?} ignored (built-ins: ambientlight, distantlight, pointlight, spotlight; reported once)"
                ),
            );
            self.light_handles.insert(handle.clone(), None);
            return Ok(());
        }
        let space = || cx.frame.object_to_camera(cx.state, at, "a light source");
        // Built-in values first: their errors read as before.
        let builtin = match known {
            Some(k) => Some(builtin::light(at, name, params, k, space, cx.out)?),
            None => None,
        };
        let wanted = Wanted {
            request: "LightSource",
            name,
            params,
            kind: ShaderKind::Light,
            fallback: "the light is skipped",
        };
        let made = self.instance(at, &wanted, cx.frame, cx.state, cx.out)?;
        // A built-in light whose RSL shader failed (warned) stays, with no
        // shader: the baseline still sees it.
        let (light, from, to) = match (builtin, &made) {
            (Some(b), _) => b,
            (None, Some(m)) => builtin::approximate_light(at, m, &space()?)?,
            (None, None) => {
                self.light_handles.insert(handle.clone(), None);
                return Ok(());
            }
        };
        let camera_fixed = !cx.frame.in_world();
        if let Some(world) = &mut cx.out.world {
            world.push_light(&cx.state.ctm, from, to, camera_fixed);
        }
        let scene = &mut cx.out.scene;
        let index = scene.lights.len() as u32;
        scene.lights.push(light);
        scene.light_shaders.push(made.map(|m| m.index));
        self.light_handles.insert(handle.clone(), Some(index));
        cx.state.set_light(index, true);
        Ok(())
    }

    /// `AreaLightSource`: not supported as an area light; the shader runs
    /// as a `LightSource` at its shader-space position (point-sampled), and
    /// the geometry that follows renders as ordinary geometry.
    pub fn area_light_source(
        &mut self,
        at: &Location,
        name: &str,
        handle: &LightHandle,
        params: &ParamList,
        cx: Cx,
    ) -> RiResult {
        cx.out.warn_once(
            "AreaLightSource".into(),
            at,
            "area lights are not supported: `AreaLightSource` is treated as a `LightSource` (point-sampled at its position); its geometry renders as ordinary geometry (reported once)".into(),
        );
        self.light_source(at, name, handle, params, cx)
    }

    pub fn illuminate(
        &mut self,
        at: &Location,
        handle: &LightHandle,
        on: bool,
        cx: Cx,
    ) -> RiResult {
        if cx.frame.ignoring_world {
            return Ok(());
        }
        match self.light_handles.get(handle) {
            Some(Some(index)) => cx.state.set_light(*index, on),
            Some(None) => {}
            None => cx.out.warn(
                at,
                format!("`Illuminate`: no light source has the handle {handle}; ignored"),
            ),
        }
        Ok(())
    }

    /// The instance of an optional shader request (`Displacement`,
    /// `Atmosphere`): `None` leaves the state as it is (a world block not
    /// built, or RSL shaders off: said once), `Some(None)` none (`""`,
    /// `"null"`, or a shader that did not load: said), else the instance.
    fn optional_instance(
        &mut self,
        at: &Location,
        wanted: &Wanted,
        cx: &mut Cx,
    ) -> RiResult<Option<Option<u32>>> {
        if cx.frame.ignoring_world {
            return Ok(None);
        }
        if wanted.name.is_empty() || wanted.name == "null" {
            return Ok(Some(None));
        }
        if self.rsl.is_none() {
            cx.out.warn_once(
                format!("{} off", wanted.request),
                at,
                format!(
                    "`{}` is ignored: RSL shaders are off (reported once)",
                    wanted.request
                ),
            );
            return Ok(None);
        }
        let made = self.instance(at, wanted, cx.frame, cx.state, cx.out)?;
        Ok(Some(made.map(|m| m.index)))
    }

    /// `Atmosphere`: the RSL volume shader run on the colour and opacity of
    /// the surfaces drawn after it (`""` or `"null"`: none).
    pub fn atmosphere(
        &mut self,
        at: &Location,
        name: &str,
        params: &ParamList,
        mut cx: Cx,
    ) -> RiResult {
        let wanted = Wanted {
            request: "Atmosphere",
            name,
            params,
            kind: ShaderKind::Volume,
            fallback: "no atmosphere",
        };
        if let Some(index) = self.optional_instance(at, &wanted, &mut cx)? {
            cx.state.atmosphere = index;
        }
        Ok(())
    }

    pub fn displacement(
        &mut self,
        at: &Location,
        name: &str,
        params: &ParamList,
        mut cx: Cx,
    ) -> RiResult {
        let wanted = Wanted {
            request: "Displacement",
            name,
            params,
            kind: ShaderKind::Displacement,
            fallback: "no displacement",
        };
        if let Some(index) = self.optional_instance(at, &wanted, &mut cx)? {
            let shader_space = cx.frame.current_to_camera(cx.state);
            cx.state.displacement = index.map(|i| (i, shader_space));
        }
        Ok(())
    }

    /// `Attribute "displacementbound"`.
    /// `Imager` with an RSL imager shader (not a standard one): its
    /// program, or `None` (shaders off, or it could not be had: warned).
    pub fn imager(
        &mut self,
        at: &Location,
        name: &str,
        params: &ParamList,
        cx: Cx,
    ) -> RiResult<Option<reyes_pipeline::ImagerProgram>> {
        let Some(mut rsl) = self.rsl.take() else {
            cx.out.warn(
                at,
                format!("imager shader {name:?} is not run: RSL shaders are off"),
            );
            return Ok(None);
        };
        let wanted = Wanted {
            request: "Imager",
            name,
            params,
            kind: ShaderKind::Imager,
            fallback: "the pixels are left as rendered",
        };
        let made = rsl.imager(at, &self.lookup(cx.frame, cx.state), &wanted, cx.out);
        self.rsl = Some(rsl);
        made
    }

    pub fn displacement_bound_attribute(&mut self, params: &ParamList, cx: Cx) -> RiResult {
        displace::displacement_bound_attribute(params, cx.state, &self.named_spaces, cx.out)
    }

    /// `CoordinateSystem`: names the current transform for shaders
    /// (`transform("name", P)`, `point "name" (...)`) and displacement
    /// bounds; a later definition of a name replaces the earlier one
    /// (RISpec: coordinate systems are global).
    pub fn coordinate_system(&mut self, name: &str, cx: Cx) -> RiResult {
        if cx.frame.ignoring_world {
            return Ok(());
        }
        let m = cx.frame.current_to_camera(cx.state);
        self.named_spaces.insert(name.to_string(), m);
        let hash = string_hash(name);
        let named = &mut cx.out.scene.spaces.named;
        named.retain(|(h, _)| *h != hash);
        named.push((hash, super::matrix_f32(&m)));
        Ok(())
    }
}
