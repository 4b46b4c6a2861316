// Shared declarations of the Reyes stages: the frame uniforms, the GPU
// structs (mirrored in pipeline/src/gpu/layout.rs, checked against naga by a
// test), the bindings, and small helpers.

const Q_SPLIT: u32 = 0u;
const Q_DICE16: u32 = 1u;
const Q_DICE8: u32 = 2u;
const Q_DICE4: u32 = 3u;
const NUM_QUEUES: u32 = 4u;
const WG_SIZE: u32 = 256u;

// Failure bits in Control.failure: a queue or a patch/point pool ran out of
// capacity (the frame is re-run with larger ones).
const FAIL_QUEUE_OVERFLOW: u32 = 1u;
// The solid fragment pool ran out (sample.wgsl; the frame is re-run with
// a larger one).
const FAIL_SOLID_OVERFLOW: u32 = 2u;

// Counters in Control.stats.
const ST_BOUNDS: u32 = 0u;
const ST_SPLITS: u32 = 1u;
const ST_CULLED: u32 = 2u;
const ST_EYE_DROPS: u32 = 3u;
const ST_GRIDS: u32 = 4u; // 4, 5, 6: dice 16, 8, 4
const ST_MICROPOLYS: u32 = 7u;
const ST_CLAMPED: u32 = 8u;
const ST_HIST: u32 = 9u; // 9..12
const ST_ITERATIONS: u32 = 13u;
const ST_IDLE: u32 = 14u;
const ST_CAPTURED: u32 = 15u;
const ST_DISPLACEMENT_OVER_BOUND: u32 = 16u;
const ST_TABLE_SPLITS: u32 = 17u;
const ST_TABLE_TO_BEZIER: u32 = 18u;
const ST_TABLE_GRIDS: u32 = 19u;
// micropolygons of the diced grids, (nu - 1)(nv - 1) each
const ST_DICED_MICROPOLYS: u32 = 20u;
// samples whose solid fragments were resolved, and those with more than
// the resolve keeps (solid.wgsl)
const ST_SOLID_SAMPLES: u32 = 21u;
const ST_SOLID_CROWDED: u32 = 22u;
const NUM_STATS: u32 = 23u;

struct FrameUniforms {
    // raster.xy = screen.xy * screen_scale + screen_offset
    screen_scale: vec2<f32>,
    screen_offset: vec2<f32>,
    resolution: vec2<u32>,
    pixel_samples: vec2<u32>,
    // near, far (camera-space z)
    clipping: vec2<f32>,
    filter_width: vec2<f32>,
    // 1: perspective, 0: orthographic
    perspective: u32,
    // 1 / tan(fov / 2) for perspective, 1 for orthographic
    projection_scale: f32,
    cull_margin: f32,
    hole_factor: f32,
    eye_splits: u32,
    // 0: bounding box (thesis), 1: edge length
    bound_formula: u32,
    single_dice_size: u32,
    queue_capacity: u32,
    num_patches: u32,
    // 0: 64-bit depth+colour, 1: fallback depth pass, 2: fallback colour
    // pass, 3 (RASTER_VARIABLE): a variable pass
    raster_pass: u32,
    num_workgroups: u32,
    // 0 box, 1 gaussian, 2 triangle, 3 catmull-rom, 4 sinc
    filter_kind: u32,
    // grid points to record into `captured` (tests); 0: off
    capture_capacity: u32,
    // what the image shows: AOV_* below
    aov: u32,
    // named coordinate systems: word offset in rsl_params of (hash, matrix
    // index) pairs, and their count
    named_spaces: u32,
    named_space_count: u32,
    // the patch records: the scene's come first (`patch_base` of them),
    // splits of table patches allocate the rest up to `patch_capacity`;
    // the same for the ring points of table patches
    patch_base: u32,
    patch_capacity: u32,
    point_base: u32,
    point_capacity: u32,
    // 1: a split's regular children become Bezier patches ("All"); 0: they
    // keep their parent's kind ("Init All", "Only Border")
    subdiv_convert: u32,
    // fragments the solid fragment pool holds (sample.wgsl, solid.wgsl)
    solid_capacity: u32,
    // 1: sample positions jittered in their cells (Hider "jitter"), 0: centres
    jitter: u32,
    // 1: the composite stage also writes each pixel's depth (composite.wgsl)
    write_depth: u32,
    // the variable pass's output variable (VAR_* below); 0 in other passes
    variable: u32,
    // VAR_SHADER: the hash of the shader output parameter's name
    variable_name: u32,
    // The bucket (tile) being rendered: its pixels (origin, size), and the
    // window of samples its buffers hold (origin, size, in samples): the
    // tile widened by the filter's reach. One bucket: the whole image.
    tile_origin: vec2<u32>,
    tile_size: vec2<u32>,
    window_origin: vec2<u32>,
    window_size: vec2<u32>,
    // The batch's first scene record: scene records come in batches
    // (gpu/batches.rs), record 0 of the patch buffer being this one
    // (seeds and captures use scene-wide indices). 0: one batch.
    record_offset: u32,
    // The batch's first ring point and its records: init_frame rebases the
    // records' rings to the point pool's front. 0 and all: one batch.
    point_offset: u32,
    batch_records: u32,
    pad_end0: u32,
    pad_end1: u32,
    pad_end2: u32,
}

// The samples the buffers hold (the bucket's window).
fn sample_count() -> u32 {
    return frame.window_size.x * frame.window_size.y;
}

// Where global sample (gx, gy), inside the window, is kept.
fn window_index(gx: u32, gy: u32) -> u32 {
    return (gy - frame.window_origin.y) * frame.window_size.x + (gx - frame.window_origin.x);
}

// A float's bits in an order unsigned comparison keeps (for atomicMax),
// never 0 (the empty word); `from_ordered_bits` undoes it (0 reads as 0).
fn ordered_bits(x: f32) -> u32 {
    let b = bitcast<u32>(x);
    // (only a negative NaN maps to 0: it becomes 1, another NaN)
    return max(select(b | 0x80000000u, ~b, (b & 0x80000000u) != 0u), 1u);
}

fn from_ordered_bits(w: u32) -> f32 {
    if w == 0u {
        return 0.0;
    }
    return bitcast<f32>(select(~w, w & 0x7fffffffu, (w & 0x80000000u) != 0u));
}

// raster_pass of the variable passes: after the frame, each sample whose
// kept surface this is records the output variable `frame.variable`
const RASTER_VARIABLE: u32 = 3u;
const VAR_P: u32 = 1u;
const VAR_N: u32 = 2u;
const VAR_NG: u32 = 3u;
const VAR_CI: u32 = 4u;
const VAR_OI: u32 = 5u;
const VAR_CS: u32 = 6u;
const VAR_OS: u32 = 7u;
const VAR_S: u32 = 8u;
const VAR_T: u32 = 9u;
const VAR_U: u32 = 10u;
const VAR_V: u32 = 11u;
// an output parameter of the surface shader (FrameUniforms.variable_name)
const VAR_SHADER: u32 = 12u;

// Debug views (`--aov`): the shaded image, or false colours per grid.
const AOV_SHADED: u32 = 0u;
const AOV_DICE_SIZE: u32 = 1u;
const AOV_MICROPOLYGON_SIZE: u32 = 2u;
const AOV_PATCH_KIND: u32 = 3u;

// A diced grid point as the dice stage computed it (for accuracy tests).
struct CapturedPoint {
    // xyz: camera-space position, w: the patch's u
    position: vec4<f32>,
    // xyz: unnormalized normal, w: the patch's v (subdivision patches: u
    // and v of their base face)
    normal: vec4<f32>,
    patch_index: u32,
    // subdivision patches: the base face; else NO_SOURCE
    source: u32,
    pad1: u32,
    pad2: u32,
}

// Cs at (u, v) of a patch's own parameters: bilinear in its corner
// colours `cs` (Patch.cs; only they are read, not the whole record).
fn patch_color(cs: array<vec4<f32>, 4>, u: f32, v: f32) -> vec3<f32> {
    return mix(mix(cs[0].rgb, cs[1].rgb, u), mix(cs[2].rgb, cs[3].rgb, u), v);
}

struct Patch {
    // 16 control points in camera space, u fastest; with PATCH_FLAG_NORMALS
    // the w of cp[3k .. 3k + 2] is the shading normal at corner k (u0 v0,
    // u1 v0, u0 v1, u1 v1), else w is unused
    cp: array<vec4<f32>, 16>,
    // the patch's (u0, u1, v0, v1) within its primitive
    uv: vec4<f32>,
    // texture coordinates (s, t) at the corners: st[0] = (u0 v0, u1 v0),
    // st[1] = (u0 v1, u1 v1) of the patch's own (u, v)
    st: array<vec4<f32>, 2>,
    // colour (Cs) at the corners u0 v0, u1 v0, u0 v1, u1 v1 (w unused):
    // the primitive's varying Cs, else the attributes' Color
    cs: array<vec4<f32>, 4>,
    attributes: u32,
    // PATCH_* below: what the patch is (and the patch-kind view's colour)
    kind: u32,
    // subdivision patches: the base face they come from; else NO_SOURCE
    source: u32,
    // table patches (subdiv.wgsl): quarter turns from the patch's own
    // (s, t) to its uv box, the first point of its ring in subdiv_points,
    // its configuration's header in subdiv_tables; `cp` is unused
    rotation: u32,
    ring: u32,
    config: u32,
    // PATCH_FLAG_* bits
    flags: u32,
    // primitive variables bound to shader parameters: 1 + the word in
    // rsl_params where the patch's bindings start (rsl_glue.wgsl's
    // rsl_primvar); 0 for none
    primvars: u32,
}

// the patch has shading normals at its corners (see `cp`)
const PATCH_FLAG_NORMALS: u32 = 1u;
// a rational patch: the control points' weights are their w (see `cp`)
const PATCH_FLAG_RATIONAL: u32 = 2u;
// a table patch's primitive-variable channels (bits 8..10): rings of
// values behind its ring of points (subdiv.wgsl table_channel)
const PATCH_CHANNELS_SHIFT: u32 = 8u;
const PATCH_CHANNELS_MASK: u32 = 7u;
const MAX_PRIMVAR_CHANNELS: u32 = 4u;

fn patch_channels(flags: u32) -> u32 {
    return (flags >> PATCH_CHANNELS_SHIFT) & PATCH_CHANNELS_MASK;
}

// The patch's shading normal at its own (u, v): its corner normals
// interpolated bilinearly (PATCH_FLAG_NORMALS patches only).
fn patch_normal(pi: u32, u: f32, v: f32) -> vec3<f32> {
    let pr = patch_ref(pi);
    var n: array<vec3<f32>, 4>;
    for (var k = 0u; k < 4u; k++) {
        n[k] = vec3<f32>(patches[pr.x].cp[3u * k].w, patches[pr.x].cp[3u * k + 1u].w, patches[pr.x].cp[3u * k + 2u].w);
    }
    return instance_normal(pr.y, mix(mix(n[0], n[1], u), mix(n[2], n[3], u), v));
}

const PATCH_BEZIER: u32 = 0u;
// a regular subdivision face as its exact Bezier patch
const PATCH_SUBDIV_BEZIER: u32 = 1u;
// table patches: regular, extraordinary interior vertex, boundary/crease
const PATCH_TABLE_REGULAR: u32 = 2u;
const PATCH_TABLE_IRREGULAR: u32 = 3u;
const PATCH_TABLE_BORDER: u32 = 4u;
// a quadric evaluated exactly (quadric.wgsl)
const PATCH_QUADRIC: u32 = 5u;
// a Bezier patch of any degree (a NuPatch of order above 4) as a table
// patch over its control net (pipeline/src/bezier_net.rs)
const PATCH_TABLE_BEZIER: u32 = 6u;
const NO_SOURCE: u32 = 0xffffffffu;

// The kind tests: each asks its SCENE_* constant first (gpu/shaders.rs),
// so a kind the scene lacks compiles out of every branch on it.
fn is_table(kind: u32) -> bool {
    return SCENE_TABLES && ((kind >= PATCH_TABLE_REGULAR && kind <= PATCH_TABLE_BORDER) || kind == PATCH_TABLE_BEZIER);
}

fn is_quadric(kind: u32) -> bool {
    return SCENE_QUADRICS && kind == PATCH_QUADRIC;
}

fn is_rational(flags: u32) -> bool {
    return SCENE_RATIONAL && (flags & PATCH_FLAG_RATIONAL) != 0u;
}

// A surface's seed for stochastic choices: the same for every piece of one
// subdivision base face whatever record its pieces got, so images do not
// depend on execution order.
fn patch_seed(pi: u32) -> u32 {
    // (a virtual index is its instance's own: instances differ)
    let source = patches[patch_record(pi)].source;
    return select(pi + frame.record_offset, 0x80000000u | source, source != NO_SOURCE);
}

struct Material {
    // rgb: Cs, w: shading rate
    color: vec4<f32>,
    // rgb: Os
    opacity: vec4<f32>,
    // rgb: specularcolor, w: roughness
    specular: vec4<f32>,
    // Ka, Kd, Ks, unused
    coefficients: vec4<f32>,
    surface: u32,
    light_start: u32,
    light_count: u32,
    // MATERIAL_* bits
    flags: u32,
    // RSL shader instances (INSTANCE_NONE: none / the built-in surface)
    surface_instance: u32,
    displacement_instance: u32,
    // object space: index into space_matrices
    object_space: u32,
    // camera-space distance displacement may move a point
    displacement_bound: f32,
    // the solid leaf (pipeline/src/solid.rs): 1 + (solid << 5 | leaf) in
    // SOLID_ID_MASK, SOLID_INWARD for an inward dPdu x dPdv; 0: no solid
    solid: u32,
    // trim loops (sample.wgsl's trim_keeps): 1 + the set's header in
    // trim_data (0: none), and TRIM_KEEP_OUTSIDE
    trim: u32,
    trim_flags: u32,
    atmosphere_instance: u32,
    // word offset in rsl_params of the attribute() table (rsl_glue.wgsl)
    lookups: u32,
}

const TRIM_KEEP_OUTSIDE: u32 = 0x80000000u;

const SOLID_ID_MASK: u32 = 0x1fffffffu;
const SOLID_INWARD: u32 = 0x80000000u;
// A solid fragment's info (sample.wgsl, solid.wgsl): the material's solid
// id, and whether the ray enters the leaf there (its outward normal faces
// the eye) and the fragment passed the stochastic transparency test.
const SOLID_FRAGMENT_ENTERING: u32 = 0x20000000u;
const SOLID_FRAGMENT_COVERED: u32 = 0x40000000u;

// ShadingInterpolation "constant": one colour per micropolygon
const MATERIAL_CONSTANT_SHADING: u32 = 1u;
// Matte: the surface occludes but adds no colour or alpha (its samples
// keep MATTE_COLOUR, an rgb9e5 exponent colours never have)
const MATERIAL_MATTE: u32 = 2u;
const MATTE_COLOUR: u32 = 0xffffffffu;

const SURFACE_PLASTIC: u32 = 0u;
const SURFACE_MATTE: u32 = 1u;
const SURFACE_CONSTANT: u32 = 2u;
const SURFACE_DEFAULT: u32 = 3u;

const LIGHT_AMBIENT: u32 = 0u;
const LIGHT_DISTANT: u32 = 1u;
const LIGHT_POINT: u32 = 2u;

struct Light {
    // rgb: intensity * lightcolor
    color: vec4<f32>,
    // xyz: position (point) in camera space
    position: vec4<f32>,
    // xyz: unit direction the light travels (distant)
    direction: vec4<f32>,
    kind: u32,
    // the RSL light shader instance (0xffffffff: none)
    instance: u32,
    pad1: u32,
    pad2: u32,
}

// One unit of work in a queue: a patch restricted to a (u, v) range.
// A dice item's grid in WorkItem.info: points in u and in v, less one,
// 4 bits each (2 to 16 points).
const ITEM_GRID_SHIFT: u32 = 16u;
const ITEM_GRID_MASK: u32 = 0x00ff0000u;

fn grid_bits(nu: u32, nv: u32) -> u32 {
    return ((nu - 1u) | ((nv - 1u) << 4u)) << ITEM_GRID_SHIFT;
}

// (points in u, points in v) of a dice item's grid.
fn item_grid(info: u32) -> vec2<u32> {
    let g = (info >> ITEM_GRID_SHIFT) & 0xffu;
    return vec2<u32>((g & 15u) + 1u, (g >> 4u) + 1u);
}

struct WorkItem {
    patch_index: u32,
    // bits 0..7: eye splits so far, bits 8..15: split depth; a dice item's
    // grid: bits 16..19 points in u less one, 20..23 in v (ITEM_GRID_*)
    info: u32,
    u0: f32,
    u1: f32,
    v0: f32,
    v1: f32,
}

struct Control {
    reserve: array<atomic<u32>, NUM_QUEUES>,
    claim: array<atomic<u32>, NUM_QUEUES>,
    outstanding: atomic<u32>,
    failure: atomic<u32>,
    dropped: atomic<u32>,
    patch_alloc: atomic<u32>,
    point_alloc: atomic<u32>,
    // solid fragments pushed (counts on past solid_capacity)
    solid_alloc: atomic<u32>,
    // RSL loops cut at the device's loop budget (rsl_glue.wgsl
    // rsl_loop_cut): the largest (instance << 12 | loop) + 1, and how
    // many shading points were cut
    loop_cut: atomic<u32>,
    loop_cuts: atomic<u32>,
    stats: array<atomic<u32>, NUM_STATS>,
}

// On a CPU adapter the frame's values are a storage buffer: Mesa's
// lavapipe (22.3) compiles a shader anew, and keeps it, each time a
// uniform buffer whose values steer its loops or branches is bound, so
// every bucket or slice cost a full LLVM compile and about 10 MB of host
// memory (BENCHMARKS.md "Host memory on lavapipe"). It does not inline
// storage buffers. GPUs keep the uniform buffer.
#ifdef CPU_ADAPTER
@group(0) @binding(0) var<storage, read> frame: FrameUniforms;
#else
@group(0) @binding(0) var<uniform> frame: FrameUniforms;
#endif
#ifdef COHERENT
@group(0) @binding(1) @coherent var<storage, read_write> patches: array<Patch>;
#else
@group(0) @binding(1) var<storage, read_write> patches: array<Patch>;
#endif
@group(0) @binding(2) var<storage, read> materials: array<Material>;
@group(0) @binding(3) var<storage, read> lights: array<Light>;
@group(0) @binding(4) var<storage, read> light_indices: array<u32>;
// The queues' payloads, a buffer each (so that each may be as large as a
// binding allows): split, dice 16², 8², 4² (queue.wgsl's item_load/_store).
#ifdef COHERENT
@group(0) @binding(5) @coherent var<storage, read_write> items_split: array<WorkItem>;
@group(0) @binding(29) @coherent var<storage, read_write> items_dice16: array<WorkItem>;
@group(0) @binding(30) @coherent var<storage, read_write> items_dice8: array<WorkItem>;
@group(0) @binding(31) @coherent var<storage, read_write> items_dice4: array<WorkItem>;
#else
@group(0) @binding(5) var<storage, read_write> items_split: array<WorkItem>;
@group(0) @binding(29) var<storage, read_write> items_dice16: array<WorkItem>;
@group(0) @binding(30) var<storage, read_write> items_dice8: array<WorkItem>;
@group(0) @binding(31) var<storage, read_write> items_dice4: array<WorkItem>;
#endif
@group(0) @binding(6) var<storage, read_write> ready: array<atomic<u32>>;
@group(0) @binding(7) var<storage, read_write> control: Control;

// Jittered, stratified sample position (in pixels) of sample grid cell
// (gx, gy), or its centre without jitter; the sampler and the composite
// stage must agree on it.
fn sample_position(gx: u32, gy: u32) -> vec2<f32> {
    let h = select(vec2<f32>(0.5), hash2(gx, gy), frame.jitter != 0u);
    let n = vec2<f32>(frame.pixel_samples);
    return (vec2<f32>(f32(gx), f32(gy)) + h) / n;
}

fn pcg(v: u32) -> u32 {
    let state = v * 747796405u + 2891336453u;
    let word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

fn hash2(x: u32, y: u32) -> vec2<f32> {
    let a = pcg(x ^ pcg(y));
    let b = pcg(a);
    // 24 bits each, in [0, 1)
    return vec2<f32>(f32(a >> 8u), f32(b >> 8u)) * (1.0 / 16777216.0);
}

// camera space -> raster xy (pixels), camera z kept
fn project(p: vec3<f32>) -> vec3<f32> {
    var s = p.xy * frame.projection_scale;
    if frame.perspective != 0u {
        s = s / p.z;
    }
    return vec3<f32>(s * frame.screen_scale + frame.screen_offset, p.z);
}
