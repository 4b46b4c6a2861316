//! One frame on the GPU: per-frame buffers sized by the queue capacity and
//! the sample count, the megakernel and multipass drivers, composite and
//! read-back.

use super::context::GpuContext;
use super::layout::*;
use super::pipelines::{Pipelines, Stages};
use super::staged::Staged;
use super::texture_pages::Paging;
use super::upload::SceneData;
use super::RenderError;
use bytemuck::{bytes_of, cast_slice};
use wgpu::util::DeviceExt;

/// Submissions one frame may take before it is declared stuck (a bug, not
/// a scene property: every slice makes progress or the frame is done).
const MAX_SUBMITS: u32 = 4096;
/// Timestamp pairs recorded per frame.
const MAX_TIMED_PASSES: u32 = 512;

/// The scene's static buffers.
pub struct SceneBuffers {
    /// The scene's patch records, on the GPU or (past a binding) on the
    /// host, copied to the patch pool's front per batch.
    pub patches: Staged,
    pub materials: wgpu::Buffer,
    pub lights: wgpu::Buffer,
    pub light_indices: wgpu::Buffer,
    /// The initial work items (none for an empty scene), as the records.
    pub initial_items: Option<Staged>,
    pub num_patches: u32,
    /// The Only Border start (every subdivision face a table patch).
    pub initial_items_border: Option<Staged>,
    pub num_patches_border: u32,
    /// Both starts on the host too, which batches are planned from
    /// (`gpu::batches`), and whether the scene may render in batches at
    /// all.
    pub host_items: Vec<WorkItem>,
    pub host_items_border: Vec<WorkItem>,
    pub batchable: bool,
    /// The table records' rings (`batches::ring_spans`; empty when the
    /// scene never comes in batches).
    pub ring_spans: Vec<super::batches::RingSpan>,
    /// Scene patch records and base ring points (copied to the front of
    /// the frame's pools), and the subdivision tables.
    pub num_records: u32,
    pub num_points: u32,
    pub subdiv_points: Staged,
    pub subdiv_tables: wgpu::Buffer,
    /// RSL shading: parameter words, instances, textures, space matrices.
    pub rsl_params: wgpu::Buffer,
    pub shader_instances: wgpu::Buffer,
    pub texture_table: wgpu::Buffer,
    pub texture_texels: wgpu::Buffer,
    /// The bits of the pages lookups touched (`gpu::texture_pages`), and
    /// the pages and their residency where textures are paged.
    pub texture_pages: wgpu::Buffer,
    pub texture_pages_readback: wgpu::Buffer,
    pub paging: Option<std::sync::Mutex<Paging>>,
    pub space_matrices: wgpu::Buffer,
    /// The solids' trees (`solid.wgsl`'s `solid_nodes`).
    pub solid_nodes: wgpu::Buffer,
    /// Trim loops, banded (`gpu::trim_pack`).
    pub trim_data: wgpu::Buffer,
    /// Object instances and their groups (`gpu::instance_pack`).
    pub instance_groups: wgpu::Buffer,
    pub object_instances: wgpu::Buffer,
}

impl SceneBuffers {
    /// The bytes the scene's buffers hold on the GPU (the frame's pools
    /// copy the patch records and ring points once more).
    pub fn bytes(&self) -> u64 {
        let staged = [&self.initial_items, &self.initial_items_border]
            .into_iter()
            .flatten()
            .chain([&self.patches, &self.subdiv_points])
            .map(Staged::gpu_bytes)
            .sum::<u64>();
        staged
            + [
                &self.materials,
                &self.lights,
                &self.light_indices,
                &self.subdiv_tables,
                &self.rsl_params,
                &self.shader_instances,
                &self.texture_table,
                &self.texture_texels,
                &self.texture_pages,
                &self.space_matrices,
                &self.solid_nodes,
                &self.trim_data,
                &self.instance_groups,
                &self.object_instances,
            ]
            .into_iter()
            .map(|b| b.size())
            .sum::<u64>()
    }

    /// The buffers of `data`, whose records move to the host where they
    /// do not fit one binding (they come in batches then).
    pub fn new(ctx: &GpuContext, data: &mut SceneData) -> Result<SceneBuffers, RenderError> {
        let max = ctx.max_binding_bytes();
        let num_records = data.patches.len() as u32;
        let batchable = data.batchable();
        let bitmap_bytes = data
            .textures
            .paged
            .as_ref()
            .map_or(4, |p| p.bitmap_words() as u64 * 4);
        let ring_spans = if batchable {
            super::batches::ring_spans(&data.patches, data.subdiv_points.len() as u32)
        } else {
            Vec::new()
        };
        let staged = |label: &str, bytes: &[u8]| Staged::new(ctx, label, bytes, max);
        let storage = |label: &str, bytes: &[u8]| {
            ctx.device
                .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some(label),
                    contents: bytes,
                    usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
                })
        };
        Ok(SceneBuffers {
            patches: staged("patches", cast_slice(&std::mem::take(&mut data.patches)))?,
            materials: storage("materials", cast_slice(&data.materials)),
            lights: storage("lights", cast_slice(&data.lights)),
            light_indices: storage("light indices", cast_slice(&data.light_indices)),
            initial_items: (!data.initial_items.is_empty())
                .then(|| staged("initial items", cast_slice(&data.initial_items)))
                .transpose()?,
            num_patches: data.initial_items.len() as u32,
            initial_items_border: (!data.initial_items_border.is_empty())
                .then(|| {
                    staged(
                        "initial items (only border)",
                        cast_slice(&data.initial_items_border),
                    )
                })
                .transpose()?,
            num_patches_border: data.initial_items_border.len() as u32,
            host_items: std::mem::take(&mut data.initial_items),
            host_items_border: std::mem::take(&mut data.initial_items_border),
            batchable,
            ring_spans,
            num_records,
            num_points: data.subdiv_points.len() as u32,
            subdiv_points: staged("subdivision points", cast_slice(&data.subdiv_points))?,
            subdiv_tables: storage("subdivision tables", cast_slice(&data.subdiv_tables)),
            rsl_params: storage("rsl params", cast_slice(&data.shading.params)),
            shader_instances: storage("shader instances", cast_slice(&data.shading.instances)),
            // COPY_DST: the page table changes as pages load
            texture_table: ctx
                .device
                .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("texture table"),
                    contents: cast_slice(&data.textures.table),
                    usage: wgpu::BufferUsages::STORAGE
                        | wgpu::BufferUsages::COPY_SRC
                        | wgpu::BufferUsages::COPY_DST,
                }),
            texture_texels: match &data.textures.paged {
                None => storage("texture texels", cast_slice(&data.textures.texels)),
                Some(p) => {
                    // the whole texels, then the atlas's slots
                    let b = ctx.device.create_buffer(&wgpu::BufferDescriptor {
                        label: Some("texture texels and pages"),
                        size: p.texel_words() * 4,
                        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
                        mapped_at_creation: false,
                    });
                    ctx.queue
                        .write_buffer(&b, 0, cast_slice(&data.textures.texels));
                    b
                }
            },
            texture_pages: ctx.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("texture pages touched"),
                size: bitmap_bytes,
                usage: wgpu::BufferUsages::STORAGE
                    | wgpu::BufferUsages::COPY_DST
                    | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            }),
            texture_pages_readback: ctx.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("texture pages read-back"),
                size: bitmap_bytes,
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }),
            paging: data.textures.paged.take().map(|p| {
                std::sync::Mutex::new(Paging {
                    cache: crate::texture::PageCache::new(&p),
                    pages: p,
                })
            }),
            space_matrices: storage("space matrices", cast_slice(&data.shading.matrices)),
            solid_nodes: storage("solid nodes", cast_slice(&data.solid_nodes)),
            trim_data: storage("trim data", cast_slice(&data.trim_words)),
            // storage bindings may not be empty
            instance_groups: storage(
                "instance groups",
                if data.instances.groups.is_empty() {
                    &[0; std::mem::size_of::<crate::layout::GpuInstanceGroup>()]
                } else {
                    cast_slice(&data.instances.groups)
                },
            ),
            object_instances: storage(
                "object instances",
                if data.instances.instances.is_empty() {
                    &[0; std::mem::size_of::<crate::layout::GpuObjectInstance>()]
                } else {
                    cast_slice(&data.instances.instances)
                },
            ),
        })
    }
}

/// Buffers whose size depends on the queue capacity and the image.
pub struct FrameBuffers {
    pub capacity: u32,
    /// Patch records and ring points the pools hold beyond the scene's.
    pub pool_capacity: [u32; 2],
    /// The scene records and points the pools were made for.
    pub pool_base: [u32; 2],
    patch_pool: wgpu::Buffer,
    point_pool: wgpu::Buffer,
    /// The largest bucket's window of samples and tile of pixels
    /// (`gpu::buckets`) the sample and image buffers hold.
    pub window: [u32; 2],
    pub tile: [u32; 2],
    pub int64: bool,
    pub num_samples: u64,
    pub pixels: u64,
    uniforms: wgpu::Buffer,
    /// The queues' payloads: split, dice 16², 8², 4².
    items: [wgpu::Buffer; NUM_QUEUES],
    ready: wgpu::Buffer,
    control: wgpu::Buffer,
    wg_state: wgpu::Buffer,
    levels: wgpu::Buffer,
    indirect: wgpu::Buffer,
    samples: wgpu::Buffer,
    sample_colour: Option<wgpu::Buffer>,
    /// Fragments the solid pool holds (0: the scene has no solids).
    pub solid_capacity: u32,
    /// The samples' fragment lists and the pool (sample.wgsl).
    solid_fragments: wgpu::Buffer,
    /// Whether the variable passes' buffers are sized for the samples.
    pub variables: bool,
    /// A variable pass's values (3 words per sample) and, on the 64-bit
    /// path, the samples' keys it reads.
    variable_samples: wgpu::Buffer,
    sample_keys: wgpu::Buffer,
    pub image: wgpu::Buffer,
    /// Per-pixel depth (composite.wgsl, with `write_depth`) and its
    /// read-back buffer.
    depth_image: wgpu::Buffer,
    depth_readback: wgpu::Buffer,
    pub capture_capacity: u32,
    captured: wgpu::Buffer,
    captured_readback: Option<wgpu::Buffer>,
    control_readback: wgpu::Buffer,
    image_readback: wgpu::Buffer,
    queries: Option<(wgpu::QuerySet, wgpu::Buffer, wgpu::Buffer)>,
    pub num_workgroups: u32,
}

impl FrameBuffers {
    /// The bytes the frame's buffers hold on the GPU (queues, pools,
    /// samples, images, read-backs).
    pub fn bytes(&self) -> u64 {
        let mut all = vec![
            &self.patch_pool,
            &self.point_pool,
            &self.uniforms,
            &self.ready,
            &self.control,
            &self.wg_state,
            &self.levels,
            &self.indirect,
            &self.samples,
            &self.solid_fragments,
            &self.variable_samples,
            &self.sample_keys,
            &self.image,
            &self.depth_image,
            &self.depth_readback,
            &self.captured,
            &self.control_readback,
            &self.image_readback,
        ];
        all.extend(self.items.iter());
        all.extend(self.sample_colour.iter());
        all.extend(self.captured_readback.iter());
        all.into_iter().map(|b| b.size()).sum()
    }
}

/// What the stage passes of a frame left behind.
pub struct RunResult {
    pub control: Control,
    pub slices: u64,
    pub overflowed: bool,
}

fn check_size(ctx: &GpuContext, what: &str, bytes: u64) -> Result<u64, RenderError> {
    let max = ctx
        .limits
        .max_storage_buffer_binding_size
        .min(ctx.limits.max_buffer_size);
    if bytes > max {
        return Err(RenderError::Device(format!(
            "{what} needs {bytes} bytes; this device allows {max} per buffer \
             (lower the resolution or PixelSamples, or raise ShadingRate)"
        )));
    }
    Ok(bytes.max(16))
}

impl FrameBuffers {
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        ctx: &GpuContext,
        capacity: u32,
        pool_base: [u32; 2],
        pool_capacity: [u32; 2],
        window: [u32; 2],
        tile: [u32; 2],
        num_workgroups: u32,
        int64: bool,
        capture_capacity: u32,
        solid_capacity: u32,
        variables: bool,
    ) -> Result<FrameBuffers, RenderError> {
        let pixels = tile[0] as u64 * tile[1] as u64;
        let num_samples = window[0] as u64 * window[1] as u64;
        let slots = NUM_QUEUES as u64 * capacity as u64;
        let solid_bytes = if solid_capacity > 0 {
            (num_samples + 4 * solid_capacity as u64) * 4
        } else {
            16
        };
        let variable_bytes = if variables { num_samples * 12 } else { 16 };
        let key_bytes = if variables && int64 {
            num_samples * 8
        } else {
            16
        };
        let sizes = [
            (
                "a work queue",
                capacity as u64 * std::mem::size_of::<WorkItem>() as u64,
            ),
            ("the queue flags", slots * 4),
            (
                "the patch pool",
                (pool_base[0] as u64 + pool_capacity[0] as u64)
                    * std::mem::size_of::<GpuPatch>() as u64,
            ),
            (
                "the point pool",
                (pool_base[1] as u64 + pool_capacity[1] as u64) * 16,
            ),
            ("the sample buffer", num_samples * if int64 { 8 } else { 4 }),
            ("the image", pixels * 16),
            ("the depth image", pixels * 4),
            ("the solid fragments", solid_bytes),
            ("an output variable's samples", variable_bytes),
            ("the samples' keys", key_bytes),
            (
                "the grid capture",
                capture_capacity as u64 * std::mem::size_of::<CapturedPoint>() as u64,
            ),
        ];
        for (what, bytes) in sizes {
            check_size(ctx, what, bytes)?;
        }
        let buffer = |label: &str, size: u64, usage: wgpu::BufferUsages| {
            ctx.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: size.max(16),
                usage,
                mapped_at_creation: false,
            })
        };
        use wgpu::BufferUsages as U;
        let rw = U::STORAGE | U::COPY_DST | U::COPY_SRC;
        let queries = ctx.timestamps.then(|| {
            let set = ctx.device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("pass timestamps"),
                ty: wgpu::QueryType::Timestamp,
                count: 2 * MAX_TIMED_PASSES,
            });
            let size = 16 * MAX_TIMED_PASSES as u64;
            (
                set,
                buffer("timestamps", size, U::QUERY_RESOLVE | U::COPY_SRC),
                buffer("timestamps readback", size, U::MAP_READ | U::COPY_DST),
            )
        });
        Ok(FrameBuffers {
            capacity,
            pool_capacity,
            pool_base,
            patch_pool: buffer(
                "patch pool",
                (pool_base[0] as u64 + pool_capacity[0] as u64)
                    * std::mem::size_of::<GpuPatch>() as u64,
                rw,
            ),
            point_pool: buffer(
                "point pool",
                (pool_base[1] as u64 + pool_capacity[1] as u64) * 16,
                rw,
            ),
            window,
            tile,
            int64,
            num_samples,
            pixels,
            uniforms: buffer(
                "frame uniforms",
                std::mem::size_of::<FrameUniforms>() as u64,
                // bound as either (`pipelines::frame_slot`)
                U::UNIFORM | U::STORAGE | U::COPY_DST,
            ),
            items: ["split", "dice 16", "dice 8", "dice 4"].map(|q| {
                buffer(
                    &format!("queue items ({q})"),
                    capacity as u64 * std::mem::size_of::<WorkItem>() as u64,
                    rw,
                )
            }),
            ready: buffer("queue ready flags", slots * 4, rw),
            control: buffer("control", std::mem::size_of::<Control>() as u64, rw),
            wg_state: buffer(
                "workgroup state",
                num_workgroups as u64 * NUM_QUEUES as u64 * 8,
                rw,
            ),
            levels: buffer("levels", 64, rw),
            indirect: buffer("indirect", 48, rw | U::INDIRECT),
            samples: buffer("samples", num_samples * if int64 { 8 } else { 4 }, rw),
            sample_colour: (!int64).then(|| buffer("sample colour", num_samples * 4, rw)),
            solid_capacity,
            solid_fragments: buffer("solid fragments", solid_bytes, rw),
            variables,
            variable_samples: buffer("variable samples", variable_bytes, rw),
            sample_keys: buffer("sample keys", key_bytes, rw),
            image: buffer("image", pixels * 16, rw),
            depth_image: buffer("depth image", pixels * 4, rw),
            depth_readback: buffer("depth readback", pixels * 4, U::MAP_READ | U::COPY_DST),
            capture_capacity,
            captured: buffer(
                "captured grid points",
                capture_capacity.max(1) as u64 * std::mem::size_of::<CapturedPoint>() as u64,
                rw,
            ),
            captured_readback: (capture_capacity > 0).then(|| {
                buffer(
                    "captured readback",
                    capture_capacity as u64 * std::mem::size_of::<CapturedPoint>() as u64,
                    U::MAP_READ | U::COPY_DST,
                )
            }),
            control_readback: buffer(
                "control readback",
                std::mem::size_of::<Control>() as u64,
                U::MAP_READ | U::COPY_DST,
            ),
            image_readback: buffer("image readback", pixels * 16, U::MAP_READ | U::COPY_DST),
            queries,
            num_workgroups,
        })
    }

    fn entries<'a>(
        &'a self,
        scene: &'a SceneBuffers,
        rsl: bool,
        extra: &[(u32, &'a wgpu::Buffer)],
    ) -> Vec<wgpu::BindGroupEntry<'a>> {
        let mut list: Vec<(u32, &wgpu::Buffer)> = vec![
            (0, &self.uniforms),
            (1, &self.patch_pool),
            (2, &scene.materials),
            (3, &scene.lights),
            (4, &scene.light_indices),
            (5, &self.items[0]),
            (29, &self.items[1]),
            (30, &self.items[2]),
            (31, &self.items[3]),
            (6, &self.ready),
            (7, &self.control),
            (8, &self.samples),
            (13, &self.captured),
            (19, &scene.subdiv_tables),
            (20, &self.point_pool),
            (21, &self.solid_fragments),
            (23, &scene.trim_data),
            (25, &self.variable_samples),
            (27, &scene.instance_groups),
            (28, &scene.object_instances),
        ];
        if let Some(c) = &self.sample_colour {
            list.push((9, c));
        } else {
            list.push((26, &self.sample_keys));
        }
        if rsl {
            list.extend([
                (14, &scene.rsl_params),
                (15, &scene.shader_instances),
                (16, &scene.texture_table),
                (17, &scene.texture_texels),
                (18, &scene.space_matrices),
                (32, &scene.texture_pages),
            ]);
        }
        list.extend_from_slice(extra);
        list.into_iter()
            .map(|(binding, b)| wgpu::BindGroupEntry {
                binding,
                resource: b.as_entire_binding(),
            })
            .collect()
    }
}

/// Whole-buffer bind group entries of (binding, buffer) pairs.
fn bind_entries(list: Vec<(u32, &wgpu::Buffer)>) -> Vec<wgpu::BindGroupEntry<'_>> {
    list.into_iter()
        .map(|(binding, b)| wgpu::BindGroupEntry {
            binding,
            resource: b.as_entire_binding(),
        })
        .collect()
}

/// With `REYES_TRACE` set, prints host-side milestones of a frame.
fn trace(what: &str, since: &std::time::Instant) {
    if std::env::var_os("REYES_TRACE").is_some() {
        eprintln!(
            "trace {:9.3} ms  {what}",
            since.elapsed().as_secs_f64() * 1e3
        );
    }
}

/// Accumulates GPU pass times from timestamp queries.
struct PassTimer<'a> {
    queries: Option<&'a wgpu::QuerySet>,
    next: u32,
}

impl<'a> PassTimer<'a> {
    fn writes(&mut self) -> Option<wgpu::ComputePassTimestampWrites<'a>> {
        let set = self.queries?;
        if self.next >= MAX_TIMED_PASSES {
            return None;
        }
        let i = self.next;
        self.next += 1;
        Some(wgpu::ComputePassTimestampWrites {
            query_set: set,
            beginning_of_pass_write_index: Some(2 * i),
            end_of_pass_write_index: Some(2 * i + 1),
        })
    }
}

/// What the composite stage gave back: the image (empty without read-back),
/// the depths if asked for, and its wall time in ms.
pub struct Composited {
    pub rgba: Vec<f32>,
    pub depth: Option<Vec<f32>>,
    pub wall_ms: f64,
}

pub struct FrameTiming {
    pub gpu_ms: Option<f64>,
    pub wall_ms: f64,
}

/// Runs one frame's stage passes (one raster pass of the fallback, or the
/// whole frame with 64-bit atomics) and composites when `composite` is set.
pub struct FrameRun<'a> {
    pub ctx: &'a GpuContext,
    pub pipelines: &'a Pipelines,
    pub scene: &'a SceneBuffers,
    pub fb: &'a FrameBuffers,
}

impl FrameRun<'_> {
    /// Clears the samples: the start of a frame.
    pub fn clear_samples(&self) {
        let mut enc = self.ctx.device.create_command_encoder(&Default::default());
        if self.scene.paging.is_some() {
            enc.clear_buffer(&self.scene.texture_pages, 0, None);
        }
        enc.clear_buffer(&self.fb.samples, 0, None);
        if let Some(c) = &self.fb.sample_colour {
            enc.clear_buffer(c, 0, None);
        }
        if self.fb.solid_capacity > 0 {
            // the list heads; the pool is written before it is read
            enc.clear_buffer(&self.fb.solid_fragments, 0, Some(self.fb.num_samples * 4));
        }
        self.ctx.queue.submit([enc.finish()]);
    }

    /// The pages the lookups since [`FrameRun::clear_samples`] touched,
    /// made resident where the atlas has room (`gpu::texture_pages`): the
    /// new page table and the loaded pages are written to the GPU, and the
    /// bits cleared; with `load` false only counted. `None` where no
    /// texture is paged.
    pub fn admit_touched_pages(
        &self,
        load: bool,
    ) -> Result<Option<crate::texture::Admission>, RenderError> {
        let Some(paging) = &self.scene.paging else {
            return Ok(None);
        };
        let ctx = self.ctx;
        let bits = &self.scene.texture_pages;
        let back = &self.scene.texture_pages_readback;
        let mut enc = ctx.device.create_command_encoder(&Default::default());
        enc.copy_buffer_to_buffer(bits, 0, back, 0, bits.size());
        enc.clear_buffer(bits, 0, None);
        ctx.queue.submit([enc.finish()]);
        let touched: Vec<u32> = ctx.read_buffer_as(back)?;
        let mut p = paging.lock().unwrap_or_else(|e| e.into_inner());
        let Paging { pages, cache } = &mut *p;
        let admission = if load {
            cache.admit(pages, &touched)
        } else {
            cache.count(pages, &touched)
        };
        if !admission.loaded.is_empty() {
            ctx.queue.write_buffer(
                &self.scene.texture_table,
                pages.table_start as u64 * 4,
                cast_slice(&cache.table(pages)),
            );
            for &page in &admission.loaded {
                if let Some(at) = cache.texel_word(pages, page) {
                    ctx.queue.write_buffer(
                        &self.scene.texture_texels,
                        at as u64 * 4,
                        cast_slice(pages.page(page)),
                    );
                }
            }
        }
        Ok(Some(admission))
    }

    /// Resolves the samples' solid fragments into the z-test (after the
    /// stages of the 64-bit path, or of the fallback's depth pass); returns
    /// the control block after it (its solid statistics).
    pub fn resolve_solids(&self, timer_base: &mut u32) -> Result<Control, RenderError> {
        let ctx = self.ctx;
        let fb = self.fb;
        let Some((layout, pipeline)) = &self.pipelines.solid else {
            return Err(RenderError::Device(
                "the scene has solids but its pipelines no resolve".into(),
            ));
        };
        let mut list = vec![
            (0, &fb.uniforms),
            (7, &fb.control),
            (8, &fb.samples),
            (21, &fb.solid_fragments),
            (22, &self.scene.solid_nodes),
        ];
        if let Some(c) = &fb.sample_colour {
            list.push((9, c));
        }
        let entries = bind_entries(list);
        let bind = ctx.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("solids"),
            layout,
            entries: &entries,
        });
        let mut timer = PassTimer {
            queries: fb.queries.as_ref().map(|q| &q.0),
            next: *timer_base,
        };
        let grid = fb.window;
        let mut enc = ctx.device.create_command_encoder(&Default::default());
        {
            let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("resolve solids"),
                timestamp_writes: timer.writes(),
            });
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, &bind, &[]);
            pass.dispatch_workgroups(grid[0].div_ceil(16), grid[1].div_ceil(16), 1);
        }
        enc.copy_buffer_to_buffer(
            &fb.control,
            0,
            &fb.control_readback,
            0,
            std::mem::size_of::<Control>() as u64,
        );
        ctx.queue.submit([enc.finish()]);
        let control: Control = *bytemuck::from_bytes(&ctx.read_buffer(&fb.control_readback)?);
        *timer_base = timer.next;
        Ok(control)
    }

    /// `border`: start from the Only Border items; `batch`: from those of
    /// one batch of records (`gpu::batches`), else from the whole scene's.
    /// `progress` gets the share of work items retired after every
    /// submission.
    pub fn run_stages(
        &self,
        uniforms: &FrameUniforms,
        border: bool,
        batch: Option<&super::batches::Batch>,
        timer_base: &mut u32,
        progress: &mut dyn FnMut(f64),
    ) -> Result<(RunResult, f64), RenderError> {
        let ctx = self.ctx;
        let fb = self.fb;
        ctx.queue.write_buffer(&fb.uniforms, 0, bytes_of(uniforms));
        let (layout, init, extra): (_, _, Vec<(u32, &wgpu::Buffer)>) = match &self.pipelines.stages
        {
            Stages::Megakernel { init, .. } => {
                (&self.pipelines.mega_layout, init, vec![(10, &fb.wg_state)])
            }
            Stages::Multipass { init, .. } => (
                &self.pipelines.multi_layout,
                init,
                vec![(10, &fb.levels), (11, &fb.indirect)],
            ),
        };
        let bind = ctx.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("stages"),
            layout,
            entries: &fb.entries(self.scene, self.pipelines.rsl, &extra),
        });
        let level_bind = ctx.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("levels"),
            layout: &self.pipelines.level_layout,
            entries: &fb.entries(self.scene, self.pipelines.rsl, &[(10, &fb.levels)]),
        });
        let mut timer = PassTimer {
            queries: fb.queries.as_ref().map(|q| &q.0),
            next: *timer_base,
        };

        // Frame start: empty queues, the input patches in the split queue,
        // the scene's records and ring points at the front of the pools.
        let mut enc = ctx.device.create_command_encoder(&Default::default());
        enc.clear_buffer(&fb.ready, 0, None);
        enc.clear_buffer(&fb.control, 0, None);
        enc.clear_buffer(&fb.wg_state, 0, None);
        let scene = self.scene;
        let record = std::mem::size_of::<GpuPatch>() as u64;
        // a batch's records and items (rebased to its records by
        // `init_frame`, which subtracts `record_offset`)
        let (first_record, records) =
            batch.map_or((0, scene.num_records), |b| (b.first_record, b.records));
        scene.patches.copy_to(
            &mut enc,
            first_record as u64 * record,
            records as u64 * record,
            &fb.patch_pool,
            0,
        );
        let (first_point, points) =
            batch.map_or((0, scene.num_points), |b| (b.first_point, b.points));
        scene.subdiv_points.copy_to(
            &mut enc,
            first_point as u64 * 16,
            points as u64 * 16,
            &fb.point_pool,
            0,
        );
        let (initial, count) = if border {
            (&scene.initial_items_border, scene.num_patches_border)
        } else {
            (&scene.initial_items, scene.num_patches)
        };
        if let Some(items) = initial {
            let (first, n) = batch.map_or((0, count), |b| (b.first_item, b.items));
            let each = std::mem::size_of::<WorkItem>() as u64;
            items.copy_to(
                &mut enc,
                first as u64 * each,
                n.min(fb.capacity) as u64 * each,
                &fb.items[0],
                0,
            );
        }
        {
            let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("init"),
                timestamp_writes: timer.writes(),
            });
            pass.set_pipeline(init);
            pass.set_bind_group(0, &bind, &[]);
            let threads = uniforms.num_patches.max(uniforms.batch_records);
            pass.dispatch_workgroups(threads.div_ceil(256).max(1), 1, 1);
        }
        let start = std::time::Instant::now();
        ctx.queue.submit([enc.finish()]);

        let mut batch = 1u32;
        let mut slices = 0u64;
        for _ in 0..MAX_SUBMITS {
            let mut enc = ctx.device.create_command_encoder(&Default::default());
            {
                let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                    label: Some("stages"),
                    timestamp_writes: timer.writes(),
                });
                pass.set_bind_group(0, &bind, &[]);
                for _ in 0..batch {
                    match &self.pipelines.stages {
                        Stages::Megakernel { megakernel, .. } => {
                            pass.set_pipeline(megakernel);
                            pass.dispatch_workgroups(fb.num_workgroups, 1, 1);
                        }
                        Stages::Multipass {
                            prepare,
                            split_level,
                            dice_level,
                            ..
                        } => {
                            pass.set_bind_group(0, &bind, &[]);
                            pass.set_pipeline(prepare);
                            pass.dispatch_workgroups(1, 1, 1);
                            pass.set_bind_group(0, &level_bind, &[]);
                            pass.set_pipeline(split_level);
                            pass.dispatch_workgroups_indirect(&fb.indirect, 0);
                            for (k, p) in dice_level.iter().enumerate() {
                                pass.set_pipeline(p);
                                pass.dispatch_workgroups_indirect(
                                    &fb.indirect,
                                    12 * (k as u64 + 1),
                                );
                            }
                        }
                    }
                }
            }
            slices += batch as u64;
            enc.copy_buffer_to_buffer(
                &fb.control,
                0,
                &fb.control_readback,
                0,
                std::mem::size_of::<Control>() as u64,
            );
            trace("stages: encoded", &start);
            ctx.queue.submit([enc.finish()]);
            trace("stages: submitted", &start);
            let control: Control = *bytemuck::from_bytes(&ctx.read_buffer(&fb.control_readback)?);
            trace("stages: control read back", &start);
            let overflowed = control.failure & FAIL_QUEUE_OVERFLOW != 0;
            progress(crate::progress::items_done(
                &control.reserve,
                control.outstanding,
            ));
            if control.outstanding == 0 || overflowed {
                *timer_base = timer.next;
                let ms = start.elapsed().as_secs_f64() * 1e3;
                return Ok((
                    RunResult {
                        control,
                        slices,
                        overflowed,
                    },
                    ms,
                ));
            }
            batch = (batch * 2).min(16);
        }
        Err(RenderError::Device(format!(
            "the frame did not finish after {slices} slices ({MAX_SUBMITS} submissions): a pipeline bug"
        )))
    }

    /// Filters the samples into the image and reads it back.
    /// Filters the samples into the image buffer; reads it back when
    /// `read_back` is set (else returns an empty vector).
    /// With `read_depth` the pixels' depths come back too.
    pub fn composite(
        &self,
        uniforms: &FrameUniforms,
        timer_base: &mut u32,
        read_back: bool,
        read_depth: bool,
    ) -> Result<Composited, RenderError> {
        let ctx = self.ctx;
        let fb = self.fb;
        // write_depth is the composite's own switch
        ctx.queue.write_buffer(&fb.uniforms, 0, bytes_of(uniforms));
        let bind = self.composite_bind_group();
        let mut timer = PassTimer {
            queries: fb.queries.as_ref().map(|q| &q.0),
            next: *timer_base,
        };
        let res = fb.tile;
        let mut enc = ctx.device.create_command_encoder(&Default::default());
        {
            let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("composite"),
                timestamp_writes: timer.writes(),
            });
            pass.set_pipeline(&self.pipelines.composite);
            pass.set_bind_group(0, &bind, &[]);
            pass.dispatch_workgroups(res[0].div_ceil(8), res[1].div_ceil(8), 1);
        }
        if read_back {
            enc.copy_buffer_to_buffer(&fb.image, 0, &fb.image_readback, 0, fb.pixels * 16);
        }
        if read_depth {
            enc.copy_buffer_to_buffer(&fb.depth_image, 0, &fb.depth_readback, 0, fb.pixels * 4);
        }
        let start = std::time::Instant::now();
        ctx.queue.submit([enc.finish()]);
        trace("composite: submitted", &start);
        let rgba = if read_back {
            ctx.read_buffer_as::<f32>(&fb.image_readback)?
        } else {
            ctx.wait()?;
            Vec::new()
        };
        let depth = if read_depth {
            Some(ctx.read_buffer_as::<f32>(&fb.depth_readback)?)
        } else {
            None
        };
        trace("composite: done", &start);
        *timer_base = timer.next;
        Ok(Composited {
            rgba,
            depth,
            wall_ms: start.elapsed().as_secs_f64() * 1e3,
        })
    }

    /// Before a variable pass: its values cleared and, on the 64-bit path
    /// (`copy_keys`, the first pass), the samples' keys copied for it.
    pub fn prepare_variable_pass(&self, uniforms: &FrameUniforms, copy_keys: bool) {
        let ctx = self.ctx;
        let fb = self.fb;
        let mut enc = ctx.device.create_command_encoder(&Default::default());
        enc.clear_buffer(&fb.variable_samples, 0, None);
        if copy_keys && fb.int64 {
            ctx.queue.write_buffer(&fb.uniforms, 0, bytes_of(uniforms));
            let bind = self.composite_bind_group();
            let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("copy sample keys"),
                timestamp_writes: None,
            });
            pass.set_pipeline(&self.pipelines.copy_sample_keys);
            pass.set_bind_group(0, &bind, &[]);
            let grid = fb.window;
            pass.dispatch_workgroups(grid[0].div_ceil(16), grid[1].div_ceil(16), 1);
        }
        ctx.queue.submit([enc.finish()]);
    }

    fn composite_bind_group(&self) -> wgpu::BindGroup {
        let fb = self.fb;
        let mut entries = vec![(0, &fb.uniforms), (8, &fb.samples)];
        if let Some(c) = &fb.sample_colour {
            entries.push((9, c));
        }
        entries.extend([
            (12, &fb.image),
            (24, &fb.depth_image),
            (25, &fb.variable_samples),
        ]);
        if fb.int64 {
            entries.push((26, &fb.sample_keys));
        }
        let entries = bind_entries(entries);
        self.ctx
            .device
            .create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("composite"),
                layout: &self.pipelines.composite_layout,
                entries: &entries,
            })
    }

    /// A variable pass's image (RGBA floats: the value premultiplied by
    /// coverage, and the coverage), read back.
    pub fn composite_variable(&self, uniforms: &FrameUniforms) -> Result<Vec<f32>, RenderError> {
        let ctx = self.ctx;
        let fb = self.fb;
        ctx.queue.write_buffer(&fb.uniforms, 0, bytes_of(uniforms));
        let bind = self.composite_bind_group();
        let res = fb.tile;
        let mut enc = ctx.device.create_command_encoder(&Default::default());
        {
            let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("composite variable"),
                timestamp_writes: None,
            });
            pass.set_pipeline(&self.pipelines.composite_variable);
            pass.set_bind_group(0, &bind, &[]);
            pass.dispatch_workgroups(res[0].div_ceil(8), res[1].div_ceil(8), 1);
        }
        enc.copy_buffer_to_buffer(&fb.image, 0, &fb.image_readback, 0, fb.pixels * 16);
        ctx.queue.submit([enc.finish()]);
        ctx.read_buffer_as::<f32>(&fb.image_readback)
    }

    /// The grid points the dice stage recorded (at most the capacity).
    pub fn captured(&self, count: u32) -> Result<Vec<CapturedPoint>, RenderError> {
        let Some(readback) = &self.fb.captured_readback else {
            return Ok(Vec::new());
        };
        let n = count.min(self.fb.capture_capacity) as usize;
        if n == 0 {
            return Ok(Vec::new());
        }
        let size = std::mem::size_of::<CapturedPoint>();
        let mut enc = self.ctx.device.create_command_encoder(&Default::default());
        enc.copy_buffer_to_buffer(&self.fb.captured, 0, readback, 0, (n * size) as u64);
        self.ctx.queue.submit([enc.finish()]);
        let bytes = self.ctx.read_buffer(readback)?;
        Ok(cast_slice(&bytes[..n * size]).to_vec())
    }

    /// The recorded pass times in milliseconds, in pass order.
    pub fn gpu_times(&self, passes: u32) -> Result<Option<Vec<f64>>, RenderError> {
        let Some((set, resolve, readback)) = &self.fb.queries else {
            return Ok(None);
        };
        let passes = passes.min(MAX_TIMED_PASSES);
        if passes == 0 {
            return Ok(Some(Vec::new()));
        }
        let mut enc = self.ctx.device.create_command_encoder(&Default::default());
        enc.resolve_query_set(set, 0..2 * passes, resolve, 0);
        enc.copy_buffer_to_buffer(resolve, 0, readback, 0, 16 * passes as u64);
        self.ctx.queue.submit([enc.finish()]);
        let bytes = self.ctx.read_buffer(readback)?;
        let stamps: &[u64] = cast_slice(&bytes[..16 * passes as usize]);
        let period = self.ctx.queue.get_timestamp_period() as f64;
        Ok(Some(
            stamps
                .chunks(2)
                .map(|p| p[1].saturating_sub(p[0]) as f64 * period * 1e-6)
                .collect(),
        ))
    }
}
