// Dice, shade and sample over a batch of dice-queue items: each item's
// nu x nv grid points (2 to 16 each way, as the bound stage sized them) are
// evaluated on the input patch at the item's (u, v) range, shaded, and the
// (nu-1)(nv-1) micropolygons rasterized, one invocation per grid point and
// then per micropolygon. A batch gives each item a slot of the queue's
// size (16x16, 8x8 or 4x4 lanes), u fastest within it.

@group(0) @binding(13) var<storage, read_write> captured: array<CapturedPoint>;

var<workgroup> wg_point: array<vec4<f32>, 256>;
var<workgroup> wg_colour: array<vec4<f32>, 256>;
// the grid points' output variable (variable passes)
var<workgroup> wg_variable: array<vec4<f32>, 256>;

fn grid_normal(pi: u32, u: f32, v: f32, sp: SurfacePoint) -> vec3<f32> {
    let n = cross(sp.dpdu, sp.dpdv);
    let scale = dot(sp.dpdu, sp.dpdu) + dot(sp.dpdv, sp.dpdv);
    if dot(n, n) > 1e-14 * scale * scale {
        return n;
    }
    // A collapsed edge (a pole): take the normal a little inside the patch.
    let inner = evaluate_patch(pi, mix(u, 0.5, 1e-3), mix(v, 0.5, 1e-3));
    return cross(inner.dpdu, inner.dpdv);
}

// False colour of one micropolygon for the debug views.
fn debug_colour(q: u32, p0: vec4<f32>, p1: vec4<f32>, p2: vec4<f32>, p3: vec4<f32>) -> vec3<f32> {
    switch frame.aov {
        case AOV_DICE_SIZE: {
            // 16x16 green, 8x8 yellow, 4x4 red
            return array<vec3<f32>, 3>(vec3<f32>(0.2, 0.8, 0.2), vec3<f32>(0.9, 0.8, 0.1), vec3<f32>(0.9, 0.2, 0.1))[q - Q_DICE16];
        }
        case AOV_MICROPOLYGON_SIZE: {
            // raster area: blue below 1/4 pixel, green at 1, red at 4 and above
            let area = 0.5 * abs(edge(p0.xy, p1.xy, p2.xy)) + 0.5 * abs(edge(p0.xy, p2.xy, p3.xy));
            let t = clamp(log2(max(area, 1e-6)) * 0.25 + 0.5, 0.0, 1.0);
            return mix(mix(vec3<f32>(0.1, 0.2, 0.9), vec3<f32>(0.1, 0.8, 0.2), min(t * 2.0, 1.0)), vec3<f32>(0.9, 0.1, 0.1), max(t * 2.0 - 1.0, 0.0));
        }
        default: {
            return vec3<f32>(0.0);
        }
    }
}

fn dice_batch(lid: u32, q: u32, first: u32, count: u32) -> u32 {
    let points = dice_slot_points(q);
    let j = lid / points;
    let p = lid % points;
    var iterations = 20u;
    var it: WorkItem;
    // a dead lane's grid: 2x2, so that its indices stay in its slot
    var grid = vec2<u32>(2u);
    if j < count {
        it = item_load(q, first + j);
        grid = item_grid(it.info);
    }
    let nu = grid.x;
    let nv = grid.y;
    let i = p % nu;
    let k = p / nu;
    let live = j < count && k < nv;
    var u = 0.0;
    var v = 0.0;
    var sp: SurfacePoint;
    // the geometric normal (Ng) and the shading normal (N): the patch's
    // own normals where it has them
    var ng = vec3<f32>(0.0, 0.0, 1.0);
    var normal = ng;
    if live {
        let fi = f32(i) / f32(nu - 1u);
        let fk = f32(k) / f32(nv - 1u);
        u = mix(it.u0, it.u1, fi);
        v = mix(it.v0, it.v1, fk);
        if is_table(patches[patch_record(it.patch_index)].kind) {
            // table grids are square (nu = nv)
            let t = evaluate_table(it.patch_index, nu, i, k);
            sp = t.sp;
            iterations += t.cost;
            ng = cross(sp.dpdu, sp.dpdv);
        } else {
            sp = evaluate_patch(it.patch_index, u, v);
            ng = grid_normal(it.patch_index, u, v, sp);
        }
        normal = ng;
        if (patches[patch_record(it.patch_index)].flags & PATCH_FLAG_NORMALS) != 0u {
            normal = patch_normal(it.patch_index, u, v);
        }
    }
    let pi = it.patch_index;
    let mat = materials[patch_attributes(pi)];
    var position = sp.p;
    var ci = vec3<f32>(0.0);
    var oi = mat.opacity.rgb;
    var builtin = true;
    // the shader's output parameter a VAR_SHADER pass records
    var aov = vec3<f32>(0.0);
#ifdef RSL
    // Every invocation takes part: shaders exchange grid neighbours.
    let shaded = shade_grid_rsl(lid, live, rsl_context(lid, live, j * points, nu, nv, i, k, it, u, v, sp, normal, ng), pi);
    iterations += shaded.iterations;
    if mat.surface_instance != INSTANCE_NONE || mat.displacement_instance != INSTANCE_NONE {
        position = shaded.P;
        normal = shaded.N;
    }
    aov = shaded.aov;
    if mat.surface_instance != INSTANCE_NONE {
        ci = shaded.Ci;
        oi = shaded.Oi;
        builtin = false;
    }
#endif
    if live && builtin {
        let b = shade_point(mat, patch_color(patches[patch_record(pi)].cs, u, v), position, normal);
        ci = b.ci;
        oi = b.oi;
        iterations += mat.light_count;
    }
    if live {
        if frame.capture_capacity != 0u {
            let c = atomicAdd(&control.stats[ST_CAPTURED], 1u);
            if c < frame.capture_capacity {
                // subdivision patches report their base face's (u, v)
                let pa = patches[patch_record(pi)];
                var cu = u;
                var cv = v;
                if pa.source != NO_SOURCE {
                    cu = mix(pa.uv.x, pa.uv.y, u);
                    cv = mix(pa.uv.z, pa.uv.w, v);
                }
                // scene records by their scene-wide index (batches)
                let record = select(pi, pi + frame.record_offset, pi < frame.patch_base);
                captured[c] = CapturedPoint(vec4<f32>(position, cu), vec4<f32>(normal, cv), record, pa.source, 0u, 0u);
            }
        }
        // A non-finite point (a shader dividing by zero) marks its
        // micropolygons dead (w = 1) rather than walking a NaN raster box.
        let r = project(position);
        let finite = all(abs(r) <= vec3<f32>(3.0e38));
        // w: 0 a live point, 1 dead (not finite), 0.5 trimmed away
        var w = select(1.0, 0.0, finite);
        if SCENE_TRIMS && finite && mat.trim != 0u {
            let pa = patches[patch_record(pi)];
            let uv = vec2<f32>(mix(pa.uv.x, pa.uv.y, u), mix(pa.uv.z, pa.uv.w, v));
            let t = trim_keeps(mat, uv);
            iterations += t.cost;
            if !t.keeps {
                w = 0.5;
            }
        }
        wg_point[lid] = vec4<f32>(select(vec3<f32>(0.0), r, finite), w);
        // Ci is premultiplied by Oi; samples keep the colour and cover with
        // probability alpha, the mean of Oi (see sample.wgsl).
        let o = (oi.r + oi.g + oi.b) / 3.0;
        let alpha = select(1.0, clamp(o, 0.0, 1.0), abs(o) <= 3.0e38);
        var colour = select(vec3<f32>(0.0), ci / alpha, alpha > 0.0);
        colour = select(vec3<f32>(0.0), colour, abs(colour) <= vec3<f32>(3.0e38));
        if frame.aov == AOV_PATCH_KIND {
            // Bezier input blue, regular subdivision faces as Bezier green,
            // table patches: regular teal, extraordinary interior vertex
            // red, boundary / crease / corner orange; quadrics violet;
            // nets of any degree pink
            colour = array<vec3<f32>, 7>(vec3<f32>(0.3, 0.5, 0.9), vec3<f32>(0.2, 0.8, 0.3), vec3<f32>(0.1, 0.7, 0.7), vec3<f32>(0.9, 0.2, 0.2), vec3<f32>(0.95, 0.6, 0.1), vec3<f32>(0.6, 0.3, 0.8), vec3<f32>(0.95, 0.5, 0.7))[min(patches[patch_record(pi)].kind, 6u)];
        }
        wg_colour[lid] = vec4<f32>(colour, alpha);
        if frame.raster_pass == RASTER_VARIABLE {
            wg_variable[lid] = vec4<f32>(output_variable(frame.variable, pi, u, v, position, normal, ng, ci, oi, aov, mat), 0.0);
        }
    }
    workgroupBarrier();
    var alive = live && i + 1u < nu && k + 1u < nv;
    // 1 + the material where a trim loop passes through the micropolygon
    var trim = 0u;
    if alive {
        let w = vec4<f32>(wg_point[lid].w, wg_point[lid + 1u].w, wg_point[lid + nu + 1u].w, wg_point[lid + nu].w);
        alive = !any(w == vec4<f32>(1.0));
        if SCENE_TRIMS && alive {
            let out = dot(select(vec4<f32>(0.0), vec4<f32>(1.0), w == vec4<f32>(0.5)), vec4<f32>(1.0));
            // wholly trimmed away: not drawn; partly: trimmed per sample
            alive = out < 4.0;
            trim = select(0u, patch_attributes(pi) + 1u, out > 0.0);
        }
    }
    if alive {
        let p0 = vec4<f32>(wg_point[lid].xyz, 0.0);
        let p1 = vec4<f32>(wg_point[lid + 1u].xyz, 0.0);
        let p2 = vec4<f32>(wg_point[lid + nu + 1u].xyz, 0.0);
        let p3 = vec4<f32>(wg_point[lid + nu].xyz, 0.0);
        var c0 = wg_colour[lid];
        var c1 = wg_colour[lid + 1u];
        var c2 = wg_colour[lid + nu + 1u];
        var c3 = wg_colour[lid + nu];
        var v0 = wg_variable[lid].xyz;
        var v1 = wg_variable[lid + 1u].xyz;
        var v2 = wg_variable[lid + nu + 1u].xyz;
        var v3 = wg_variable[lid + nu].xyz;
        if (mat.flags & MATERIAL_CONSTANT_SHADING) != 0u {
            // the micropolygon's first grid point shades all of it
            c1 = c0;
            c2 = c0;
            c3 = c0;
            v1 = v0;
            v2 = v0;
            v3 = v0;
        }
        if frame.aov == AOV_DICE_SIZE || frame.aov == AOV_MICROPOLYGON_SIZE {
            let c = vec4<f32>(debug_colour(q, p0, p1, p2, p3), 1.0);
            c0 = c;
            c1 = c;
            c2 = c;
            c3 = c;
        }
        var uv = vec4<f32>(0.0);
        if SCENE_TRIMS && trim != 0u {
            // the corners' (u, v) in the primitive's parameters
            let pa = patches[patch_record(pi)];
            let ua = mix(it.u0, it.u1, f32(i) / f32(nu - 1u));
            let ub = mix(it.u0, it.u1, f32(i + 1u) / f32(nu - 1u));
            let va = mix(it.v0, it.v1, f32(k) / f32(nv - 1u));
            let vb = mix(it.v0, it.v1, f32(k + 1u) / f32(nv - 1u));
            uv = vec4<f32>(mix(pa.uv.x, pa.uv.y, ua), mix(pa.uv.z, pa.uv.w, va), mix(pa.uv.x, pa.uv.y, ub), mix(pa.uv.z, pa.uv.w, vb));
        }
        let matte = (mat.flags & MATERIAL_MATTE) != 0u;
        let r = rasterize_quad(patch_seed(pi), mat.solid, trim, matte, uv, p0, p1, p2, p3, c0, c1, c2, c3, v0, v1, v2, v3);
        iterations += r.iterations;
        count_stat(ST_MICROPOLYS, 1u);
        count_stat(ST_HIST + r.bucket, 1u);
        if r.clamped {
            count_stat(ST_CLAMPED, 1u);
        }
    }
    if live && (i | k) == 0u {
        count_stat(ST_DICED_MICROPOLYS, (nu - 1u) * (nv - 1u));
        if is_table(patches[patch_record(pi)].kind) {
            count_stat(ST_TABLE_GRIDS, 1u);
        }
    }
    if lid == 0u {
        count_stat(ST_GRIDS + q - Q_DICE16, count);
        atomicSub(&control.outstanding, count);
    }
    // wg_point is reused by the next step
    workgroupBarrier();
    return iterations;
}

// The output variable `which` (VAR_*) at a grid point, in camera space;
// scalars in x.
fn output_variable(which: u32, pi: u32, u: f32, v: f32, p: vec3<f32>, n: vec3<f32>, ng: vec3<f32>, ci: vec3<f32>, oi: vec3<f32>, aov: vec3<f32>, mat: Material) -> vec3<f32> {
    let pa_st = patches[patch_record(pi)].st;
    let st = mix(mix(pa_st[0].xy, pa_st[0].zw, u), mix(pa_st[1].xy, pa_st[1].zw, u), v);
    switch which {
        case VAR_P: {
            return p;
        }
        case VAR_N: {
            return n;
        }
        case VAR_NG: {
            return ng;
        }
        case VAR_CI: {
            return ci;
        }
        case VAR_OI: {
            return oi;
        }
        case VAR_CS: {
            return patch_color(patches[patch_record(pi)].cs, u, v);
        }
        case VAR_OS: {
            return mat.opacity.rgb;
        }
        case VAR_S: {
            return vec3<f32>(st.x, 0.0, 0.0);
        }
        case VAR_T: {
            return vec3<f32>(st.y, 0.0, 0.0);
        }
        case VAR_U: {
            return vec3<f32>(u, 0.0, 0.0);
        }
        case VAR_V: {
            return vec3<f32>(v, 0.0, 0.0);
        }
        case VAR_SHADER: {
            return aov;
        }
        default: {
            return vec3<f32>(0.0);
        }
    }
}
