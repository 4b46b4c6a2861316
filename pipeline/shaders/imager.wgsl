// The imager pass (gpu/imager.rs): an RSL imager shader over the final
// pixels of a frame, a band of rows per dispatch. Each workgroup is one
// 16x16 grid of pixels, so derivatives (Du, Dv, area, filter widths) are
// differences across neighbouring pixels, u fastest, 1 apart.
//
// The shader sees Ci (premultiplied colour), Oi (= alpha), alpha, P (the
// pixel's raster position x, y, 0, as Aqsis gives it), s and t (the pixel
// centre x + 0.5, y + 0.5), ncomps and time/dtime (0). It leaves Ci as the
// pixel's colour and, as its alpha, its alpha where it assigns that, else
// the mean of its Oi where it assigns that (Aqsis, 3delight and BMRT take
// that), else the pixel's own (IMAGER_WRITES_*, gpu/imager.rs). What the pipeline
// provides the shader (rslc/ABI.md) means here: no lights; the standard
// spaces (world, screen, NDC, raster to camera; "current" is camera);
// option(), rendererinfo() and textureinfo() as the frame's; texture,
// environment and shadow lookups (texture.wgsl, over the scene's textures
// packed again for the pass); the loop guard of the frame, its cuts
// counted for the warning.

struct ImagerBand {
    // world, screen, NDC, raster → camera
    spaces: array<mat4x4<f32>, 4>,
    width: u32,
    rows: u32,
    // the band's first row in the image
    row0: u32,
    // word offset in rsl_params of the frame's option() table
    table: u32,
    // iterations an invocation may run (the pipeline's RSL_LOOP_LIMIT)
    loop_limit: u32,
    pad0: u32,
    pad1: u32,
    pad2: u32,
}

@group(0) @binding(0) var<storage, read> rsl_params: array<u32>;
@group(0) @binding(1) var<storage, read_write> pixels: array<vec4<f32>>;
// A storage buffer, not a uniform one: lavapipe compiles a shader anew for
// every uniform buffer bound (see common.wgsl `frame`), here once a band.
@group(0) @binding(2) var<storage, read> band: ImagerBand;
// [0]: lanes cut at the loop budget, [1]: 1 + the largest cut loop's index
@group(0) @binding(3) var<storage, read_write> imager_status: array<atomic<u32>, 2>;

fn rsl_primvar(word: u32, value: f32) -> f32 {
    return value;
}

fn rsl_primvar3(word: u32, value: vec3<f32>) -> vec3<f32> {
    return value;
}

fn rsl_light_count(ctx: ptr<function, ShadingContext>) -> u32 {
    return 0u;
}

fn rsl_light_eval(ctx: ptr<function, ShadingContext>, k: u32, ps: vec3<f32>) -> RslLightSample {
    return RslLightSample(vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0), RSL_LIGHT_NONE);
}

fn rsl_light_matches(ctx: ptr<function, ShadingContext>, k: u32, category: u32) -> bool {
    return false;
}

fn rsl_space_matrix(ctx: ptr<function, ShadingContext>, space: u32) -> mat4x4<f32> {
    switch space {
        case RSL_HASH_WORLD: {
            return band.spaces[0];
        }
        case RSL_HASH_SCREEN: {
            return band.spaces[1];
        }
        case RSL_HASH_NDC: {
            return band.spaces[2];
        }
        case RSL_HASH_RASTER: {
            return band.spaces[3];
        }
        default: {
            return rsl_mat_scalar(1.0);
        }
    }
}

// option() and rendererinfo() from the frame's table (upload_shading.rs
// lookup_table), textureinfo() from the texture records; nothing else is
// known to an imager.
fn rsl_lookup(ctx: ptr<function, ShadingContext>, what: u32, k: u32, name: u32, name2: u32, out: ptr<function, array<f32, 16>>) -> f32 {
    if what == RSL_LOOKUP_TEXTUREINFO {
        return rsl_textureinfo(name, name2, out);
    }
    if what != RSL_LOOKUP_OPTION && what != RSL_LOOKUP_RENDERERINFO {
        return 0.0;
    }
    return rsl_imager_option(ctx, what, name, out);
}

fn rsl_imager_option(ctx: ptr<function, ShadingContext>, what: u32, name: u32, out: ptr<function, array<f32, 16>>) -> f32 {
    return rsl_lookup_table(ctx, band.table, what, name, out);
}

// Option "shadow" "bias" for shadow() calls that give none
fn rsl_shadow_default_bias(ctx: ptr<function, ShadingContext>) -> f32 {
    var o: array<f32, 16>;
    let given = rsl_imager_option(ctx, RSL_LOOKUP_OPTION, RSL_HASH_SHADOW_BIAS, &o);
    return select(0.0, o[0], given == 1.0);
}

fn rsl_message_out(ctx: ptr<function, ShadingContext>, kind: u32, name: u32, ty: u32, value: vec3<f32>) {
}

fn rsl_loop_over(ctx: ptr<function, ShadingContext>) -> bool {
    return (*ctx).iterations >= band.loop_limit;
}

fn rsl_loop_cut(ctx: ptr<function, ShadingContext>, which: u32) {
    atomicAdd(&imager_status[0], 1u);
    atomicMax(&imager_status[1], which + 1u);
}

@compute @workgroup_size(16, 16)
fn imager_main(
    @builtin(global_invocation_id) gid: vec3<u32>,
    @builtin(local_invocation_id) local: vec3<u32>,
    @builtin(local_invocation_index) lid: u32,
) {
    let live = gid.x < band.width && gid.y < band.rows;
    let i = gid.y * band.width + gid.x;
    var px = vec4<f32>(0.0);
    if live {
        px = pixels[i];
    }
    var c: ShadingContext;
    c.lane = lid;
    c.grid_base = 0u;
    c.nu = 16u;
    c.nv = 16u;
    c.iu = local.x;
    c.iv = local.y;
    c.is_active = live;
    c.instance = 0u;
    c.ncomps = 3.0;
    c.du = 1.0;
    c.dv = 1.0;
    let y = band.row0 + gid.y;
    c.P = vec3<f32>(f32(gid.x), f32(y), 0.0);
    c.s = f32(gid.x) + 0.5;
    c.t = f32(y) + 0.5;
    c.u = c.s;
    c.v = c.t;
    c.Ci = px.rgb;
    c.Oi = vec3<f32>(px.a);
    c.alpha = px.a;
    c.rng = rsl_hash_u32(gid.x ^ rsl_hash_u32(y ^ 0x5bd1e995u));
    c.grid_rng = rsl_hash_u32((gid.x / 16u) ^ rsl_hash_u32((y / 16u) ^ 0x68bc21ebu));
    IMAGER_ENTRY(&c, 0u);
    var alpha = px.a;
    if IMAGER_WRITES_ALPHA {
        alpha = c.alpha;
    } else if IMAGER_WRITES_OI {
        alpha = (c.Oi.x + c.Oi.y + c.Oi.z) / 3.0;
    }
    if live {
        pixels[i] = vec4<f32>(c.Ci, alpha);
    }
}
