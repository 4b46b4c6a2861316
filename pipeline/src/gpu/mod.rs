//! The wgpu side: device setup, buffers, the megakernel and multipass drivers.

pub mod context;
pub mod frame;
pub mod layout;
pub mod pipelines;
pub mod shaders;
pub mod upload;
pub mod validate;

use crate::scene::{Camera, Scene};
use crate::{Exec, Image, RenderSettings, RenderStats};
use context::GpuContext;
use frame::{FrameBuffers, FrameRun, SceneBuffers};
use layout::{stat, Control};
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
}

/// A diced grid point, as the dice stage computed it (for accuracy tests).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridPoint {
    /// Index into `Scene::patches`.
    pub patch: u32,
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
}

/// Overflow re-runs after which a frame gives up.
const MAX_RERUNS: u32 = 12;

/// Owns the GPU device and the compiled pipelines; renders frames.
pub struct Renderer {
    ctx: GpuContext,
    pipelines: Vec<(Variant, Pipelines)>,
    frame: Option<FrameBuffers>,
    /// Queue capacity that the last frames needed, reused as the next start.
    capacity_hint: u32,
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
            capacity_hint: 0,
        })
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
        self.frame.as_ref().map(|f| &f.image)
    }

    /// The adapter's name and driver, for reports.
    pub fn adapter(&self) -> String {
        let i = &self.ctx.adapter_info;
        format!("{} ({:?}, {})", i.name, i.backend, i.driver_info)
    }

    pub fn prepare(&self, scene: &Scene) -> Result<PreparedScene, RenderError> {
        let data = upload::scene_data(scene)?;
        Ok(PreparedScene {
            buffers: SceneBuffers::new(&self.ctx, &data),
            camera: scene.camera.clone(),
            subdivision_patches: data.subdivision_patches,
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

    fn pipelines_index(&mut self, variant: Variant) -> usize {
        if let Some(i) = self.pipelines.iter().position(|(v, _)| *v == variant) {
            return i;
        }
        self.pipelines
            .push((variant, Pipelines::new(&self.ctx, variant)));
        self.pipelines.len() - 1
    }

    pub fn render_prepared(
        &mut self,
        scene: &PreparedScene,
        settings: &RenderSettings,
    ) -> Result<Frame, RenderError> {
        let n = scene.buffers.num_patches;
        let mut uniforms = upload::frame_uniforms(&scene.camera, settings, n)?;
        let mut variant = self.ctx.variant;
        if settings.force_depth_fallback {
            variant.int64 = false;
        }
        let pi = self.pipelines_index(variant);
        let num_workgroups = settings
            .workgroups
            .unwrap_or(if self.ctx.is_cpu() { 8 } else { 1024 })
            .max(1);
        let mut capacity = settings
            .queue_capacity
            .unwrap_or_else(|| {
                self.capacity_hint
                    .max((4 * n).next_power_of_two())
                    .max(1 << 14)
            })
            .max(2 * n)
            .max(64);
        let mut reruns = 0;
        loop {
            let fits = self.frame.as_ref().is_some_and(|f| {
                f.capacity == capacity
                    && f.resolution == scene.camera.resolution
                    && f.pixel_samples == scene.camera.pixel_samples
                    && f.num_workgroups == num_workgroups
                    && f.int64 == variant.int64
                    && f.capture_capacity == settings.capture_grid_points
            });
            if !fits {
                self.frame = None;
                self.frame = Some(FrameBuffers::new(
                    &self.ctx,
                    capacity,
                    scene.camera.resolution,
                    scene.camera.pixel_samples,
                    num_workgroups,
                    variant.int64,
                    settings.capture_grid_points,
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
            run.clear_samples();
            let raster_passes: &[u32] = if variant.int64 { &[0] } else { &[1, 2] };
            let mut passes = 0;
            let mut stage_wall_ms = 0.0;
            let mut result = None;
            for &raster_pass in raster_passes {
                uniforms.raster_pass = raster_pass;
                let (r, ms) = run.run_stages(settings.exec, &uniforms, &mut passes)?;
                stage_wall_ms += ms;
                let overflowed = r.overflowed;
                result = Some(r);
                if overflowed {
                    break;
                }
            }
            let result = result.expect("at least one raster pass runs");
            if result.overflowed {
                reruns += 1;
                if reruns > MAX_RERUNS {
                    return Err(RenderError::Device(format!(
                        "work queues still overflow at {capacity} items each after {MAX_RERUNS} re-runs"
                    )));
                }
                let needed = result.control.reserve.iter().copied().max().unwrap_or(0);
                capacity = (capacity.saturating_mul(2))
                    .max(needed.saturating_add(needed / 4).next_power_of_two());
                continue;
            }
            let (rgba, composite_wall_ms) = run.composite(&mut passes, settings.read_back_image)?;
            let gpu_ms = run.gpu_times(passes)?;
            let grid_points = run
                .captured(result.control.stats[stat::CAPTURED])?
                .into_iter()
                .map(|c| GridPoint {
                    patch: c.patch_index,
                    u: c.position[3],
                    v: c.normal[3],
                    position: [c.position[0], c.position[1], c.position[2]],
                    normal: [c.normal[0], c.normal[1], c.normal[2]],
                })
                .collect();
            self.capacity_hint = self.capacity_hint.max(capacity);
            let [w, h] = scene.camera.resolution;
            let mut stats = stats_from(&result.control, n, capacity);
            stats.slices = result.slices;
            stats.subdivision_patches = scene.subdivision_patches;
            stats.overflow_reruns = reruns;
            stats.stage_wall_ms = stage_wall_ms;
            stats.composite_wall_ms = composite_wall_ms;
            stats.wall_ms = stage_wall_ms + composite_wall_ms;
            match gpu_ms {
                Some(times) => {
                    stats.gpu_time_source = "timestamp queries";
                    stats.gpu_composite_ms = times.last().copied().unwrap_or(0.0);
                    stats.gpu_ms = times.iter().sum();
                }
                None => {
                    stats.gpu_time_source = "wall clock";
                    stats.gpu_composite_ms = composite_wall_ms;
                    stats.gpu_ms = stats.wall_ms;
                }
            }
            stats.adapter = self.adapter();
            stats.depth_path = if variant.int64 {
                "64-bit atomic min"
            } else {
                "two-pass 32-bit fallback"
            };
            stats.exec = match settings.exec {
                Exec::Megakernel => "megakernel",
                Exec::Multipass => "multipass",
            };
            return Ok(Frame {
                image: Image {
                    width: w,
                    height: h,
                    rgba,
                },
                stats,
                grid_points,
            });
        }
    }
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
        idle_steps: s(stat::IDLE),
        ..Default::default()
    }
}
