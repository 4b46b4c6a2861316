//! The [`RiTarget`] that builds the scene: a router that hands every
//! request to the part that owns it — the frame (block structure and
//! options), the graphics state, the shaders, or a primitive kind — and
//! the parts themselves.

use super::frame::Frame;
use super::geometry::Primitive;
use super::options::Options;
use super::output::Output;
use super::shaders::{Cx, Dependencies, Shaders};
use super::solids::Solids;
use super::state::GraphicsState;
use super::{Overrides, RenderJob};
use crate::diag::{Diagnostic, Location, RiResult};
use crate::rib::{
    ArrayArg, BasisArg, BlobbyArgs, CurveType, Decl, LightHandle, NuDirection, Orientation,
    ParamList, PatchType, Quadric, RiTarget, ShadingInterpolation, SolidOp, SubdivArgs,
    TrimCurveArgs, Wrap,
};
use crate::shading::{ShaderEnv, Strict};
use glam::DMat4;

/// The [`RiTarget`] that builds the scene. Use [`super::build`] unless you
/// drive the parser yourself.
pub struct SceneBuilder {
    pub(super) frame: Frame,
    pub(super) state: GraphicsState,
    shaders: Shaders,
    solids: Solids,
    /// The archive files read (`ReadArchive`), for messages and the
    /// viewer's file watch.
    pub(super) archives: Vec<(std::path::PathBuf, super::RibSource)>,
    pub(super) out: Output,
    /// Procedural plugins loaded and the child procedurals they made
    /// (freed when the builder is dropped, after the build).
    plugins: super::dynamic_load::Plugins,
    /// `ObjectInstance` drawings shared by GPU instancing.
    instancing: super::instancing::Instancing,
}

impl SceneBuilder {
    /// A builder with shaders from `shaders`, and the viewer's strict mode
    /// if `strict` is given.
    pub fn new(overrides: Overrides, shaders: ShaderEnv, strict: Option<Strict>) -> SceneBuilder {
        SceneBuilder {
            frame: Frame::new(overrides, Options::for_base_dir(&shaders.base_dir)),
            state: GraphicsState::default(),
            shaders: Shaders::new(shaders, strict),
            solids: Solids::default(),
            archives: Vec::new(),
            out: Output::default(),
            plugins: Default::default(),
            instancing: Default::default(),
        }
    }

    /// The errors only visible at end of file: open blocks, no world.
    pub fn check_end(&self, eof: &Location) -> RiResult {
        self.solids.check_closed()?;
        self.frame.check_end(eof)
    }

    /// The files recorded so far ([`RenderJob::dependencies`] and the rest).
    pub(super) fn take_dependencies(&mut self) -> Dependencies {
        self.shaders.take_dependencies()
    }

    pub fn into_job(mut self) -> RenderJob {
        let mut files = self.take_dependencies();
        let (paths, archives): (Vec<std::path::PathBuf>, Vec<super::RibSource>) =
            std::mem::take(&mut self.archives).into_iter().unzip();
        files.read.extend(
            paths
                .iter()
                .filter(|p| !p.as_os_str().is_empty())
                .map(|p| crate::shading::normalize_path(p)),
        );
        files.read.sort();
        files.read.dedup();
        let mut options = self.frame.frozen.unwrap_or(self.frame.options);
        options.resolve_output_variables(&mut self.out);
        options.find_display_drivers(&mut self.out);
        let display = options.display.clone();
        RenderJob {
            scene: self.out.scene,
            display_name: display.as_ref().map(|d| d.name.clone()),
            display_type: display.as_ref().map_or("file".into(), |d| d.kind.clone()),
            display_mode: display.as_ref().map_or("rgba".into(), |d| d.mode.clone()),
            extra_displays: options.extra_displays.clone(),
            display,
            world_to_camera: self.frame.world_to_camera,
            world_blocks: self.frame.world_blocks.clone(),
            frame_number: self.frame.rendered_frame,
            exposure: options.exposure,
            imager: options.imager,
            quantize: options.quantize.clone(),
            options: options.user.clone(),
            warnings: self.out.warnings,
            archives,
            dependencies: files.read,
            candidates: files.candidates,
            texture_files: files.textures,
        }
    }

    /// The options, where `request` may change them now.
    fn options(&mut self, at: &Location, request: &str) -> Option<(&mut Options, &mut Output)> {
        self.frame
            .option_allowed(at, request, &mut self.out)
            .then_some((&mut self.frame.options, &mut self.out))
    }

    /// The shaders and the parts their requests use.
    fn shaders(&mut self) -> (&mut Shaders, Cx<'_>) {
        let cx = Cx {
            frame: &self.frame,
            state: &mut self.state,
            out: &mut self.out,
        };
        (&mut self.shaders, cx)
    }

    /// A primitive request at `at`; `None` inside a skipped world block.
    fn primitive<'a>(&'a mut self, at: &'a Location) -> Option<Primitive<'a>> {
        if self.frame.ignoring_world {
            return None;
        }
        // level of detail: primitives outside the DetailRange are not drawn,
        // those in a transition dissolve (their opacity scaled)
        let detail = super::detail::visibility(
            &self.state,
            &self.out.scene.camera,
            self.frame.options.relative_detail,
        );
        if detail <= 0.0 {
            return None;
        }
        let solid = self.solids.leaf_for_primitive(at, &mut self.out);
        Some(Primitive {
            detail,
            at,
            state: &self.state,
            frame: &self.frame,
            shaders: &mut self.shaders,
            out: &mut self.out,
            solid,
        })
    }
}

/// Each request goes to its owner; this table is the map of who owns what.
impl RiTarget for SceneBuilder {
    fn warn(&mut self, warning: Diagnostic) {
        self.out.warnings.push(warning);
    }
    fn version(&mut self, _at: &Location, _version: f64) -> RiResult {
        Ok(())
    }
    fn declare(&mut self, _at: &Location, _name: &str, _decl: &Decl) -> RiResult {
        // The parser keeps the declarations; nothing is scene state.
        Ok(())
    }

    // Options: the frame's, outside the world block only.
    fn display(
        &mut self,
        at: &Location,
        name: &str,
        kind: &str,
        mode: &str,
        params: &ParamList,
    ) -> RiResult {
        let Some((options, out)) = self.options(at, "Display") else {
            return Ok(());
        };
        options.display(at, name, kind, mode, params, out)
    }
    fn format(&mut self, at: &Location, xres: i32, yres: i32, pixel_aspect: f64) -> RiResult {
        let Some((options, _)) = self.options(at, "Format") else {
            return Ok(());
        };
        options.format(at, xres, yres, pixel_aspect)
    }
    fn frame_aspect_ratio(&mut self, at: &Location, aspect: f64) -> RiResult {
        let Some((options, _)) = self.options(at, "FrameAspectRatio") else {
            return Ok(());
        };
        options.frame_aspect_ratio(at, aspect)
    }
    fn screen_window(&mut self, at: &Location, w: [f64; 4]) -> RiResult {
        let Some((options, _)) = self.options(at, "ScreenWindow") else {
            return Ok(());
        };
        options.screen_window(at, w)
    }
    fn projection(&mut self, at: &Location, name: &str, params: &ParamList) -> RiResult {
        let Some((options, out)) = self.options(at, "Projection") else {
            return Ok(());
        };
        options.projection(at, name, params, out)?;
        // RISpec: the current transformation becomes the identity, so that
        // what follows defines the camera transformation.
        self.state.ctm = DMat4::IDENTITY;
        Ok(())
    }
    fn clipping(&mut self, at: &Location, near: f64, far: f64) -> RiResult {
        let Some((options, _)) = self.options(at, "Clipping") else {
            return Ok(());
        };
        options.clipping(at, near, far)
    }
    fn pixel_samples(&mut self, at: &Location, x: f64, y: f64) -> RiResult {
        let Some((options, _)) = self.options(at, "PixelSamples") else {
            return Ok(());
        };
        options.pixel_samples(at, x, y)
    }
    fn pixel_filter(&mut self, at: &Location, name: &str, x: f64, y: f64) -> RiResult {
        let Some((options, out)) = self.options(at, "PixelFilter") else {
            return Ok(());
        };
        options.pixel_filter(at, name, x, y, out)
    }
    fn imager(&mut self, at: &Location, name: &str, params: &ParamList) -> RiResult {
        let Some((options, out)) = self.options(at, "Imager") else {
            return Ok(());
        };
        if crate::output::imaging::Imager::is_standard(name) {
            return options.imager(at, name, params, out);
        }
        let (shaders, cx) = self.shaders();
        let program = shaders.imager(at, name, params, cx)?;
        self.frame.options.imager =
            program.map(|p| crate::output::imaging::Imager::Shader(std::sync::Arc::new(p)));
        Ok(())
    }
    fn exposure(&mut self, at: &Location, gain: f64, gamma: f64) -> RiResult {
        let Some((options, _)) = self.options(at, "Exposure") else {
            return Ok(());
        };
        options.exposure(at, gain, gamma)
    }
    fn quantize(
        &mut self,
        at: &Location,
        kind: &str,
        one: i32,
        min: i32,
        max: i32,
        dither: f64,
    ) -> RiResult {
        let Some((options, out)) = self.options(at, "Quantize") else {
            return Ok(());
        };
        options.quantize(at, kind, one, min, max, dither, out)
    }
    fn option(&mut self, at: &Location, name: &str, params: &ParamList) -> RiResult {
        let Some((options, out)) = self.options(at, "Option") else {
            return Ok(());
        };
        options.option(name, params, out)
    }

    // Block structure: the frame's.
    fn frame_begin(&mut self, at: &Location, frame: i32) -> RiResult {
        self.frame.frame_begin(at, &self.state, frame)
    }
    fn frame_end(&mut self, at: &Location) -> RiResult {
        self.frame.frame_end(at, &mut self.state)
    }
    fn world_begin(&mut self, at: &Location) -> RiResult {
        self.frame.world_begin(at, &mut self.state, &mut self.out)?;
        let depth = self.frame.world_blocks.last().is_some_and(|b| b.depth_pass);
        self.shaders.set_depth_pass(depth);
        Ok(())
    }
    fn world_end(&mut self, at: &Location) -> RiResult {
        if !self.frame.ignoring_world {
            self.solids.check_closed()?;
        }
        self.frame.world_end(at, &mut self.state)
    }
    fn attribute_begin(&mut self, at: &Location) -> RiResult {
        self.frame.attribute_begin(at, &self.state)
    }
    fn attribute_end(&mut self, at: &Location) -> RiResult {
        self.frame.attribute_end(at, &mut self.state)
    }
    fn transform_begin(&mut self, at: &Location) -> RiResult {
        self.frame.transform_begin(at, &self.state)
    }
    fn transform_end(&mut self, at: &Location) -> RiResult {
        self.frame.transform_end(at, &mut self.state)
    }

    // Constructive solid geometry: the solids' part (inside the world).
    fn solid_begin(&mut self, at: &Location, op: SolidOp) -> RiResult {
        if self.frame.ignoring_world {
            return Ok(());
        }
        if !self.frame.in_world() {
            return Err(Diagnostic::error(
                at,
                "`SolidBegin` outside WorldBegin/WorldEnd",
            ));
        }
        self.solids.begin(at, op, &mut self.out)?;
        self.frame.solid_begin(at, &self.state);
        Ok(())
    }
    fn solid_end(&mut self, at: &Location) -> RiResult {
        if self.frame.ignoring_world {
            return Ok(());
        }
        self.frame.solid_end(at, &mut self.state)?;
        self.solids.end(at, &mut self.out)
    }

    // Transforms and attributes: the graphics state's.
    fn identity(&mut self, _at: &Location) -> RiResult {
        self.state.identity()
    }
    fn translate(&mut self, _at: &Location, d: [f64; 3]) -> RiResult {
        self.state.concat(DMat4::from_translation(d.into()))
    }
    fn rotate(&mut self, at: &Location, degrees: f64, axis: [f64; 3]) -> RiResult {
        self.state.rotate(at, degrees, axis)
    }
    fn scale(&mut self, _at: &Location, s: [f64; 3]) -> RiResult {
        self.state.concat(DMat4::from_scale(s.into()))
    }
    fn concat_transform(&mut self, _at: &Location, m: &[f64; 16]) -> RiResult {
        self.state.concat(DMat4::from_cols_array(m))
    }
    fn transform(&mut self, _at: &Location, m: &[f64; 16]) -> RiResult {
        self.state.set_transform(m)
    }
    fn color(&mut self, _at: &Location, c: [f64; 3]) -> RiResult {
        self.state.color = c;
        Ok(())
    }
    fn opacity(&mut self, _at: &Location, o: [f64; 3]) -> RiResult {
        self.state.opacity = o;
        Ok(())
    }
    fn shading_rate(&mut self, at: &Location, rate: f64) -> RiResult {
        self.state.shading_rate(at, rate)
    }
    fn attribute(&mut self, _at: &Location, name: &str, params: &ParamList) -> RiResult {
        if name == "displacementbound" {
            let (shaders, cx) = self.shaders();
            shaders.displacement_bound_attribute(params, cx)?;
        }
        self.state.set_user_attribute(name, params);
        Ok(())
    }
    fn hider(&mut self, at: &Location, kind: &str, params: &ParamList) -> RiResult {
        let Some((options, out)) = self.options(at, "Hider") else {
            return Ok(());
        };
        options.hider(at, kind, params, out)
    }
    fn crop_window(&mut self, at: &Location, window: [f64; 4]) -> RiResult {
        let Some((options, _)) = self.options(at, "CropWindow") else {
            return Ok(());
        };
        options.crop_window(at, window)
    }
    fn shutter(&mut self, at: &Location, open: f64, close: f64) -> RiResult {
        let Some((options, _)) = self.options(at, "Shutter") else {
            return Ok(());
        };
        options.shutter(at, open, close)
    }
    fn depth_of_field(&mut self, at: &Location, lens: Option<[f64; 3]>) -> RiResult {
        let Some((options, out)) = self.options(at, "DepthOfField") else {
            return Ok(());
        };
        options.depth_of_field(at, lens, out);
        Ok(())
    }
    fn pixel_variance(&mut self, at: &Location, _variance: f64) -> RiResult {
        let Some((options, out)) = self.options(at, "PixelVariance") else {
            return Ok(());
        };
        options.pixel_variance(at, out);
        Ok(())
    }
    fn relative_detail(&mut self, at: &Location, scale: f64) -> RiResult {
        let Some((options, _)) = self.options(at, "RelativeDetail") else {
            return Ok(());
        };
        options.relative_detail(at, scale)
    }
    fn make_texture(&mut self, at: &Location, picture: &str, texture: &str) -> RiResult {
        super::make_texture::make_texture(&self.frame.options, at, picture, texture)
    }
    fn make_cube_face_environment(
        &mut self,
        at: &Location,
        faces: &[String; 6],
        texture: &str,
        fov: f64,
    ) -> RiResult {
        if !self.frame.makes_files() {
            return Ok(());
        }
        super::make_texture::make_cube_face_environment(
            &self.frame.options,
            at,
            faces,
            texture,
            fov,
            &mut self.out,
        )
    }
    fn make_shadow(&mut self, at: &Location, picture: &str, texture: &str) -> RiResult {
        if !self.frame.makes_files() {
            return Ok(());
        }
        super::make_texture::make_shadow(&self.frame.options, at, picture, texture, &mut self.out)
    }
    fn error_handler(&mut self, at: &Location, name: &str) -> RiResult {
        // an option the RISpec allows anywhere
        self.frame.options.error_handler(at, name, &mut self.out);
        Ok(())
    }
    fn geometric_representation(&mut self, at: &Location, kind: &str) -> RiResult {
        if kind != "primitive" {
            self.out.warn_once(
                format!("representation {kind}"),
                at,
                format!("`GeometricRepresentation {kind:?}` is not supported; primitives are drawn as surfaces (reported once)"),
            );
        }
        Ok(())
    }
    fn matte(&mut self, _at: &Location, on: bool) -> RiResult {
        self.state.matte = on;
        Ok(())
    }
    fn texture_coordinates(&mut self, at: &Location, st: [f64; 8]) -> RiResult {
        if !st.iter().all(|x| x.is_finite()) {
            return Err(Diagnostic::error(at, "`TextureCoordinates` must be finite"));
        }
        self.state.texture_coordinates = Some(st);
        Ok(())
    }
    fn coord_sys_transform(&mut self, at: &Location, name: &str) -> RiResult {
        let to_camera = match name {
            "camera" => Some(DMat4::IDENTITY),
            "world" => Some(self.frame.world_to_camera),
            _ => self.shaders.named_spaces.get(name).copied(),
        };
        match to_camera {
            Some(m) => {
                // the current transformation becomes the named system's
                self.state.ctm = self.frame.world_to_camera.inverse() * m;
            }
            None => self.out.warn(
                at,
                format!("`CoordSysTransform`: no coordinate system {name:?} (define it with CoordinateSystem); the transformation is unchanged"),
            ),
        }
        Ok(())
    }
    fn detail(&mut self, at: &Location, b: [f64; 6]) -> RiResult {
        if !b.iter().all(|x| x.is_finite()) || b[0] > b[1] || b[2] > b[3] || b[4] > b[5] {
            return Err(Diagnostic::error(
                at,
                "`Detail` needs a finite bound xmin <= xmax, ymin <= ymax, zmin <= zmax",
            ));
        }
        let m = self.frame.current_to_camera(&self.state);
        self.state.detail = Some(std::array::from_fn(|k| {
            let p = glam::DVec3::new(b[k & 1], b[2 + ((k >> 1) & 1)], b[4 + (k >> 2)]);
            m.project_point3(p).to_array()
        }));
        Ok(())
    }
    fn detail_range(&mut self, at: &Location, r: [f64; 4]) -> RiResult {
        if !(r[0] <= r[1] && r[1] <= r[2] && r[2] <= r[3]) || r.iter().any(|x| x.is_nan()) {
            return Err(Diagnostic::error(
                at,
                format!(
                    "`DetailRange` needs minvisible <= lowertransition <= uppertransition <= maxvisible, got {} {} {} {}",
                    r[0], r[1], r[2], r[3]
                ),
            ));
        }
        self.state.detail_range = r;
        Ok(())
    }
    fn geometric_approximation(&mut self, _at: &Location, kind: &str, value: f64) -> RiResult {
        self.state.geometric_approximation(kind, value)
    }
    fn sides(&mut self, _at: &Location, sides: i32) -> RiResult {
        self.state.sides = sides;
        Ok(())
    }
    fn orientation(&mut self, _at: &Location, o: Orientation) -> RiResult {
        let current = self.frame.current_to_camera(&self.state);
        self.state.orientation(o, &current);
        Ok(())
    }
    fn reverse_orientation(&mut self, _at: &Location) -> RiResult {
        self.state.reverse_orientation()
    }
    fn procedural(
        &mut self,
        at: &Location,
        name: &str,
        args: &ArrayArg<String>,
        bound: [f64; 6],
    ) -> RiResult<Option<(String, String)>> {
        let cx = super::procedurals::Cx {
            frame: &self.frame,
            state: &self.state,
            out: &mut self.out,
            archives: &mut self.archives,
            plugins: &mut self.plugins,
        };
        super::procedurals::expand(cx, at, name, args, bound)
    }
    fn object_instance(
        &mut self,
        at: &Location,
        definition: u64,
        instanceable: bool,
    ) -> RiResult<bool> {
        let cx = super::instancing::Context {
            frame: &self.frame,
            state: &self.state,
            out: &mut self.out,
            in_solid: self.solids.is_open(),
        };
        Ok(self.instancing.begin(cx, at, definition, instanceable))
    }
    fn object_instance_end(&mut self, _at: &Location, _definition: u64) -> RiResult {
        self.instancing.end(&mut self.out);
        Ok(())
    }
    fn read_archive(&mut self, at: &Location, name: &str) -> RiResult<(String, String)> {
        super::procedurals::read_archive(&self.frame, &mut self.archives, at, name)
    }
    fn trim_curve(&mut self, at: &Location, args: &TrimCurveArgs) -> RiResult {
        self.state.trim = super::trim::TrimSet::from_args(at, args)?.map(std::sync::Arc::new);
        Ok(())
    }
    fn shading_interpolation(&mut self, _at: &Location, kind: ShadingInterpolation) -> RiResult {
        self.state.shading_interpolation = kind;
        Ok(())
    }
    fn basis(
        &mut self,
        at: &Location,
        u: &BasisArg,
        ustep: i32,
        v: &BasisArg,
        vstep: i32,
    ) -> RiResult {
        self.state.basis(at, u, ustep, v, vstep)
    }

    // Shaders and lights: the shaders' part.
    fn surface(&mut self, at: &Location, name: &str, params: &ParamList) -> RiResult {
        let (shaders, cx) = self.shaders();
        shaders.surface(at, name, params, cx)
    }
    fn light_source(
        &mut self,
        at: &Location,
        name: &str,
        handle: &LightHandle,
        params: &ParamList,
    ) -> RiResult {
        let (shaders, cx) = self.shaders();
        shaders.light_source(at, name, handle, params, cx)
    }
    fn area_light_source(
        &mut self,
        at: &Location,
        name: &str,
        handle: &LightHandle,
        params: &ParamList,
    ) -> RiResult {
        let (shaders, cx) = self.shaders();
        shaders.area_light_source(at, name, handle, params, cx)
    }
    fn illuminate(&mut self, at: &Location, handle: &LightHandle, on: bool) -> RiResult {
        let (shaders, cx) = self.shaders();
        shaders.illuminate(at, handle, on, cx)
    }
    fn displacement(&mut self, at: &Location, name: &str, params: &ParamList) -> RiResult {
        let (shaders, cx) = self.shaders();
        shaders.displacement(at, name, params, cx)
    }
    fn atmosphere(&mut self, at: &Location, name: &str, params: &ParamList) -> RiResult {
        let (shaders, cx) = self.shaders();
        shaders.atmosphere(at, name, params, cx)
    }
    fn coordinate_system(&mut self, _at: &Location, name: &str) -> RiResult {
        let (shaders, cx) = self.shaders();
        shaders.coordinate_system(name, cx)
    }

    // Geometry: one file per primitive kind under `geometry/`.
    fn patch(&mut self, at: &Location, kind: PatchType, params: &ParamList) -> RiResult {
        self.primitive(at)
            .map_or(Ok(()), |mut p| p.patch(kind, params))
    }
    fn patch_mesh(
        &mut self,
        at: &Location,
        kind: PatchType,
        nu: i32,
        uwrap: Wrap,
        nv: i32,
        vwrap: Wrap,
        params: &ParamList,
    ) -> RiResult {
        self.primitive(at).map_or(Ok(()), |mut p| {
            p.mesh("PatchMesh", kind, nu, uwrap, nv, vwrap, params)
        })
    }
    fn subdivision_mesh(
        &mut self,
        at: &Location,
        mesh: &SubdivArgs,
        params: &ParamList,
    ) -> RiResult {
        self.primitive(at)
            .map_or(Ok(()), |mut p| p.subdivision_mesh(mesh, params))
    }
    fn nu_patch(
        &mut self,
        at: &Location,
        u: &NuDirection,
        v: &NuDirection,
        params: &ParamList,
    ) -> RiResult {
        self.primitive(at)
            .map_or(Ok(()), |mut p| p.nu_patch(u, v, params))
    }
    fn quadric(&mut self, at: &Location, q: &Quadric, params: &ParamList) -> RiResult {
        self.primitive(at)
            .map_or(Ok(()), |mut p| p.quadric(q, params))
    }
    fn curves(
        &mut self,
        at: &Location,
        kind: CurveType,
        nvertices: &ArrayArg<i32>,
        wrap: Wrap,
        params: &ParamList,
    ) -> RiResult {
        self.primitive(at)
            .map_or(Ok(()), |mut p| p.curves(kind, nvertices, wrap, params))
    }
    fn blobby(&mut self, at: &Location, blobby: &BlobbyArgs, params: &ParamList) -> RiResult {
        self.primitive(at)
            .map_or(Ok(()), |mut p| p.blobby(blobby, params))
    }
    fn geometry(
        &mut self,
        at: &Location,
        name: &str,
        name_at: &Location,
        params: &ParamList,
    ) -> RiResult {
        self.primitive(at)
            .map_or(Ok(()), |mut p| p.geometry(name, name_at, params))
    }
    fn points(&mut self, at: &Location, params: &ParamList) -> RiResult {
        self.primitive(at).map_or(Ok(()), |mut p| p.points(params))
    }
    fn polygon(&mut self, at: &Location, params: &ParamList) -> RiResult {
        self.primitive(at).map_or(Ok(()), |mut p| p.polygon(params))
    }
    fn general_polygon(
        &mut self,
        at: &Location,
        nvertices: &ArrayArg<i32>,
        params: &ParamList,
    ) -> RiResult {
        self.primitive(at)
            .map_or(Ok(()), |mut p| p.general_polygon(nvertices, params))
    }
    fn points_polygons(
        &mut self,
        at: &Location,
        nvertices: &ArrayArg<i32>,
        vertices: &ArrayArg<i32>,
        params: &ParamList,
    ) -> RiResult {
        self.primitive(at).map_or(Ok(()), |mut p| {
            p.points_polygons(nvertices, vertices, params)
        })
    }
    fn points_general_polygons(
        &mut self,
        at: &Location,
        nloops: &ArrayArg<i32>,
        nvertices: &ArrayArg<i32>,
        vertices: &ArrayArg<i32>,
        params: &ParamList,
    ) -> RiResult {
        self.primitive(at).map_or(Ok(()), |mut p| {
            p.points_general_polygons(nloops, nvertices, vertices, params)
        })
    }
}
