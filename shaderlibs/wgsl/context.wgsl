// rslc runtime library: the shading context, light samples and the
// workgroup primitives every generated shader uses. See rslc/ABI.md.
//
// Conventions: colours, points, vectors and normals are vec3<f32>; RSL
// matrices are mat4x4<f32> whose columns are the RSL rows, so a point is
// transformed as `m * vec4<f32>(p, 1.0)`; strings are FNV-1a 32-bit hashes
// of their bytes (u32).

const RSL_WG_SIZE: u32 = 256u;
const RSL_PI: f32 = 3.14159265358979;

// What a light shader did for the point being illuminated.
// The dispatcher sets AMBIENT before calling the light shader; illuminate()
// and solar() set NONE for the points they run on, then LIT for those inside
// their cone.
const RSL_LIGHT_AMBIENT: u32 = 0u;
const RSL_LIGHT_NONE: u32 = 1u;
const RSL_LIGHT_LIT: u32 = 2u;

// Selectors of rsl_lookup (attribute(), option(), ... message passing).
const RSL_LOOKUP_ATTRIBUTE: u32 = 0u;
const RSL_LOOKUP_OPTION: u32 = 1u;
const RSL_LOOKUP_RENDERERINFO: u32 = 2u;
const RSL_LOOKUP_TEXTUREINFO: u32 = 3u;
const RSL_LOOKUP_LIGHTSOURCE: u32 = 4u;
const RSL_LOOKUP_SURFACE: u32 = 5u;
const RSL_LOOKUP_DISPLACEMENT: u32 = 6u;
const RSL_LOOKUP_ATMOSPHERE: u32 = 7u;
const RSL_LOOKUP_INCIDENT: u32 = 8u;
const RSL_LOOKUP_OPPOSITE: u32 = 9u;

// The type of a message-passing value (rsl_message_out, and the type a
// lookup asks for in rsl_lookup's name2): point, vector and normal are one
// type to message passing; 0 is a type no message has (matrices, arrays).
// attribute() asks for a float array's values as RSL_MSG_FLOAT.
const RSL_MSG_FLOAT: u32 = 1u;
const RSL_MSG_COLOR: u32 = 2u;
const RSL_MSG_POINT: u32 = 3u;
const RSL_MSG_STRING: u32 = 4u;
// attribute() only
const RSL_MSG_MATRIX: u32 = 5u;

// The globals of one grid point (RISpec section 15.1) and its place in
// the workgroup. Filled by the pipeline before the shader call; the shader
// reads and writes it through the pointer it is given.
struct ShadingContext {
    P: vec3<f32>,
    N: vec3<f32>,
    Ng: vec3<f32>,
    I: vec3<f32>,
    E: vec3<f32>,
    dPdu: vec3<f32>,
    dPdv: vec3<f32>,
    dPdtime: vec3<f32>,
    Cs: vec3<f32>,
    Os: vec3<f32>,
    Ci: vec3<f32>,
    Oi: vec3<f32>,
    // light shaders: the point being illuminated, and the light's outputs
    Ps: vec3<f32>,
    L: vec3<f32>,
    Cl: vec3<f32>,
    Ol: vec3<f32>,
    u: f32,
    v: f32,
    du: f32,
    dv: f32,
    s: f32,
    t: f32,
    time: f32,
    dtime: f32,
    ncomps: f32,
    // imager shaders: the pixel's alpha (Ci is premultiplied by it)
    alpha: f32,
    // camera-space clipping planes, for depth()
    near: f32,
    far: f32,
    // local_invocation_index
    lane: u32,
    // the grid: lanes grid_base .. grid_base + nu * nv, u fastest
    grid_base: u32,
    nu: u32,
    nv: u32,
    iu: u32,
    iv: u32,
    // false: this invocation only takes part in barriers (`active` is a reserved word)
    is_active: bool,
    // opaque to generated code: the pipeline's shader instance / primitive
    instance: u32,
    // light shaders: RSL_LIGHT_* (set AMBIENT before the call)
    light_state: u32,
    // random() state; seed it per point
    rng: u32,
    // the state of random() stored in uniform variables: one sequence per
    // grid, so seed it the same for every point of a grid
    grid_rng: u32,
    // loop iterations run by the shader (added to, never reset)
    iterations: u32,
    // the output variable the frame records (the hash of an output
    // parameter's name; 0: none): a shader with an output parameter of
    // that name leaves its final value in `aov` (floats in x)
    aov_name: u32,
    aov: vec3<f32>,
}

// One light evaluated at a surface point. L points from the light to the
// point, as in the light shader (illuminance uses -L).
struct RslLightSample {
    L: vec3<f32>,
    Cl: vec3<f32>,
    Ol: vec3<f32>,
    state: u32,
}

fn rsl_light_sample(ctx: ptr<function, ShadingContext>) -> RslLightSample {
    return RslLightSample((*ctx).L, (*ctx).Cl, (*ctx).Ol, (*ctx).light_state);
}

// Texture footprints: four corners (s, t) or four directions / points.
struct RslQuad {
    s: vec4<f32>,
    t: vec4<f32>,
}

struct RslDirQuad {
    d0: vec3<f32>,
    d1: vec3<f32>,
    d2: vec3<f32>,
    d3: vec3<f32>,
}

// Texture options from name/value arguments ("blur", "width", ...).
struct RslTexOpts {
    blur: vec2<f32>,
    width: vec2<f32>,
    samples: f32,
    bias: f32,
    fill: f32,
    // hash of the "filter" name, 0 for the default
    filter_name: u32,
}

// The bias of a lookup that gives none: shadow() takes the frame's
// (`Option "shadow" "bias"`, else 0).
const RSL_TEX_BIAS_UNSET: f32 = -1e30;

fn rsl_tex_opts() -> RslTexOpts {
    return RslTexOpts(vec2<f32>(0.0), vec2<f32>(1.0), 1.0, RSL_TEX_BIAS_UNSET, 0.0, 0u);
}

// ---- workgroup primitives -------------------------------------------------
// Each must be called by every invocation of the workgroup together, in
// workgroup-uniform control flow.

var<workgroup> rsl_wg_flag: atomic<u32>;
var<workgroup> rsl_wg_result: u32;
var<workgroup> rsl_xchg: array<vec4<f32>, 256>;

// True when c holds in any invocation of the workgroup.
fn rsl_wg_any(ctx: ptr<function, ShadingContext>, c: bool) -> bool {
    if c {
        atomicOr(&rsl_wg_flag, 1u);
    }
    workgroupBarrier();
    if (*ctx).lane == 0u {
        rsl_wg_result = atomicExchange(&rsl_wg_flag, 0u);
    }
    return workgroupUniformLoad(&rsl_wg_result) != 0u;
}

// The maximum of x over the workgroup.
fn rsl_wg_max(ctx: ptr<function, ShadingContext>, x: u32) -> u32 {
    atomicMax(&rsl_wg_flag, x);
    workgroupBarrier();
    if (*ctx).lane == 0u {
        rsl_wg_result = atomicExchange(&rsl_wg_flag, 0u);
    }
    return workgroupUniformLoad(&rsl_wg_result);
}

// Differences of x to the grid neighbours: du = x(iu + 1) - x(iu) (backward
// at the last column), dv likewise in v. Zero in a direction of one point.
struct RslDiff {
    du: vec4<f32>,
    dv: vec4<f32>,
}

fn rsl_diff(ctx: ptr<function, ShadingContext>, x: vec4<f32>) -> RslDiff {
    let lane = (*ctx).lane;
    rsl_xchg[lane % RSL_WG_SIZE] = x;
    workgroupBarrier();
    var d = RslDiff(vec4<f32>(0.0), vec4<f32>(0.0));
    let nu = (*ctx).nu;
    let nv = (*ctx).nv;
    let iu = (*ctx).iu;
    let iv = (*ctx).iv;
    if (*ctx).is_active && iu < nu && iv < nv {
        let here = (*ctx).grid_base + iv * nu + iu;
        if nu > 1u {
            if iu + 1u < nu {
                d.du = rsl_xchg[(here + 1u) % RSL_WG_SIZE] - x;
            } else {
                d.du = x - rsl_xchg[(here - 1u) % RSL_WG_SIZE];
            }
        }
        if nv > 1u {
            if iv + 1u < nv {
                d.dv = rsl_xchg[(here + nu) % RSL_WG_SIZE] - x;
            } else {
                d.dv = x - rsl_xchg[(here - nu) % RSL_WG_SIZE];
            }
        }
    }
    workgroupBarrier();
    return d;
}

fn rsl_safe_div(a: f32, b: f32) -> f32 {
    return select(0.0, a / b, b != 0.0);
}

fn rsl_safe_div3(a: vec3<f32>, b: f32) -> vec3<f32> {
    return select(vec3<f32>(0.0), a / b, b != 0.0);
}

// Du(x) and Dv(x): derivatives with respect to u and v.
fn rsl_Du_f(ctx: ptr<function, ShadingContext>, x: f32) -> f32 {
    return rsl_safe_div(rsl_diff(ctx, vec4<f32>(x, 0.0, 0.0, 0.0)).du.x, (*ctx).du);
}

fn rsl_Dv_f(ctx: ptr<function, ShadingContext>, x: f32) -> f32 {
    return rsl_safe_div(rsl_diff(ctx, vec4<f32>(x, 0.0, 0.0, 0.0)).dv.x, (*ctx).dv);
}

fn rsl_Du_v(ctx: ptr<function, ShadingContext>, x: vec3<f32>) -> vec3<f32> {
    return rsl_safe_div3(rsl_diff(ctx, vec4<f32>(x, 0.0)).du.xyz, (*ctx).du);
}

fn rsl_Dv_v(ctx: ptr<function, ShadingContext>, x: vec3<f32>) -> vec3<f32> {
    return rsl_safe_div3(rsl_diff(ctx, vec4<f32>(x, 0.0)).dv.xyz, (*ctx).dv);
}

// Deriv(num, den) = Du(num) / Du(den) + Dv(num) / Dv(den), one exchange.
fn rsl_Deriv_f(ctx: ptr<function, ShadingContext>, num: f32, den: f32) -> f32 {
    let d = rsl_diff(ctx, vec4<f32>(num, 0.0, 0.0, den));
    return rsl_safe_div(d.du.x, d.du.w) + rsl_safe_div(d.dv.x, d.dv.w);
}

fn rsl_Deriv_v(ctx: ptr<function, ShadingContext>, num: vec3<f32>, den: f32) -> vec3<f32> {
    let d = rsl_diff(ctx, vec4<f32>(num, den));
    return rsl_safe_div3(d.du.xyz, d.du.w) + rsl_safe_div3(d.dv.xyz, d.dv.w);
}

// calculatenormal(p) = Du(p) ^ Dv(p).
fn rsl_calculatenormal(ctx: ptr<function, ShadingContext>, p: vec3<f32>) -> vec3<f32> {
    let d = rsl_diff(ctx, vec4<f32>(p, 0.0));
    return cross(rsl_safe_div3(d.du.xyz, (*ctx).du), rsl_safe_div3(d.dv.xyz, (*ctx).dv));
}

// area(p) = length(Du(p) du ^ Dv(p) dv).
fn rsl_area(ctx: ptr<function, ShadingContext>, p: vec3<f32>) -> f32 {
    let d = rsl_diff(ctx, vec4<f32>(p, 0.0));
    return length(cross(d.du.xyz, d.dv.xyz));
}

// filterwidth(x) = |Du(x) du| + |Dv(x) dv|.
fn rsl_filterwidth(ctx: ptr<function, ShadingContext>, x: f32) -> f32 {
    let d = rsl_diff(ctx, vec4<f32>(x, 0.0, 0.0, 0.0));
    return abs(d.du.x) + abs(d.dv.x);
}

// filterstep(edge, s1): step(edge, s1) box-filtered over filterwidth(s1) * width.
fn rsl_filterstep(ctx: ptr<function, ShadingContext>, edge: f32, s1: f32, width: f32) -> f32 {
    let w = rsl_filterwidth(ctx, s1) * width;
    if w <= 0.0 {
        return step(edge, s1);
    }
    return clamp((s1 - edge) / w + 0.5, 0.0, 1.0);
}

// filterstep(edge, s1, s2): the fraction of [s1, s2] above edge.
fn rsl_filterstep2(edge: f32, s1: f32, s2: f32) -> f32 {
    let lo = min(s1, s2);
    let hi = max(s1, s2);
    if hi <= lo {
        return step(edge, s1);
    }
    return clamp((hi - edge) / (hi - lo), 0.0, 1.0);
}

// The footprint of a texture lookup at (s, t): the corners (s, t),
// (s, t) + d/du, + d/du + d/dv, + d/dv.
// The footprint is centred on the point: the sampler interpolates the
// colours of the micropolygons around each grid point, so the area a point
// stands for reaches half a step to either side.
fn rsl_st_quad(ctx: ptr<function, ShadingContext>, s: f32, t: f32) -> RslQuad {
    let d = rsl_diff(ctx, vec4<f32>(s, t, 0.0, 0.0));
    let a = vec2<f32>(s, t) - 0.5 * (d.du.xy + d.dv.xy);
    let b = a + d.du.xy;
    let c = b + d.dv.xy;
    let e = a + d.dv.xy;
    return RslQuad(vec4<f32>(a.x, b.x, c.x, e.x), vec4<f32>(a.y, b.y, c.y, e.y));
}

fn rsl_dir_quad(ctx: ptr<function, ShadingContext>, p: vec3<f32>) -> RslDirQuad {
    let d = rsl_diff(ctx, vec4<f32>(p, 0.0));
    let a = p - 0.5 * (d.du.xyz + d.dv.xyz);
    return RslDirQuad(a, a + d.du.xyz, a + d.du.xyz + d.dv.xyz, a + d.dv.xyz);
}

fn rsl_random_u32(ctx: ptr<function, ShadingContext>) -> u32 {
    (*ctx).rng = rsl_hash_u32((*ctx).rng ^ 0x9e3779b9u);
    return (*ctx).rng;
}

// random(): uniform in [0, 1).
fn rsl_random_f(ctx: ptr<function, ShadingContext>) -> f32 {
    return f32(rsl_random_u32(ctx) >> 8u) * (1.0 / 16777216.0);
}

fn rsl_random_v(ctx: ptr<function, ShadingContext>) -> vec3<f32> {
    let x = rsl_random_f(ctx);
    let y = rsl_random_f(ctx);
    return vec3<f32>(x, y, rsl_random_f(ctx));
}

// random() stored in a uniform variable: the grid's sequence (every point
// of the grid calls it alike, in uniform control flow).
fn rsl_random_grid_f(ctx: ptr<function, ShadingContext>) -> f32 {
    (*ctx).grid_rng = rsl_hash_u32((*ctx).grid_rng ^ 0x9e3779b9u);
    return f32((*ctx).grid_rng >> 8u) * (1.0 / 16777216.0);
}

fn rsl_random_grid_v(ctx: ptr<function, ShadingContext>) -> vec3<f32> {
    let x = rsl_random_grid_f(ctx);
    let y = rsl_random_grid_f(ctx);
    return vec3<f32>(x, y, rsl_random_grid_f(ctx));
}

fn rsl_depth(ctx: ptr<function, ShadingContext>, p: vec3<f32>) -> f32 {
    return rsl_safe_div(p.z - (*ctx).near, (*ctx).far - (*ctx).near);
}

fn rsl_faceforward(n: vec3<f32>, i: vec3<f32>, nref: vec3<f32>) -> vec3<f32> {
    return select(n, -n, dot(i, nref) > 0.0);
}

// ---- parameter blocks -----------------------------------------------------
// A shader instance's parameters are words of rsl_params (declared by the
// pipeline); the manifest gives each parameter's word offset. Floats are
// f32 bits, triples three words, matrices sixteen (RSL row-major order),
// strings one word (the hash).

// Float and triple words go through the pipeline's rsl_primvar /
// rsl_primvar3, which give a parameter the value of the primitive variable
// bound to it, if any; matrices are never bound and read their words.

fn rsl_param_f32(i: u32) -> f32 {
    return rsl_primvar(i, bitcast<f32>(rsl_params[i]));
}

fn rsl_param_vec3(i: u32) -> vec3<f32> {
    let raw = vec3<f32>(bitcast<f32>(rsl_params[i]), bitcast<f32>(rsl_params[i + 1u]), bitcast<f32>(rsl_params[i + 2u]));
    return rsl_primvar3(i, raw);
}

fn rsl_word_f32(i: u32) -> f32 {
    return bitcast<f32>(rsl_params[i]);
}

fn rsl_param_mat4(i: u32) -> mat4x4<f32> {
    return mat4x4<f32>(
        vec4<f32>(rsl_word_f32(i), rsl_word_f32(i + 1u), rsl_word_f32(i + 2u), rsl_word_f32(i + 3u)),
        vec4<f32>(rsl_word_f32(i + 4u), rsl_word_f32(i + 5u), rsl_word_f32(i + 6u), rsl_word_f32(i + 7u)),
        vec4<f32>(rsl_word_f32(i + 8u), rsl_word_f32(i + 9u), rsl_word_f32(i + 10u), rsl_word_f32(i + 11u)),
        vec4<f32>(rsl_word_f32(i + 12u), rsl_word_f32(i + 13u), rsl_word_f32(i + 14u), rsl_word_f32(i + 15u)),
    );
}
