//! The wgpu side: device setup, buffers, the megakernel and multipass drivers.

pub mod batches;
pub mod buckets;
pub mod context;
pub mod exec_choice;
pub mod frame;
pub mod instance_pack;
// The GPU struct mirrors are data, not GPU code: `crate::layout`, so that
// `subdiv_gpu` and the CPU side use them without reaching into `gpu`.
pub use crate::layout;
pub mod imager;
pub mod link;
mod link_messages;
pub mod pipelines;
pub mod shaders;
pub mod staged;
pub mod texture_pack;
pub mod texture_pages;
pub mod trim_pack;
pub mod upload;
pub mod upload_shading;
pub mod validate;

use crate::scene::{Camera, Scene};
use crate::{
    Exec, Image, Progress, ProgressSink, RenderSettings, RenderStats, Shading, SubdivKinds,
};
use context::GpuContext;
use frame::{FrameBuffers, FrameRun, SceneBuffers};
use layout::{stat, Control, FAIL_SOLID_OVERFLOW};
use pipelines::Pipelines;
use shaders::Variant;
use std::fmt;

/// One rendered frame.
#[derive(Clone, Debug)]
pub struct Frame {
    pub image: Image,
    pub stats: RenderStats,
    /// Grid points recorded when `RenderSettings::capture_grid_points` > 0.
    pub grid_points: Vec<GridPoint>,
    /// Per pixel (rows top to bottom) the nearest sample's camera-space z,
    /// `f32::INFINITY` where no surface was hit; with
    /// `RenderSettings::read_back_depth`.
    pub depth: Option<Vec<f32>>,
    /// `RenderSettings::output_variables`, each an image (premultiplied
    /// by coverage, alpha the coverage), in the order asked for.
    pub variables: Vec<(crate::OutputVariable, Image)>,
}

/// A diced grid point, as the dice stage computed it (for accuracy tests).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridPoint {
    /// Index into `Scene::patches` (for subdivision surfaces and quadrics,
    /// the patch record on the GPU: quadric `i` is record `i` after all
    /// Bezier and subdivision records).
    pub patch: u32,
    /// Subdivision surfaces: (index into `Scene::subdivision_meshes`, face
    /// of the once-refined mesh), `u` and `v` on that face
    /// (`cpu::subdiv::Surface::eval`'s parameters).
    pub subdiv_face: Option<[u32; 2]>,
    /// The point's parameters on that patch.
    pub u: f32,
    pub v: f32,
    /// Camera-space position and (unnormalized) normal.
    pub position: [f32; 3],
    pub normal: [f32; 3],
}

#[derive(Debug)]
pub enum RenderError {
    /// No usable GPU adapter; the message says how to get one.
    NoAdapter(String),
    /// The device refused a request (out of memory, lost device, ...).
    Device(String),
    /// The scene cannot be rendered as given.
    Scene(String),
}

impl fmt::Display for RenderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RenderError::NoAdapter(m) | RenderError::Device(m) | RenderError::Scene(m) => {
                f.write_str(m)
            }
        }
    }
}

impl std::error::Error for RenderError {}

/// A scene uploaded to the GPU, ready to render many frames.
pub struct PreparedScene {
    buffers: SceneBuffers,
    camera: Camera,
    subdivision_patches: [u64; 2],
    subdiv_configs: u64,
    subdiv_faces: Vec<[u32; 2]>,
    named_spaces: (u32, u32),
    /// The patch kinds the scene has (the pipelines leave out the others).
    kinds: shaders::SceneKinds,
    /// The RSL chunk per build mode, with its pipeline cache key; `None`
    /// when the scene has no RSL shaders.
    link_chunk: Option<(u64, String)>,
    inline_chunk: Option<(u64, String)>,
    /// What the preparation changed to fit the device (textures made
    /// smaller), for the frame's warnings.
    notes: Vec<String>,
    /// Per shader instance, its shader's name and loop locations (the
    /// warning when a loop is cut at the loop budget).
    loop_sites: Vec<(String, Vec<String>)>,
    /// The bytes the scene's texels may take (`Scene::texture_memory`
    /// within a binding).
    texture_memory: u64,
}

impl PreparedScene {
    /// The texture memory, for notes.
    fn texture_memory_text(&self) -> String {
        match self.texture_memory >> 20 {
            0 => format!("{} KiB", self.texture_memory >> 10),
            mib => format!("{mib} MiB"),
        }
    }

    /// Whether some texture is paged (`gpu::texture_pages`).
    pub fn textures_paged(&self) -> bool {
        self.buffers.paging.is_some()
    }

    /// The bytes of the scene's GPU buffers (records, materials, items,
    /// instances, shading data).
    pub fn gpu_bytes(&self) -> u64 {
        self.buffers.bytes()
    }

    /// The patch records on the GPU before any split (each instanced
    /// prototype's once).
    pub fn patch_records(&self) -> u32 {
        self.buffers.num_records
    }
}

fn keyed(text: String) -> (u64, String) {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    text.hash(&mut h);
    (h.finish(), text)
}

/// Pipeline sets kept per renderer (inline mode makes one per scene edit).
const MAX_PIPELINE_SETS: usize = 8;

/// Overflow re-runs after which a frame gives up.
const MAX_RERUNS: u32 = 12;
/// The most runs of one bucket that load texture pages (a bucket's lookups
/// touch new pages again only where looked-up values move its geometry or
/// feed other lookups).
const MAX_TEXTURE_ROUNDS: u32 = 4;

/// Owns the GPU device and the compiled pipelines; renders frames.
pub struct Renderer {
    ctx: GpuContext,
    /// Built pipelines by variant and RSL chunk key, oldest first.
    pipelines: Vec<((Variant, u64, Exec), Pipelines)>,
    frame: Option<FrameBuffers>,
    /// The last frame's image, put together from its buckets on the GPU
    /// for viewers (`None` when it had one bucket: `frame`'s image).
    assembled: Option<wgpu::Buffer>,
    /// Queue capacity that the last frames needed, reused as the next start.
    capacity_hint: u32,
    /// Patch records and ring points the last frames' splits needed.
    pool_hint: [u32; 2],
    /// Solid fragments the last frames needed.
    solid_hint: u32,
    /// The last prepared scene's subdivision tables (a camera move keeps
    /// the topology).
    subdiv_cache: std::sync::Mutex<Option<crate::subdiv_gpu::SubdivTopology>>,
    /// Where frames report their progress ([`Renderer::set_progress`]).
    progress: Option<ProgressSink>,
    /// `Exec::Auto` measured per scene where set
    /// ([`Renderer::set_exec_choices`]).
    exec_choices: Option<exec_choice::ExecChoices>,
}

impl Renderer {
    /// A renderer on the best Vulkan adapter, for offscreen rendering.
    pub fn new() -> Result<Renderer, RenderError> {
        Self::for_surface(&GpuContext::instance(), None)
    }

    /// The instance a window's surface must come from to be presented by
    /// [`Renderer::for_surface`].
    pub fn instance() -> wgpu::Instance {
        GpuContext::instance()
    }

    /// A renderer on an adapter that can present to `surface`.
    pub fn for_surface(
        instance: &wgpu::Instance,
        surface: Option<&wgpu::Surface<'_>>,
    ) -> Result<Renderer, RenderError> {
        let ctx = GpuContext::new(instance, surface)?;
        Ok(Renderer {
            ctx,
            pipelines: Vec::new(),
            frame: None,
            assembled: None,
            capacity_hint: 0,
            pool_hint: [0; 2],
            solid_hint: 0,
            subdiv_cache: Default::default(),
            progress: None,
            exec_choices: None,
        })
    }

    /// Builds pipelines through a driver pipeline cache seeded with `data`
    /// (see [`Renderer::pipeline_cache_data`]); forgets built pipelines so
    /// the next frame builds through it. False: the adapter has none.
    pub fn use_pipeline_cache(&mut self, data: Option<&[u8]>) -> bool {
        self.pipelines.clear();
        self.ctx.use_pipeline_cache(data)
    }

    /// The pipeline cache's contents, to seed a later renderer.
    pub fn pipeline_cache_data(&self) -> Option<Vec<u8>> {
        self.ctx.pipeline_cache_data()
    }

    /// Measures `Exec::Auto` per scene and keeps the choices in `choices`
    /// (see [`exec_choice`]); `None` (the default) makes `Auto` the
    /// adapter's default ([`Renderer::resolve_exec`]) without measuring.
    pub fn set_exec_choices(&mut self, choices: Option<exec_choice::ExecChoices>) {
        self.exec_choices = choices;
    }

    /// The executor `Auto` chose for `scene` with `settings`, if measured.
    pub fn exec_choice(
        &self,
        scene: &PreparedScene,
        settings: &RenderSettings,
    ) -> Option<exec_choice::ExecChoice> {
        let choices = self.exec_choices.as_ref()?;
        choices.get(self.exec_fingerprint(scene, settings))
    }

    fn exec_fingerprint(&self, scene: &PreparedScene, settings: &RenderSettings) -> u64 {
        // Not the shader code nor the camera's placement: a viewer's
        // shader edit or camera move keeps the scene's choice (measuring
        // again would cost both executors' pipelines and frames). Nor
        // what a viewer changes between frames of one scene: what is read
        // back, the AOV shown, the window's size (the samples count to
        // within a factor of two).
        let (variant, _) = self.variant_for(scene, settings);
        let settings = RenderSettings {
            exec: Exec::Auto,
            aov: Default::default(),
            read_back_image: false,
            read_back_depth: false,
            capture_grid_points: 0,
            ..settings.clone()
        };
        let b = &scene.buffers;
        let c = &scene.camera;
        let samples = u64::from(c.resolution[0])
            * u64::from(c.resolution[1])
            * u64::from(c.pixel_samples[0])
            * u64::from(c.pixel_samples[1]);
        exec_choice::fingerprint(&[
            &self.adapter(),
            &variant,
            &(
                b.num_patches,
                b.num_patches_border,
                b.num_records,
                b.num_points,
            ),
            &(samples.max(1).ilog2(), &c.filter),
            &settings,
        ])
    }

    /// An `Auto` frame where measuring is on: with the recorded choice, or
    /// measured now and the faster's frame returned. Both executors'
    /// pipelines are built first; on a GPU each executor renders twice, in
    /// the order M, P, P, M, and keeps its faster frame, so that the slow
    /// frames after the driver's compiles (BENCHMARKS.md "Performance
    /// history") do not fall on one executor only. Only the first run
    /// reports progress. An executor that fails leaves the frame to the
    /// other, and nothing is recorded.
    fn render_measured(
        &mut self,
        scene: &PreparedScene,
        settings: &RenderSettings,
    ) -> Result<Frame, RenderError> {
        let with = |exec| RenderSettings {
            exec,
            ..settings.clone()
        };
        let border = settings.subdiv_kinds == SubdivKinds::OnlyBorder;
        let b = &scene.buffers;
        if (if border {
            b.num_patches_border
        } else {
            b.num_patches
        }) == 0
        {
            // nothing to draw: nothing to measure or build
            return self.render_prepared(scene, &with(self.resolve_exec(Exec::Auto)));
        }
        let key = self.exec_fingerprint(scene, settings);
        let recorded = self.exec_choices.as_ref().and_then(|c| c.get(key));
        if let Some(choice) = recorded {
            let mut frame = self.render_prepared(scene, &with(choice.exec))?;
            frame.stats.exec_choice = format!("recorded: {}", choice.describe());
            return Ok(frame);
        }
        let runs = [with(Exec::Megakernel), with(Exec::Multipass)];
        let build_ms: f64 = runs.iter().map(|s| self.build_pipelines(scene, s)).sum();
        let order: &[usize] = if self.ctx.is_cpu() {
            &[0, 1]
        } else {
            &[0, 1, 1, 0]
        };
        let mut best: [Option<Result<Frame, RenderError>>; 2] = [None, None];
        let mut progress = None;
        for (n, &i) in order.iter().enumerate() {
            if n == 1 {
                progress = self.progress.take();
            }
            let frame = self.render_prepared(scene, &runs[i]);
            let better = match (&best[i], &frame) {
                (None, _) | (Some(Err(_)), Ok(_)) => true,
                (Some(Ok(b)), Ok(f)) => f.stats.wall_ms < b.stats.wall_ms,
                _ => false,
            };
            if better {
                best[i] = Some(frame);
            }
        }
        if progress.is_some() {
            self.progress = progress;
        }
        let [Some(mega), Some(multi)] = best else {
            unreachable!("the order renders both")
        };
        let (mega, multi) = match (mega, multi) {
            (Ok(a), Ok(b)) => (a, b),
            (Ok(only), Err(_)) | (Err(_), Ok(only)) => return Ok(only),
            (Err(e), Err(_)) => return Err(e),
        };
        let choice = exec_choice::ExecChoice::of(mega.stats.wall_ms, multi.stats.wall_ms);
        if let Some(choices) = &mut self.exec_choices {
            choices.record(key, choice);
        }
        let mut frame = if choice.exec == Exec::Multipass {
            multi
        } else {
            mega
        };
        frame.stats.exec_choice = format!("measured: {}", choice.describe());
        frame.stats.pipeline_build_ms = build_ms;
        Ok(frame)
    }

    /// Sends the progress of every later frame (pipeline builds, work
    /// items done, compositing) to `sink`; `None` stops reporting.
    pub fn set_progress(&mut self, sink: Option<ProgressSink>) {
        self.progress = sink;
    }

    fn report(&mut self, event: Progress) {
        if let Some(sink) = &mut self.progress {
            sink(event);
        }
    }

    /// Lets the frame's buffers go (queues, pools, samples, images); the
    /// next frame makes new ones.
    pub fn release_frame_buffers(&mut self) {
        self.frame = None;
        self.assembled = None;
    }

    /// Forgets every built pipeline (the next frame builds them again).
    pub fn clear_pipelines(&mut self) {
        self.pipelines.clear();
    }

    pub fn device(&self) -> &wgpu::Device {
        &self.ctx.device
    }

    pub fn queue(&self) -> &wgpu::Queue {
        &self.ctx.queue
    }

    pub fn wgpu_adapter(&self) -> &wgpu::Adapter {
        &self.ctx.adapter
    }

    /// The last frame's composited image on the GPU: `width * height`
    /// premultiplied RGBA `vec4<f32>`s, rows top to bottom (for viewers that
    /// present it without a read-back).
    pub fn image_buffer(&self) -> Option<&wgpu::Buffer> {
        self.assembled
            .as_ref()
            .or_else(|| self.frame.as_ref().map(|f| &f.image))
    }

    /// The batches a frame's records render in (`gpu::batches`): `None`,
    /// the whole scene at once (its buffers on the GPU), where they fit
    /// one binding (and `gpu_memory`) or cannot come in batches (object
    /// instances; solids, whose fragment lists live across a frame);
    /// else batches of records that do (`batch_records` sets their size).
    fn batches_for(
        &self,
        scene: &PreparedScene,
        settings: &RenderSettings,
        border: bool,
        smaller: Option<u32>,
    ) -> Vec<Option<batches::Batch>> {
        let b = &scene.buffers;
        let items = if border {
            &b.host_items_border
        } else {
            &b.host_items
        };
        let items_staged = if border {
            &b.initial_items_border
        } else {
            &b.initial_items
        };
        let resident = !b.patches.on_host()
            && !b.subdiv_points.on_host()
            && !items_staged.as_ref().is_some_and(|i| i.on_host());
        // the patch pool takes a batch's records and its splits' children
        // in one binding (and a quarter of the budget): half for each; the
        // point pool likewise its rings' points
        let pool = self.pool_binding(settings);
        let most = batches::records_within(pool / 2);
        let most_points = (pool / 2 / 16).min(u32::MAX as u64) as u32;
        let size = smaller
            .or(settings.batch_records)
            .or((b.num_records > most || b.num_points > most_points || !resident).then_some(most));
        match size {
            Some(size) if b.batchable => {
                batches::plan(b.num_records, items, size, &b.ring_spans, most_points)
                    .into_iter()
                    .map(Some)
                    .collect()
            }
            _ => vec![None],
        }
    }

    /// The bytes the last frame's buffers hold on the GPU (with the
    /// scene's, `PreparedScene::gpu_bytes`, what a frame takes).
    pub fn frame_gpu_bytes(&self) -> u64 {
        self.frame.as_ref().map_or(0, FrameBuffers::bytes)
            + self.assembled.as_ref().map_or(0, |b| b.size())
    }

    /// The bytes each work queue, the patch pool and the point pool may
    /// take: one binding, and a quarter of the GPU memory budget.
    fn pool_binding(&self, settings: &RenderSettings) -> u64 {
        self.ctx
            .max_binding_bytes()
            .min(settings.gpu_memory.map_or(u64::MAX, |m| m / 4))
    }

    /// A buffer on the GPU holding an image put together from buckets.
    fn assembled_image(&self, rgba: &[f32]) -> Result<wgpu::Buffer, RenderError> {
        use wgpu::util::DeviceExt;
        let bytes = std::mem::size_of_val(rgba) as u64;
        let max = self.ctx.limits.max_storage_buffer_binding_size;
        if bytes > max {
            return Err(RenderError::Device(format!(
                "the image needs {bytes} bytes, more than one {max}-byte binding: it renders to a file, not to a viewer"
            )));
        }
        Ok(self
            .ctx
            .device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("assembled image"),
                contents: bytemuck::cast_slice(rgba),
                usage: wgpu::BufferUsages::STORAGE
                    | wgpu::BufferUsages::COPY_DST
                    | wgpu::BufferUsages::COPY_SRC,
            }))
    }

    /// The buckets of a frame (`gpu::buckets`): `bucket_size`'s, else the
    /// whole image where its sample and pixel buffers fit the device's
    /// bindings and `gpu_memory`, else the largest tiles that do.
    fn buckets_for(
        &self,
        scene: &PreparedScene,
        settings: &RenderSettings,
        uniforms: &layout::FrameUniforms,
        int64: bool,
        solid_capacity: u32,
    ) -> Result<Vec<buckets::Bucket>, RenderError> {
        let res = scene.camera.resolution;
        let ps = scene.camera.pixel_samples;
        let fw = uniforms.filter_width;
        let size = match settings.bucket_size {
            Some(s) => s,
            None => {
                let variables = !settings.output_variables.is_empty();
                let per_sample = [
                    if int64 { 8 } else { 4 },
                    if int64 { 0 } else { 4 },
                    if solid_capacity > 0 { 4 } else { 0 },
                    if variables { 12 } else { 0 },
                    if variables && int64 { 8 } else { 0 },
                ];
                let costs = buckets::BucketCosts {
                    largest_per_sample: per_sample.into_iter().max().unwrap_or(8),
                    total_per_sample: per_sample.iter().sum(),
                    // the image tile and its read-back, the depths and theirs
                    per_pixel: 16 + 16 + 4 + 4,
                };
                let binding = self
                    .ctx
                    .limits
                    .max_storage_buffer_binding_size
                    .min(self.ctx.limits.max_buffer_size);
                // a quarter of the budget (the queues, the patch pool and
                // the point pool take the other three)
                buckets::bucket_size(res, ps, fw, costs, binding, settings.gpu_memory.map(|m| m / 4))
                    .ok_or_else(|| {
                        RenderError::Device(format!(
                            "not even a 16x16-pixel bucket's samples ({}x{} a pixel) fit this device's {binding}-byte bindings{}",
                            ps[0],
                            ps[1],
                            settings
                                .gpu_memory
                                .map_or(String::new(), |m| format!(" and the {m}-byte GPU memory budget"))
                        ))
                    })?
            }
        };
        Ok(buckets::plan(res, ps, fw, size))
    }

    /// The adapter's name and driver, for reports.
    pub fn adapter(&self) -> String {
        let i = &self.ctx.adapter_info;
        format!("{} ({:?}, {})", i.name, i.backend, i.driver_info)
    }

    /// The executor `exec` means on this renderer's adapter without a
    /// measurement: `Auto` is the megakernel on a GPU and multipass on a
    /// CPU adapter (see [`Exec::Auto`]; a measured choice for a scene:
    /// [`Renderer::exec_choice`]).
    pub fn resolve_exec(&self, exec: Exec) -> Exec {
        match exec {
            Exec::Auto if self.ctx.is_cpu() => Exec::Multipass,
            Exec::Auto => Exec::Megakernel,
            other => other,
        }
    }

    pub fn prepare(&self, scene: &Scene) -> Result<PreparedScene, RenderError> {
        let mut data = {
            let mut cache = self
                .subdiv_cache
                .lock()
                .unwrap_or_else(|poisoned| poisoned.into_inner());
            upload::scene_data_cached(scene, &mut cache)?
        };
        // Every scene buffer within what the device binds: textures paged
        // (or made smaller, with a note) to fit the texture memory,
        // anything else an error.
        let max = self.ctx.max_binding_bytes();
        let texture_memory = scene.texture_memory.unwrap_or(u64::MAX).min(max);
        let notes;
        (data.textures, notes) = crate::texture::pack_for(
            &scene.textures,
            scene.spaces.camera_to_world(),
            texture_memory,
        );
        data.check_sizes(max)?;
        let has_rsl = !scene.shaders.instances.is_empty();
        let chunk = |mode| has_rsl.then(|| keyed(link::chunk(&scene.shaders, mode)));
        let kinds =
            shaders::SceneKinds::of(&data.patches, &data.materials, data.instances.groups.len());
        Ok(PreparedScene {
            buffers: SceneBuffers::new(&self.ctx, &mut data)?,
            camera: scene.camera.clone(),
            subdivision_patches: data.subdivision_patches,
            subdiv_configs: data.subdiv_configs as u64,
            subdiv_faces: data.subdiv_faces,
            named_spaces: data.shading.named_spaces,
            kinds,
            link_chunk: chunk(link::LinkMode::Link),
            inline_chunk: chunk(link::LinkMode::Inline),
            notes,
            texture_memory,
            loop_sites: scene
                .shaders
                .instances
                .iter()
                .map(|i| {
                    scene
                        .shaders
                        .shaders
                        .get(i.code as usize)
                        .map_or_else(Default::default, |c| (c.name.clone(), c.loops.clone()))
                })
                .collect(),
        })
    }

    pub fn render(
        &mut self,
        scene: &Scene,
        settings: &RenderSettings,
    ) -> Result<Frame, RenderError> {
        let prepared = self.prepare(scene)?;
        self.render_prepared(&prepared, settings)
    }

    /// The pipelines for `variant` with the RSL chunk `rsl` (key, text),
    /// built if needed; returns their index and the build time in ms.
    fn pipelines_index(
        &mut self,
        variant: Variant,
        rsl: Option<&(u64, String)>,
        exec: Exec,
    ) -> (usize, f64) {
        let key = (variant, rsl.map_or(0, |r| r.0), exec);
        if let Some(i) = self.pipelines.iter().position(|(k, _)| *k == key) {
            // most recently used last: eviction takes the front
            let entry = self.pipelines.remove(i);
            self.pipelines.push(entry);
            return (self.pipelines.len() - 1, 0.0);
        }
        if self.pipelines.len() >= MAX_PIPELINE_SETS {
            self.pipelines.remove(0);
        }
        self.report(Progress::BuildingPipelines);
        let start = std::time::Instant::now();
        let text = rsl.map_or("", |r| r.1.as_str());
        self.pipelines
            .push((key, Pipelines::new(&self.ctx, variant, text, exec)));
        let ms = start.elapsed().as_secs_f64() * 1e3;
        self.report(Progress::PipelinesBuilt { ms });
        (self.pipelines.len() - 1, ms)
    }

    /// Builds (or finds) the pipelines `settings` need for `scene` without
    /// rendering; returns the build time in ms (0 when already built).
    pub fn build_pipelines(&mut self, scene: &PreparedScene, settings: &RenderSettings) -> f64 {
        let (variant, chunk) = self.variant_for(scene, settings);
        let exec = self.resolve_exec(settings.exec);
        self.pipelines_index(variant, chunk, exec).1
    }

    fn variant_for<'s>(
        &self,
        scene: &'s PreparedScene,
        settings: &RenderSettings,
    ) -> (Variant, Option<&'s (u64, String)>) {
        let mut variant = self.ctx.variant;
        if settings.force_depth_fallback {
            variant.int64 = false;
        }
        let chunk = match settings.shading {
            Shading::Link => scene.link_chunk.as_ref(),
            Shading::Inline => scene.inline_chunk.as_ref(),
            Shading::Builtin => None,
        };
        variant.rsl = chunk.is_some();
        variant.kinds = scene.kinds;
        (variant, chunk)
    }

    pub fn render_prepared(
        &mut self,
        scene: &PreparedScene,
        settings: &RenderSettings,
    ) -> Result<Frame, RenderError> {
        if settings.exec == Exec::Auto && self.exec_choices.is_some() {
            return self.render_measured(scene, settings);
        }
        // an error wgpu reported on the way (the scene's buffers too) is
        // this render's error, never a panic
        let frame = self.render_prepared_unchecked(scene, settings);
        self.ctx.take_error()?;
        frame
    }

    fn render_prepared_unchecked(
        &mut self,
        scene: &PreparedScene,
        settings: &RenderSettings,
    ) -> Result<Frame, RenderError> {
        let border = settings.subdiv_kinds == SubdivKinds::OnlyBorder;
        let n = if border {
            scene.buffers.num_patches_border
        } else {
            scene.buffers.num_patches
        };
        if n == 0 {
            // Nothing to draw: no pipeline build and no dispatch, the
            // empty (transparent black) image at once. The last frame's
            // buffers go, so that no viewer keeps showing its image.
            let [w, h] = scene.camera.resolution;
            upload::frame_uniforms(&scene.camera, settings, 0)?;
            self.frame = None;
            self.assembled = None;
            self.report(Progress::Compositing);
            let stats = RenderStats {
                adapter: self.adapter(),
                ..Default::default()
            };
            return Ok(Frame {
                image: Image::new(w, h),
                stats,
                grid_points: Vec::new(),
                depth: settings
                    .read_back_depth
                    .then(|| vec![f32::INFINITY; w as usize * h as usize]),
                variables: settings
                    .output_variables
                    .iter()
                    .map(|&v| (v, Image::new(w, h)))
                    .collect(),
            });
        }
        let mut uniforms = upload::frame_uniforms(&scene.camera, settings, n)?;
        (uniforms.named_spaces, uniforms.named_space_count) = scene.named_spaces;
        let (variant, chunk) = self.variant_for(scene, settings);
        let exec = self.resolve_exec(settings.exec);
        let (pi, pipeline_build_ms) = self.pipelines_index(variant, chunk, exec);
        let num_workgroups = settings
            .workgroups
            .unwrap_or(if self.ctx.is_cpu() { 8 } else { 1024 })
            .max(1);
        // the scene's records in batches where they do not fit at once
        let mut batches = self.batches_for(scene, settings, border, None);
        let per_batch = batches
            .iter()
            .map(|b| b.map_or(n, |b| b.items))
            .max()
            .unwrap_or(n);
        // what one binding (and a quarter of the GPU memory budget) holds:
        // queue items, patch records, ring points
        let binding = self.pool_binding(settings);
        // the four queues' items and ready flags share a quarter of the
        // budget, each queue within a binding
        let queues = self.ctx.max_binding_bytes() / std::mem::size_of::<layout::WorkItem>() as u64;
        let queue_budget = settings.gpu_memory.map_or(u64::MAX, |m| {
            m / 4
                / (layout::NUM_QUEUES as u64 * (std::mem::size_of::<layout::WorkItem>() as u64 + 4))
        });
        let room = [
            queues.min(queue_budget).min(u32::MAX as u64) as u32,
            (binding / std::mem::size_of::<layout::GpuPatch>() as u64).min(u32::MAX as u64) as u32,
            (binding / 16).min(u32::MAX as u64) as u32,
        ];
        let mut capacity = settings
            .queue_capacity
            .unwrap_or_else(|| {
                self.capacity_hint
                    .max((4 * per_batch).next_power_of_two())
                    .max(1 << 14)
            })
            .max(2 * per_batch)
            .max(64)
            .min(room[0].max(64));
        // Table splits allocate records and points; a frame starts with
        // room for what the last ones needed.
        let records = batches
            .iter()
            .map(|b| b.map_or(scene.buffers.num_records, |b| b.records))
            .max()
            .unwrap_or(0);
        let points = |batches: &[Option<batches::Batch>]| {
            batches
                .iter()
                .map(|b| b.map_or(scene.buffers.num_points, |b| b.points))
                .max()
                .unwrap_or(0)
        };
        let mut pool_base = [records, points(&batches)];
        let has_tables =
            scene.subdivision_patches.iter().any(|&c| c > 0) || border || scene.kinds.tables;
        let mut pools = if let Some(p) = settings.pool_capacity {
            p.map(|c| c.max(16))
        } else if has_tables {
            [
                self.pool_hint[0]
                    .max(4 * scene.subdiv_faces.len() as u32)
                    .max(1 << 12),
                self.pool_hint[1].max(4 * pool_base[1]).max(1 << 14),
            ]
        } else {
            [16, 16]
        };
        // a first guess no larger than a binding (an overflow re-runs with
        // more, or with smaller batches)
        pools = [
            pools[0].min(room[1].saturating_sub(pool_base[0])).max(16),
            pools[1].min(room[2].saturating_sub(pool_base[1])).max(16),
        ];
        let mut solid_capacity = if variant.kinds.solids {
            settings
                .solid_capacity
                .unwrap_or(self.solid_hint.max(1 << 16))
                .max(16)
        } else {
            0
        };
        let buckets =
            self.buckets_for(scene, settings, &uniforms, variant.int64, solid_capacity)?;
        let window = [0, 1].map(|k| buckets.iter().map(|b| b.window_size[k]).max().unwrap_or(1));
        let tile = [0, 1].map(|k| buckets.iter().map(|b| b.tile_size[k]).max().unwrap_or(1));
        let [w, h] = scene.camera.resolution;
        // several buckets: their tiles come back and are put together here
        let assembling = buckets.len() > 1;
        let mut image = Vec::new();
        let mut depth_image = None;
        if assembling {
            image = vec![0.0f32; w as usize * h as usize * 4];
            depth_image = settings
                .read_back_depth
                .then(|| vec![f32::INFINITY; w as usize * h as usize]);
        }
        let mut variables: Vec<(crate::OutputVariable, Image)> = settings
            .output_variables
            .iter()
            .map(|&v| (v, Image::new(w, h)))
            .collect();
        let mut grid_points = Vec::new();
        let mut total = Totals::default();
        let mut next = 0;
        let mut reruns = 0;
        let mut batch_splits = 0;
        let mut solid_reruns = 0;
        let (mut texture_rounds, mut texture_reruns, mut texture_pages_loaded) = (0, 0, 0);
        let (mut texture_overfull, mut texture_unsettled) = (false, false);
        loop {
            let bucket = buckets[next];
            let fits = self.frame.as_ref().is_some_and(|f| {
                f.capacity == capacity
                    && f.pool_capacity == pools
                    && f.pool_base == pool_base
                    && f.window == window
                    && f.tile == tile
                    && f.num_workgroups == num_workgroups
                    && f.int64 == variant.int64
                    && f.capture_capacity == settings.capture_grid_points
                    && f.solid_capacity == solid_capacity
                    && f.variables != settings.output_variables.is_empty()
            });
            if !fits {
                self.frame = None;
                self.frame = Some(FrameBuffers::new(
                    &self.ctx,
                    capacity,
                    pool_base,
                    pools,
                    window,
                    tile,
                    num_workgroups,
                    variant.int64,
                    settings.capture_grid_points,
                    solid_capacity,
                    !settings.output_variables.is_empty(),
                )?);
            }
            let fb = self
                .frame
                .as_ref()
                .expect("frame buffers were just created");
            let run = FrameRun {
                ctx: &self.ctx,
                pipelines: &self.pipelines[pi].1,
                scene: &scene.buffers,
                fb,
            };
            uniforms.queue_capacity = capacity;
            uniforms.num_workgroups = num_workgroups;
            uniforms.capture_capacity = settings.capture_grid_points;
            uniforms.patch_base = pool_base[0];
            uniforms.patch_capacity = pool_base[0] + pools[0];
            uniforms.point_base = pool_base[1];
            uniforms.point_capacity = pool_base[1] + pools[1];
            uniforms.subdiv_convert = (settings.subdiv_kinds == SubdivKinds::All) as u32;
            uniforms.solid_capacity = solid_capacity;
            uniforms.tile_origin = bucket.tile_origin;
            uniforms.tile_size = bucket.tile_size;
            uniforms.window_origin = bucket.window_origin;
            uniforms.window_size = bucket.window_size;
            run.clear_samples();
            let raster_passes: &[u32] = if variant.int64 { &[0] } else { &[1, 2] };
            let mut passes = 0;
            let mut stage_wall_ms = 0.0;
            let mut solid_stats = [0u64; 3];
            // the bucket's runs (one per raster pass and batch) added up,
            // or the one that overflowed
            let mut result = frame::RunResult {
                control: Control::default(),
                slices: 0,
                overflowed: false,
            };
            let mut bucket_points = Vec::new();
            'passes: for (k, &raster_pass) in raster_passes.iter().enumerate() {
                uniforms.raster_pass = raster_pass;
                // the solid fragments this pass pushed (its resolve's)
                let mut fragments = 0;
                for (bi, batch) in batches.iter().enumerate() {
                    uniforms.num_patches = batch.map_or(n, |b| b.items);
                    uniforms.record_offset = batch.map_or(0, |b| b.first_record);
                    uniforms.point_offset = batch.map_or(0, |b| b.first_point);
                    uniforms.batch_records = batch.map_or(0, |b| b.records);
                    let share = (raster_passes.len() * batches.len()) as f64;
                    let step = (k * batches.len() + bi) as f64;
                    let sink = &mut self.progress;
                    let mut report = |done: f64| {
                        if let Some(sink) = sink.as_mut() {
                            sink(Progress::Stages {
                                fraction: (step + done) / share,
                            });
                        }
                    };
                    let (r, ms) = run.run_stages(
                        &uniforms,
                        border,
                        batch.as_ref(),
                        &mut passes,
                        &mut report,
                    )?;
                    stage_wall_ms += ms;
                    if r.overflowed || r.control.failure & FAIL_SOLID_OVERFLOW != 0 {
                        result = r;
                        break 'passes;
                    }
                    fragments = fragments.max(r.control.solid_alloc);
                    // the counts are the last raster pass's (the fallback's
                    // depth pass does the same work again)
                    if k + 1 == raster_passes.len() {
                        bucket_points.extend(run.captured(r.control.stats[stat::CAPTURED])?);
                        merge_control(&mut result.control, &r.control);
                        result.slices += r.slices;
                    }
                }
                if solid_capacity > 0 && raster_pass != 2 {
                    // the solids' visible fragments join the z-test
                    // before the colour pass (fallback) or composite
                    let c = run.resolve_solids(&mut passes)?;
                    solid_stats = [
                        fragments as u64,
                        c.stats[stat::SOLID_SAMPLES] as u64,
                        c.stats[stat::SOLID_CROWDED] as u64,
                    ];
                }
            }
            let c = &result.control;
            if c.failure & FAIL_SOLID_OVERFLOW != 0 && !result.overflowed {
                solid_reruns += 1;
                if solid_reruns > MAX_RERUNS {
                    return Err(RenderError::Device(format!(
                        "the solid fragment pool still overflows at {solid_capacity} fragments after {MAX_RERUNS} re-runs"
                    )));
                }
                solid_capacity = solid_capacity
                    .saturating_mul(2)
                    .max(c.solid_alloc.saturating_add(c.solid_alloc / 4));
                continue;
            }
            if result.overflowed {
                reruns += 1;
                if reruns > MAX_RERUNS {
                    return Err(RenderError::Device(format!(
                        "work queues still overflow at {capacity} items each after {MAX_RERUNS} re-runs"
                    )));
                }
                let grow = |have: u32, needed: u32| {
                    have.saturating_mul(2)
                        .max(needed.saturating_add(needed / 4).next_power_of_two())
                };
                let c = &result.control;
                let needed = c.reserve.iter().copied().max().unwrap_or(0);
                let mut wanted = [capacity, pools[0], pools[1]];
                if needed > capacity {
                    wanted[0] = grow(capacity, needed);
                }
                if c.patch_alloc > pools[0] {
                    wanted[1] = grow(pools[0], c.patch_alloc);
                }
                if c.point_alloc > pools[1] {
                    wanted[2] = grow(pools[1], c.point_alloc);
                }
                let fit = |pool_base: [u32; 2]| {
                    [
                        room[0],
                        room[1].saturating_sub(pool_base[0]),
                        room[2].saturating_sub(pool_base[1]),
                    ]
                };
                // what the run needed, not what growing would ask for
                let need = [needed, c.patch_alloc, c.point_alloc];
                let past = (0..3)
                    .filter(|&k| need[k] > fit(pool_base)[k])
                    .collect::<Vec<_>>();
                if past.contains(&2) && !scene.buffers.batchable {
                    // ring points come in batches only with their records
                    return Err(RenderError::Device(format!(
                        "the subdivision splits need {} ring points; one binding holds {} (scenes with object instances or solids do not come in batches)",
                        c.point_alloc as u64 + pool_base[1] as u64,
                        room[2]
                    )));
                }
                if !past.is_empty() {
                    // past a binding: the same work in smaller batches,
                    // where the scene has them (a batch's queue items and
                    // split records scale with its records)
                    let most = batches
                        .iter()
                        .map(|b| b.map_or(scene.buffers.num_records, |b| b.records))
                        .max()
                        .unwrap_or(1);
                    batch_splits += 1;
                    if !scene.buffers.batchable || most <= 1 || batch_splits > 24 {
                        return Err(RenderError::Device(format!(
                            "the frame's work does not fit the device's bindings ({} work items, {} split records{}); raise ShadingRate or lower the resolution",
                            needed,
                            c.patch_alloc,
                            if scene.buffers.batchable { ", in batches of one record" } else { "; scenes with object instances or solids do not come in batches" }
                        )));
                    }
                    batches = self.batches_for(scene, settings, border, Some(most.div_ceil(2)));
                    pool_base[0] = batches
                        .iter()
                        .map(|b| b.map_or(scene.buffers.num_records, |b| b.records))
                        .max()
                        .unwrap_or(0);
                    pool_base[1] = points(&batches);
                    // not a re-run for a larger size: the buckets done stay
                    // (batches do not change them)
                    reruns -= 1;
                }
                let fit = fit(pool_base);
                capacity = wanted[0].min(fit[0]).max(capacity.min(fit[0]));
                pools = [wanted[1].min(fit[1]).max(16), wanted[2].min(fit[2]).max(16)];
                continue;
            }
            // paged textures: the pages the bucket touched, loaded, and the
            // bucket again until it has them all (or the atlas is full)
            // (past the last round nothing loads, so the output variables'
            // passes see the pages the image did)
            if let Some(a) = run.admit_touched_pages(texture_rounds < MAX_TEXTURE_ROUNDS)? {
                if !a.loaded.is_empty() {
                    texture_pages_loaded += a.loaded.len() as u64;
                    texture_rounds += 1;
                    texture_reruns += 1;
                    continue;
                }
                // the bucket's last run: what it still lacked
                texture_overfull |= a.overfull;
                texture_unsettled |= a.missing > 0 && !a.overfull;
            }
            if let Some(sink) = self.progress.as_mut() {
                sink(Progress::Compositing);
            }
            uniforms.write_depth = settings.read_back_depth as u32;
            let frame::Composited {
                rgba,
                depth,
                wall_ms: composite_wall_ms,
            } = run.composite(
                &uniforms,
                &mut passes,
                settings.read_back_image || assembling,
                settings.read_back_depth,
            )?;
            if !assembling {
                // one bucket: its tile is the image
                image = rgba;
                depth_image = depth;
            } else {
                paste(&mut image, w, &bucket, &rgba, 4);
                if let (Some(all), Some(tile)) = (depth_image.as_mut(), depth.as_ref()) {
                    paste(all, w, &bucket, tile, 1);
                }
            }
            let gpu_ms = run.gpu_times(passes)?;
            grid_points.extend(bucket_points.into_iter().map(|c| GridPoint {
                patch: c.patch_index,
                subdiv_face: scene.subdiv_faces.get(c.source as usize).copied(),
                u: c.position[3],
                v: c.normal[3],
                position: [c.position[0], c.position[1], c.position[2]],
                normal: [c.normal[0], c.normal[1], c.normal[2]],
            }));
            // the output variables: a pass each over the finished bucket
            for (k, (variable, out)) in variables.iter_mut().enumerate() {
                let mut u = uniforms;
                u.raster_pass = layout::RASTER_VARIABLE;
                u.variable = variable.code();
                u.variable_name = match *variable {
                    crate::OutputVariable::Shader { name, .. } => name,
                    _ => 0,
                };
                u.write_depth = 0;
                run.prepare_variable_pass(&u, k == 0);
                let mut ignored_passes = 0;
                for batch in &batches {
                    u.num_patches = batch.map_or(n, |b| b.items);
                    u.record_offset = batch.map_or(0, |b| b.first_record);
                    u.point_offset = batch.map_or(0, |b| b.first_point);
                    u.batch_records = batch.map_or(0, |b| b.records);
                    run.run_stages(&u, border, batch.as_ref(), &mut ignored_passes, &mut |_| {})?;
                }
                let rgba = run.composite_variable(&u)?;
                paste(&mut out.rgba, w, &bucket, &rgba, 4);
            }
            total.add(
                &result,
                solid_stats,
                stage_wall_ms,
                composite_wall_ms,
                gpu_ms,
            );
            next += 1;
            texture_rounds = 0;
            if next < buckets.len() {
                continue;
            }
            self.capacity_hint = self.capacity_hint.max(capacity);
            if has_tables && settings.pool_capacity.is_none() {
                self.pool_hint = pools;
            }
            if settings.solid_capacity.is_none() {
                self.solid_hint = self.solid_hint.max(solid_capacity);
            }
            // a viewer presents the image on the GPU: several buckets' is
            // put there whole
            self.assembled = None;
            if assembling {
                // a viewer presents it from the GPU; a file render reads
                // it back and needs no copy where none fits
                match self.assembled_image(&image) {
                    Ok(b) => self.assembled = Some(b),
                    Err(e) if !settings.read_back_image => return Err(e),
                    Err(_) => {}
                }
                if !settings.read_back_image {
                    image = Vec::new();
                }
            }
            let control = &total.control;
            let mut stats = stats_from(control, n, capacity);
            stats.slices = total.slices;
            stats.buckets = buckets.len() as u64;
            stats.batches = batches.len() as u64;
            stats.batch_ring_points = pool_base[1] as u64;
            stats.subdivision_patches = scene.subdivision_patches;
            stats.subdivision_configs = scene.subdiv_configs;
            stats.pool_records = control.patch_alloc as u64;
            stats.pool_points = control.point_alloc as u64;
            stats.overflow_reruns = reruns;
            stats.notes = scene.notes.clone();
            stats.texture_pages_loaded = texture_pages_loaded;
            stats.texture_reruns = texture_reruns;
            if texture_overfull {
                stats.notes.push(format!(
                    "textures: a bucket's lookups touched more texture pages than the texture memory holds ({}); some lookups used coarser levels (use smaller buckets, --bucket-size, or raise Option \"limits\" \"texturememory\" or --texture-memory where it is below one binding)",
                    scene.texture_memory_text()
                ));
            } else if texture_unsettled {
                stats.notes.push(format!(
                    "textures: a bucket still touched new texture pages after {MAX_TEXTURE_ROUNDS} runs; some lookups used coarser levels"
                ));
            }
            if control.loop_cuts > 0 {
                stats.notes.push(loop_cut_note(control, &scene.loop_sites));
            }
            [
                stats.solid_fragments,
                stats.solid_samples,
                stats.solid_crowded_samples,
            ] = total.solid_stats;
            stats.solid_reruns = solid_reruns;
            stats.stage_wall_ms = total.stage_wall_ms;
            stats.composite_wall_ms = total.composite_wall_ms;
            stats.wall_ms = total.stage_wall_ms + total.composite_wall_ms;
            match total.gpu_ms {
                Some([all, composite]) => {
                    stats.gpu_time_source = "timestamp queries";
                    stats.gpu_composite_ms = composite;
                    stats.gpu_ms = all;
                }
                None => {
                    stats.gpu_time_source = "wall clock";
                    stats.gpu_composite_ms = total.composite_wall_ms;
                    stats.gpu_ms = stats.wall_ms;
                }
            }
            stats.adapter = self.adapter();
            stats.pipeline_build_ms = pipeline_build_ms;
            stats.shading = match (settings.shading, variant.rsl) {
                (_, false) => "builtin",
                (Shading::Inline, true) => "inline",
                _ => "link",
            };
            stats.depth_path = if variant.int64 {
                "64-bit atomic min"
            } else {
                "two-pass 32-bit fallback"
            };
            stats.exec = exec.executor_name();
            return Ok(Frame {
                image: Image {
                    width: w,
                    height: h,
                    rgba: image,
                },
                stats,
                grid_points,
                depth: depth_image,
                variables,
            });
        }
    }
}

/// What a frame's buckets add up to.
#[derive(Default)]
struct Totals {
    control: Control,
    slices: u64,
    solid_stats: [u64; 3],
    stage_wall_ms: f64,
    composite_wall_ms: f64,
    /// All passes' and the last composite's GPU times, where measured.
    gpu_ms: Option<[f64; 2]>,
}

impl Totals {
    fn add(
        &mut self,
        r: &frame::RunResult,
        solid_stats: [u64; 3],
        stage_wall_ms: f64,
        composite_wall_ms: f64,
        gpu_ms: Option<Vec<f64>>,
    ) {
        merge_control(&mut self.control, &r.control);
        self.slices += r.slices;
        for (a, b) in self.solid_stats.iter_mut().zip(solid_stats) {
            *a += b;
        }
        self.stage_wall_ms += stage_wall_ms;
        self.composite_wall_ms += composite_wall_ms;
        self.gpu_ms = gpu_ms.map(|times| {
            let [all, composite] = self.gpu_ms.unwrap_or([0.0; 2]);
            [
                all + times.iter().sum::<f64>(),
                composite + times.last().copied().unwrap_or(0.0),
            ]
        });
    }
}

/// Adds run `c`'s control block to `t`: counts add up; sizes and
/// allocations are each run's own, so the largest is kept.
fn merge_control(t: &mut Control, c: &Control) {
    for (a, b) in t.stats.iter_mut().zip(c.stats) {
        *a = a.saturating_add(b);
    }
    for (a, b) in t.reserve.iter_mut().zip(c.reserve) {
        *a = (*a).max(b);
    }
    t.patch_alloc = t.patch_alloc.max(c.patch_alloc);
    t.point_alloc = t.point_alloc.max(c.point_alloc);
    t.solid_alloc = t.solid_alloc.max(c.solid_alloc);
    t.loop_cut = t.loop_cut.max(c.loop_cut);
    t.loop_cuts = t.loop_cuts.saturating_add(c.loop_cuts);
    t.failure |= c.failure;
}

/// Copies a bucket's tile (`channels` floats a pixel, rows of its own
/// width) into its place in an image `width` pixels wide.
fn paste(image: &mut [f32], width: u32, b: &buckets::Bucket, tile: &[f32], channels: usize) {
    let [tw, th] = b.tile_size.map(|x| x as usize);
    let [x0, y0] = b.tile_origin.map(|x| x as usize);
    let width = width as usize;
    for y in 0..th {
        let from = &tile[y * tw * channels..(y + 1) * tw * channels];
        let at = ((y0 + y) * width + x0) * channels;
        image[at..at + tw * channels].copy_from_slice(from);
    }
}

/// The warning for RSL loops cut at the device's loop budget
/// (rsl_glue.wgsl `rsl_loop_cut`): the shader and the loop, and how many
/// shading points it cut.
fn loop_cut_note(c: &Control, sites: &[(String, Vec<String>)]) -> String {
    let site = crate::layout::decode_loop_cut(c.loop_cut).and_then(|(inst, k)| {
        let (name, loops) = sites.get(inst as usize)?;
        Some(format!(
            "the loop at {} of shader \"{name}\"",
            loops.get(k as usize).map_or("?", String::as_str)
        ))
    });
    format!(
        "{} ran past the device's loop budget and was cut at {} shading point(s): they show what the shader had computed by then (fewer iterations, or a GPU without a loop limit, render it whole)",
        site.unwrap_or_else(|| "a shader loop".into()),
        c.loop_cuts
    )
}

fn stats_from(c: &Control, input: u32, capacity: u32) -> RenderStats {
    let s = |i: usize| c.stats[i] as u64;
    RenderStats {
        input_patches: input as u64,
        bounds: s(stat::BOUNDS),
        splits: s(stat::SPLITS),
        culled: s(stat::CULLED),
        eye_split_drops: s(stat::EYE_DROPS),
        grids: [s(stat::GRIDS), s(stat::GRIDS + 1), s(stat::GRIDS + 2)],
        micropolygons: s(stat::MICROPOLYS),
        diced_micropolygons: s(stat::DICED_MICROPOLYS),
        clamped_micropolygons: s(stat::CLAMPED),
        histogram: [
            s(stat::HIST),
            s(stat::HIST + 1),
            s(stat::HIST + 2),
            s(stat::HIST + 3),
        ],
        queue_items: c.reserve.map(|r| r as u64),
        queue_capacity: [capacity as u64; 4],
        steps: s(stat::ITERATIONS),
        displacement_over_bound: s(stat::DISPLACEMENT_OVER_BOUND),
        table_splits: s(stat::TABLE_SPLITS),
        table_to_bezier: s(stat::TABLE_TO_BEZIER),
        table_grids: s(stat::TABLE_GRIDS),
        idle_steps: s(stat::IDLE),
        ..Default::default()
    }
}
