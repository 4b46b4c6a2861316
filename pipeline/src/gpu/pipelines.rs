//! Compute pipelines and their explicit bind group layouts, built once per
//! device.

use super::context::GpuContext;
use super::shaders::{source, ModuleKind, Variant};
use crate::settings::Exec;

/// How a binding is used, for the layout.
#[derive(Clone, Copy)]
enum Slot {
    Uniform,
    Read,
    ReadWrite,
}

fn layout(ctx: &GpuContext, label: &str, slots: &[(u32, Slot)]) -> wgpu::BindGroupLayout {
    let entries: Vec<wgpu::BindGroupLayoutEntry> = slots
        .iter()
        .map(|&(binding, slot)| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer {
                ty: match slot {
                    Slot::Uniform => wgpu::BufferBindingType::Uniform,
                    Slot::Read => wgpu::BufferBindingType::Storage { read_only: true },
                    Slot::ReadWrite => wgpu::BufferBindingType::Storage { read_only: false },
                },
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        })
        .collect();
    ctx.device
        .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some(label),
            entries: &entries,
        })
}

/// Binding 0, the frame's values: a storage buffer on a CPU adapter, where
/// lavapipe compiles a shader anew for every uniform buffer bound (see
/// `frame` in common.wgsl), a uniform buffer on a GPU.
fn frame_slot(variant: Variant) -> Slot {
    if variant.cpu_adapter {
        Slot::Read
    } else {
        Slot::Uniform
    }
}

/// Bindings of the stage modules: uniforms, scene, queues, samples, grid
/// capture (13), subdivision tables and points (19, 20), solid fragments
/// (21), trim segments (23), and binding 10 (+11) that differ between megakernel and multipass.
fn stage_slots(variant: Variant, extra: &[(u32, Slot)]) -> Vec<(u32, Slot)> {
    let int64 = variant.int64;
    let mut s = vec![
        (0, frame_slot(variant)),
        // patch records: the scene's, then those table splits write
        (1, Slot::ReadWrite),
        (2, Slot::Read),
        (3, Slot::Read),
        (4, Slot::Read),
        // the queues' payloads: split, dice 16, 8, 4
        (5, Slot::ReadWrite),
        (29, Slot::ReadWrite),
        (30, Slot::ReadWrite),
        (31, Slot::ReadWrite),
        (6, Slot::ReadWrite),
        (7, Slot::ReadWrite),
        (8, Slot::ReadWrite),
        (13, Slot::ReadWrite),
        // subdivision tables and ring points
        (19, Slot::Read),
        (20, Slot::ReadWrite),
        (21, Slot::ReadWrite),
        // trim loop segments
        (23, Slot::Read),
        // the variable passes' values
        (25, Slot::ReadWrite),
        // object instances: groups and instances (instance.wgsl)
        (27, Slot::Read),
        (28, Slot::Read),
    ];
    if !int64 {
        s.push((9, Slot::ReadWrite));
    } else {
        // the samples' keys the variable passes read
        s.push((26, Slot::Read));
    }
    if variant.rsl {
        // rsl_params, instances, texture table and texels, space matrices
        s.extend([14, 15, 16, 17, 18].map(|b| (b, Slot::Read)));
        // the paged textures' touched pages (texture.wgsl)
        s.push((32, Slot::ReadWrite));
    }
    s.extend_from_slice(extra);
    s
}

/// The stage pipelines of one executor (only the executor in use is built:
/// each holds the whole shading code, and compiling the other would double
/// the build time of a shader swap).
pub enum Stages {
    Megakernel {
        megakernel: wgpu::ComputePipeline,
        init: wgpu::ComputePipeline,
    },
    Multipass {
        init: wgpu::ComputePipeline,
        prepare: wgpu::ComputePipeline,
        split_level: wgpu::ComputePipeline,
        /// dice16, dice8, dice4
        dice_level: [wgpu::ComputePipeline; 3],
    },
}

pub struct Pipelines {
    /// Built with the RSL shading chunk (binds the shading buffers).
    pub rsl: bool,
    pub mega_layout: wgpu::BindGroupLayout,
    /// `prepare`'s layout: writes the indirect arguments (binding 11).
    pub multi_layout: wgpu::BindGroupLayout,
    /// The level dispatches' layout: without binding 11, which they read as
    /// their indirect arguments and so may not bind.
    pub level_layout: wgpu::BindGroupLayout,
    pub composite_layout: wgpu::BindGroupLayout,
    pub stages: Stages,
    pub composite: wgpu::ComputePipeline,
    /// A variable pass's image, and (64-bit path) the copy of the samples'
    /// keys the variable passes read (composite.wgsl).
    pub composite_variable: wgpu::ComputePipeline,
    pub copy_sample_keys: wgpu::ComputePipeline,
    /// The solid resolve and its layout, for scenes with solids.
    pub solid: Option<(wgpu::BindGroupLayout, wgpu::ComputePipeline)>,
}

impl Pipelines {
    /// `rsl` is the shading chunk used when `variant.rsl` is set.
    pub fn new(ctx: &GpuContext, variant: Variant, rsl: &str, exec: Exec) -> Pipelines {
        let int64 = variant.int64;
        let mega_layout = layout(
            ctx,
            "megakernel",
            &stage_slots(variant, &[(10, Slot::ReadWrite)]),
        );
        let multi_layout = layout(
            ctx,
            "multipass",
            &stage_slots(variant, &[(10, Slot::ReadWrite), (11, Slot::ReadWrite)]),
        );
        let level_layout = layout(
            ctx,
            "levels",
            &stage_slots(variant, &[(10, Slot::ReadWrite)]),
        );
        let mut composite_slots = vec![(0, frame_slot(variant)), (8, Slot::Read)];
        if !int64 {
            composite_slots.push((9, Slot::Read));
        }
        composite_slots.extend([
            (12, Slot::ReadWrite),
            (24, Slot::ReadWrite),
            (25, Slot::Read),
        ]);
        if int64 {
            composite_slots.push((26, Slot::ReadWrite));
        }
        let composite_layout = layout(ctx, "composite", &composite_slots);

        let module = |kind: ModuleKind| {
            ctx.device
                .create_shader_module(wgpu::ShaderModuleDescriptor {
                    label: Some(&format!("{kind:?}")),
                    source: wgpu::ShaderSource::Wgsl(source(kind, variant, rsl).into()),
                })
        };
        let pipeline = |m: &wgpu::ShaderModule, bgl: &wgpu::BindGroupLayout, entry: &str| {
            let pl = ctx
                .device
                .create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                    label: Some(entry),
                    bind_group_layouts: &[Some(bgl)],
                    immediate_size: 0,
                });
            ctx.device
                .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some(entry),
                    layout: Some(&pl),
                    module: m,
                    entry_point: Some(entry),
                    compilation_options: Default::default(),
                    cache: ctx.pipeline_cache.as_ref(),
                })
        };
        let stages = match exec {
            // `Auto` is resolved by the renderer before it gets here.
            Exec::Megakernel | Exec::Auto => {
                let mega = module(ModuleKind::Megakernel);
                Stages::Megakernel {
                    megakernel: pipeline(&mega, &mega_layout, "megakernel"),
                    init: pipeline(&mega, &mega_layout, "init_frame"),
                }
            }
            Exec::Multipass => {
                let multi = module(ModuleKind::Multipass);
                Stages::Multipass {
                    init: pipeline(&multi, &multi_layout, "init_frame"),
                    prepare: pipeline(&multi, &multi_layout, "prepare"),
                    split_level: pipeline(&multi, &level_layout, "split_level"),
                    dice_level: [
                        pipeline(&multi, &level_layout, "dice16_level"),
                        pipeline(&multi, &level_layout, "dice8_level"),
                        pipeline(&multi, &level_layout, "dice4_level"),
                    ],
                }
            }
        };
        let comp = module(ModuleKind::Composite);
        let solid = variant.kinds.solids.then(|| {
            let mut slots = vec![
                (0, frame_slot(variant)),
                (7, Slot::ReadWrite),
                (8, Slot::ReadWrite),
            ];
            if !int64 {
                slots.push((9, Slot::ReadWrite));
            }
            slots.extend([(21, Slot::ReadWrite), (22, Slot::Read)]);
            let bgl = layout(ctx, "solids", &slots);
            let p = pipeline(&module(ModuleKind::Solid), &bgl, "resolve_solids");
            (bgl, p)
        });
        Pipelines {
            solid,
            rsl: variant.rsl,
            stages,
            composite: pipeline(&comp, &composite_layout, "composite"),
            composite_variable: pipeline(&comp, &composite_layout, "composite_variable"),
            copy_sample_keys: pipeline(&comp, &composite_layout, "copy_sample_keys"),
            mega_layout,
            multi_layout,
            level_layout,
            composite_layout,
        }
    }
}
