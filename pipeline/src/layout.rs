//! Rust mirrors of the GPU structs in `shaders/common.wgsl`. A test checks
//! every field offset and size against the layout naga computes.

use bytemuck::{Pod, Zeroable};

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct FrameUniforms {
    pub screen_scale: [f32; 2],
    pub screen_offset: [f32; 2],
    pub resolution: [u32; 2],
    pub pixel_samples: [u32; 2],
    pub clipping: [f32; 2],
    pub filter_width: [f32; 2],
    pub perspective: u32,
    pub projection_scale: f32,
    pub cull_margin: f32,
    pub hole_factor: f32,
    pub eye_splits: u32,
    pub bound_formula: u32,
    pub single_dice_size: u32,
    pub queue_capacity: u32,
    pub num_patches: u32,
    pub raster_pass: u32,
    pub num_workgroups: u32,
    pub filter_kind: u32,
    pub capture_capacity: u32,
    pub aov: u32,
    pub named_spaces: u32,
    pub named_space_count: u32,
    pub patch_base: u32,
    pub patch_capacity: u32,
    pub point_base: u32,
    pub point_capacity: u32,
    pub subdiv_convert: u32,
    /// Fragments the solid fragment pool holds (`solid.wgsl`).
    pub solid_capacity: u32,
    /// 1: sample positions jittered in their cells; 0: at their centres.
    pub jitter: u32,
    /// 1: the composite stage also writes each pixel's depth.
    pub write_depth: u32,
    /// The variable pass's `OutputVariable` (`VAR_*`); 0 in other passes.
    pub variable: u32,
    /// `VAR_SHADER` passes: the hash of the output parameter's name.
    pub variable_name: u32,
    /// The bucket being rendered: its pixels (origin, size) and the window
    /// of samples its buffers hold (origin, size, in samples).
    pub tile_origin: [u32; 2],
    pub tile_size: [u32; 2],
    pub window_origin: [u32; 2],
    pub window_size: [u32; 2],
    /// The batch's first scene record (`gpu::batches`); 0: one batch.
    pub record_offset: u32,
    /// The batch's first ring point and its records (`init_frame` rebases
    /// their rings to the point pool's front); 0 and all: one batch.
    pub point_offset: u32,
    pub batch_records: u32,
    pub pad_end: [u32; 3],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct CapturedPoint {
    pub position: [f32; 4],
    pub normal: [f32; 4],
    pub patch_index: u32,
    /// Subdivision patches: the base face (`Patch.source`); else `u32::MAX`.
    pub source: u32,
    pub pad: [u32; 2],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct GpuPatch {
    pub cp: [[f32; 4]; 16],
    pub uv: [f32; 4],
    pub st: [[f32; 4]; 2],
    /// Colour (Cs) at the corners u0 v0, u1 v0, u0 v1, u1 v1 (w unused).
    pub cs: [[f32; 4]; 4],
    pub attributes: u32,
    pub kind: u32,
    /// Subdivision patches: the base (level-1) face they come from; else
    /// [`NO_SOURCE`].
    pub source: u32,
    /// Table patches: quarter turns from the patch's own (s, t) to its
    /// (u, v) box, its ring's first point and its configuration.
    pub rotation: u32,
    pub ring: u32,
    pub config: u32,
    /// `PATCH_FLAG_*` bits.
    pub flags: u32,
    /// Primitive variables bound to shader parameters: 1 + the word of
    /// `rsl_params` where the patch's bindings start; 0 for none.
    pub primvars: u32,
}

/// `Patch.kind` ids (common.wgsl's `PATCH_*`).
pub const PATCH_BEZIER: u32 = 0;
/// A regular subdivision face as its exact Bezier patch.
pub const PATCH_SUBDIV_BEZIER: u32 = 1;
/// Table patches (split and diced through `subdiv.wgsl`'s tables).
pub const PATCH_TABLE_REGULAR: u32 = 2;
pub const PATCH_TABLE_IRREGULAR: u32 = 3;
pub const PATCH_TABLE_BORDER: u32 = 4;
/// A quadric evaluated analytically (`quadric.wgsl`): `cp[0..3]` hold the
/// rows of its object-to-camera matrix, `cp[3]` and `cp[4].xyz` its shape
/// numbers, `cp[4].w` thetamax in radians, `config` its `QUADRIC_*` shape.
pub const PATCH_QUADRIC: u32 = 5;
/// A Bezier patch of any degree through the table path
/// ([`crate::bezier_net`]).
pub const PATCH_TABLE_BEZIER: u32 = 6;
/// `Patch.source` of a patch not made from a subdivision mesh.
pub const NO_SOURCE: u32 = u32::MAX;

#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct GpuMaterial {
    pub color: [f32; 4],
    pub opacity: [f32; 4],
    pub specular: [f32; 4],
    pub coefficients: [f32; 4],
    pub surface: u32,
    pub light_start: u32,
    pub light_count: u32,
    /// `MATERIAL_*` bits.
    pub flags: u32,
    pub surface_instance: u32,
    pub displacement_instance: u32,
    pub object_space: u32,
    pub displacement_bound: f32,
    /// The solid leaf (`crate::solid::material_word`; 0: none).
    pub solid: u32,
    /// Trim loops: 1 + the set's header in `trim_data` (`gpu::trim_pack`;
    /// 0: none), and `TRIM_KEEP_OUTSIDE`.
    pub trim: u32,
    pub trim_flags: u32,
    /// The RSL atmosphere (volume) instance run after the surface
    /// (`INSTANCE_NONE`: none).
    pub atmosphere_instance: u32,
    /// Word offset in `rsl_params` of the `attribute()` table.
    pub lookups: u32,
    /// To WGSL's size of the struct (a multiple of its 16-byte alignment).
    pub pad: [u32; 3],
}

/// The packed sample colour of a matte surface: an rgb9e5 exponent of 31,
/// which colours never have (the composite stage reads it as nothing).
pub const MATTE_COLOUR: u32 = u32::MAX;

/// `FrameUniforms::raster_pass` of the variable passes (after the frame:
/// the visible surface's output variable per sample).
pub const RASTER_VARIABLE: u32 = 3;

/// `GpuMaterial::trim_flags` bit: the outside of the loops is kept.
pub const TRIM_KEEP_OUTSIDE: u32 = 1 << 31;

/// `ShaderInstanceRecord` of rsl_glue.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct GpuShaderInstance {
    pub code: u32,
    pub params: u32,
    pub space: u32,
    pub categories: u32,
    pub category_count: u32,
    pub kind: u32,
    pub pad: [u32; 2],
}

/// `GpuPatch::flags`: the patch has shading normals at its corners, in
/// the `w` of `cp[0..12]` (common.wgsl's `PATCH_FLAG_NORMALS`).
pub const PATCH_FLAG_NORMALS: u32 = 1;
/// `GpuPatch::flags`: a rational patch, its control points' weights in the
/// `w` of `cp` (common.wgsl's `PATCH_FLAG_RATIONAL`); never with normals.
pub const PATCH_FLAG_RATIONAL: u32 = 2;
/// `GpuPatch::flags` bits `PATCH_CHANNELS_SHIFT..+3`: a table patch's
/// primitive-variable channels, each a ring of values behind its ring of
/// points (vertex-class variables refined with it; common.wgsl's
/// `PATCH_CHANNELS_*`).
pub const PATCH_CHANNELS_SHIFT: u32 = 8;
pub const PATCH_CHANNELS_MASK: u32 = 7;
/// The most channels a table patch carries.
pub const MAX_PRIMVAR_CHANNELS: u32 = 4;

/// `GpuMaterial::flags`: `ShadingInterpolation "constant"` (common.wgsl's
/// `MATERIAL_CONSTANT_SHADING`).
pub const MATERIAL_CONSTANT_SHADING: u32 = 1;
/// `Matte`: the surface occludes but adds no colour or alpha.
pub const MATERIAL_MATTE: u32 = 2;

/// No RSL instance (rsl_glue.wgsl's `INSTANCE_NONE`).
pub const INSTANCE_NONE: u32 = u32::MAX;

/// Fixed slots of the space matrices (rsl_glue.wgsl's `SPACE_*`); object,
/// shader and named spaces follow.
pub const SPACE_WORLD: u32 = 0;
pub const SPACE_SCREEN: u32 = 1;
pub const SPACE_NDC: u32 = 2;
pub const SPACE_RASTER: u32 = 3;
pub const FIXED_SPACES: u32 = 4;

#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct GpuLight {
    pub color: [f32; 4],
    pub position: [f32; 4],
    pub direction: [f32; 4],
    pub kind: u32,
    pub instance: u32,
    pub pad: [u32; 2],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct WorkItem {
    pub patch_index: u32,
    pub info: u32,
    pub u0: f32,
    pub u1: f32,
    pub v0: f32,
    pub v1: f32,
}

impl WorkItem {
    /// A split-queue item over the whole of record (or virtual index) `i`.
    pub fn whole(i: u32) -> WorkItem {
        WorkItem {
            patch_index: i,
            info: 0,
            u0: 0.0,
            u1: 1.0,
            v0: 0.0,
            v1: 1.0,
        }
    }
}

/// A work item's `patch_index` naming an object instance's record
/// (instance.wgsl): group in bits 24..30, instance * records + record in
/// bits 0..23.
pub const VIRTUAL_PATCH: u32 = 0x8000_0000;
pub const VIRTUAL_GROUP_SHIFT: u32 = 24;
pub const VIRTUAL_LOCAL_MASK: u32 = 0x00ff_ffff;

/// Instances of one prototype's run of records (instance.wgsl).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Pod, Zeroable)]
pub struct GpuInstanceGroup {
    pub first_record: u32,
    pub records: u32,
    pub first_instance: u32,
    pub attr_min: u32,
}

/// One object instance: the rows of its affine map from the prototype's
/// camera space, and its first attributes entry (instance.wgsl).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct GpuObjectInstance {
    pub rows: [[f32; 4]; 3],
    pub attributes: u32,
    pub pad: [u32; 3],
}

pub const NUM_QUEUES: usize = 4;
pub const NUM_STATS: usize = 23;

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Control {
    pub reserve: [u32; NUM_QUEUES],
    pub claim: [u32; NUM_QUEUES],
    pub outstanding: u32,
    pub failure: u32,
    pub dropped: u32,
    /// Patch records and ring points the frame's splits allocated (they
    /// count on past the pools' capacity, which tells the re-run its size).
    pub patch_alloc: u32,
    pub point_alloc: u32,
    /// Solid fragments the frame's samples pushed (on past the pool's
    /// capacity, like the pools).
    pub solid_alloc: u32,
    /// RSL loops cut at the device's loop budget: the largest
    /// `(instance << 12 | loop) + 1` ([`decode_loop_cut`]), and the
    /// shading points cut.
    pub loop_cut: u32,
    pub loop_cuts: u32,
    pub stats: [u32; NUM_STATS],
}

/// The shader instance and the loop (its index in the shader's manifest
/// `loops`) of a `Control::loop_cut`; `None` for 0 (no cut).
pub fn decode_loop_cut(word: u32) -> Option<(u32, u32)> {
    let w = word.checked_sub(1)?;
    Some((w >> 12, w & 0xfff))
}

/// `Control.failure` bit: a queue ran out of capacity.
pub const FAIL_QUEUE_OVERFLOW: u32 = 1;
/// `Control.failure` bit: the solid fragment pool ran out (the frame
/// finishes and is re-run with a larger pool).
pub const FAIL_SOLID_OVERFLOW: u32 = 2;

/// Indices into `Control.stats` (common.wgsl's `ST_*`).
pub mod stat {
    pub const BOUNDS: usize = 0;
    pub const SPLITS: usize = 1;
    pub const CULLED: usize = 2;
    pub const EYE_DROPS: usize = 3;
    pub const GRIDS: usize = 4;
    pub const MICROPOLYS: usize = 7;
    pub const CLAMPED: usize = 8;
    pub const HIST: usize = 9;
    pub const ITERATIONS: usize = 13;
    pub const IDLE: usize = 14;
    pub const CAPTURED: usize = 15;
    pub const DISPLACEMENT_OVER_BOUND: usize = 16;
    pub const TABLE_SPLITS: usize = 17;
    pub const TABLE_TO_BEZIER: usize = 18;
    pub const TABLE_GRIDS: usize = 19;
    pub const DICED_MICROPOLYS: usize = 20;
    /// Samples whose solid fragments resolved (`solid.wgsl`), and those
    /// with more fragments than the resolve keeps (the farthest dropped).
    pub const SOLID_SAMPLES: usize = 21;
    pub const SOLID_CROWDED: usize = 22;
}

/// `Material.surface` ids (common.wgsl's `SURFACE_*`).
pub const SURFACE_PLASTIC: u32 = 0;
pub const SURFACE_MATTE: u32 = 1;
pub const SURFACE_CONSTANT: u32 = 2;
pub const SURFACE_DEFAULT: u32 = 3;

/// `Light.kind` ids (common.wgsl's `LIGHT_*`).
pub const LIGHT_AMBIENT: u32 = 0;
pub const LIGHT_DISTANT: u32 = 1;
pub const LIGHT_POINT: u32 = 2;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gpu::shaders::{ModuleKind, Variant};
    use crate::gpu::validate::validate;
    use std::mem::{offset_of, size_of};

    /// (size, [(member name, offset)]) of a struct as naga lays it out.
    fn naga_layout(module: &naga::Module, name: &str) -> (u32, Vec<(String, u32)>) {
        let mut layouter = naga::proc::Layouter::default();
        layouter.update(module.to_ctx()).unwrap();
        for (handle, ty) in module.types.iter() {
            if ty.name.as_deref() == Some(name) {
                if let naga::TypeInner::Struct { members, span } = &ty.inner {
                    let fields = members
                        .iter()
                        .map(|m| (m.name.clone().unwrap_or_default(), m.offset))
                        .collect();
                    assert_eq!(layouter[handle].size, *span);
                    return (*span, fields);
                }
            }
        }
        panic!("struct {name} not found in the WGSL");
    }

    macro_rules! check {
        ($module:expr, $rust:ty, $wgsl:literal, [$($field:ident),* $(,)?]) => {{
            let (size, fields) = naga_layout($module, $wgsl);
            assert_eq!(size as usize, size_of::<$rust>(), "size of {}", $wgsl);
            let rust: Vec<(String, u32)> = vec![$((stringify!($field).to_string(), offset_of!($rust, $field) as u32)),*];
            let wgsl: Vec<(String, u32)> = fields.into_iter().filter(|(n, _)| !n.starts_with("pad")).collect();
            assert_eq!(rust, wgsl, "fields of {}", $wgsl);
        }};
    }

    #[test]
    fn rust_mirrors_match_naga_layouts() {
        let module = validate(ModuleKind::Megakernel, Variant::default()).unwrap();
        let m = &module;
        check!(
            m,
            FrameUniforms,
            "FrameUniforms",
            [
                screen_scale,
                screen_offset,
                resolution,
                pixel_samples,
                clipping,
                filter_width,
                perspective,
                projection_scale,
                cull_margin,
                hole_factor,
                eye_splits,
                bound_formula,
                single_dice_size,
                queue_capacity,
                num_patches,
                raster_pass,
                num_workgroups,
                filter_kind,
                capture_capacity,
                aov,
                named_spaces,
                named_space_count,
                patch_base,
                patch_capacity,
                point_base,
                point_capacity,
                subdiv_convert,
                solid_capacity,
                jitter,
                write_depth,
                variable,
                variable_name,
                tile_origin,
                tile_size,
                window_origin,
                window_size,
                record_offset,
                point_offset,
                batch_records,
            ]
        );
        check!(
            m,
            GpuPatch,
            "Patch",
            [cp, uv, st, cs, attributes, kind, source, rotation, ring, config, flags, primvars]
        );
        check!(
            m,
            CapturedPoint,
            "CapturedPoint",
            [position, normal, patch_index, source]
        );
        check!(
            m,
            GpuMaterial,
            "Material",
            [
                color,
                opacity,
                specular,
                coefficients,
                surface,
                light_start,
                light_count,
                flags,
                surface_instance,
                displacement_instance,
                object_space,
                displacement_bound,
                solid,
                trim,
                trim_flags,
                atmosphere_instance,
                lookups
            ]
        );
        check!(
            m,
            GpuLight,
            "Light",
            [color, position, direction, kind, instance]
        );
        check!(m, WorkItem, "WorkItem", [patch_index, info, u0, u1, v0, v1]);
        check!(
            m,
            GpuInstanceGroup,
            "InstanceGroup",
            [first_record, records, first_instance, attr_min]
        );
        check!(m, GpuObjectInstance, "ObjectInstance", [rows, attributes]);
        check!(
            m,
            Control,
            "Control",
            [
                reserve,
                claim,
                outstanding,
                failure,
                dropped,
                patch_alloc,
                point_alloc,
                solid_alloc,
                loop_cut,
                loop_cuts,
                stats
            ]
        );
        // The shader-instance record lives in rsl_glue.wgsl: the RSL variant.
        let rsl = validate(
            ModuleKind::Megakernel,
            Variant {
                rsl: true,
                ..Variant::default()
            },
        )
        .unwrap();
        check!(
            &rsl,
            GpuShaderInstance,
            "ShaderInstanceRecord",
            [code, params, space, categories, category_count, kind]
        );
    }

    /// The u32 value of WGSL constant `name`, if the module has it.
    fn wgsl_u32(module: &naga::Module, name: &str) -> Option<u32> {
        let (_, c) = module
            .constants
            .iter()
            .find(|(_, c)| c.name.as_deref() == Some(name))?;
        match module.global_expressions[c.init] {
            naga::Expression::Literal(naga::Literal::U32(v)) => Some(v),
            _ => None,
        }
    }

    /// The ids and flag bits the WGSL and the Rust side must agree on.
    #[test]
    fn rust_constants_match_the_wgsl() {
        use crate::quadric::*;
        let module = validate(ModuleKind::Megakernel, Variant::default()).unwrap();
        let pairs = [
            ("PATCH_BEZIER", PATCH_BEZIER),
            ("PATCH_SUBDIV_BEZIER", PATCH_SUBDIV_BEZIER),
            ("PATCH_TABLE_REGULAR", PATCH_TABLE_REGULAR),
            ("PATCH_TABLE_IRREGULAR", PATCH_TABLE_IRREGULAR),
            ("PATCH_TABLE_BORDER", PATCH_TABLE_BORDER),
            ("PATCH_QUADRIC", PATCH_QUADRIC),
            ("PATCH_TABLE_BEZIER", PATCH_TABLE_BEZIER),
            ("PATCH_FLAG_NORMALS", PATCH_FLAG_NORMALS),
            ("PATCH_FLAG_RATIONAL", PATCH_FLAG_RATIONAL),
            ("PATCH_CHANNELS_SHIFT", PATCH_CHANNELS_SHIFT),
            ("PATCH_CHANNELS_MASK", PATCH_CHANNELS_MASK),
            ("MAX_PRIMVAR_CHANNELS", MAX_PRIMVAR_CHANNELS),
            ("MATERIAL_CONSTANT_SHADING", MATERIAL_CONSTANT_SHADING),
            ("MATERIAL_MATTE", MATERIAL_MATTE),
            ("MATTE_COLOUR", MATTE_COLOUR),
            ("FAIL_QUEUE_OVERFLOW", FAIL_QUEUE_OVERFLOW),
            ("FAIL_SOLID_OVERFLOW", FAIL_SOLID_OVERFLOW),
            ("SOLID_INWARD", crate::solid::SOLID_INWARD),
            ("SOLID_ID_MASK", crate::solid::SOLID_ID_MASK),
            ("TRIM_KEEP_OUTSIDE", TRIM_KEEP_OUTSIDE),
            ("QUADRIC_SPHERE", QUADRIC_SPHERE),
            ("QUADRIC_CONE", QUADRIC_CONE),
            ("QUADRIC_CYLINDER", QUADRIC_CYLINDER),
            ("QUADRIC_HYPERBOLOID", QUADRIC_HYPERBOLOID),
            ("QUADRIC_PARABOLOID", QUADRIC_PARABOLOID),
            ("QUADRIC_DISK", QUADRIC_DISK),
            ("QUADRIC_TORUS", QUADRIC_TORUS),
            ("RASTER_VARIABLE", RASTER_VARIABLE),
            ("VIRTUAL_PATCH", VIRTUAL_PATCH),
            ("VIRTUAL_GROUP_SHIFT", VIRTUAL_GROUP_SHIFT),
            ("VIRTUAL_LOCAL_MASK", VIRTUAL_LOCAL_MASK),
            ("VAR_P", crate::OutputVariable::P.code()),
            ("VAR_N", crate::OutputVariable::N.code()),
            ("VAR_NG", crate::OutputVariable::Ng.code()),
            ("VAR_CI", crate::OutputVariable::Ci.code()),
            ("VAR_OI", crate::OutputVariable::Oi.code()),
            ("VAR_CS", crate::OutputVariable::Cs.code()),
            ("VAR_OS", crate::OutputVariable::Os.code()),
            ("VAR_S", crate::OutputVariable::S.code()),
            ("VAR_T", crate::OutputVariable::T.code()),
            ("VAR_U", crate::OutputVariable::U.code()),
            ("VAR_V", crate::OutputVariable::V.code()),
            (
                "VAR_SHADER",
                crate::OutputVariable::Shader {
                    name: 0,
                    components: 1,
                }
                .code(),
            ),
        ];
        for (name, rust) in pairs {
            assert_eq!(wgsl_u32(&module, name), Some(rust), "{name}");
        }
    }
}
