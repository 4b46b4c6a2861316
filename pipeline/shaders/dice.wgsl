// Dice, shade and sample over a batch of dice-queue items: n x n grid
// points (16, 8 or 4) are evaluated on the input patch at the item's (u, v)
// range, shaded, and the (n-1)^2 micropolygons rasterized, one invocation
// per grid point and then per micropolygon.

@group(0) @binding(13) var<storage, read_write> captured: array<CapturedPoint>;

var<workgroup> wg_point: array<vec4<f32>, 256>;
var<workgroup> wg_colour: array<vec4<f32>, 256>;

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

fn dice_batch(lid: u32, q: u32, first: u32, count: u32) -> u32 {
    let n = dice_points(q);
    let points = n * n;
    let j = lid / points;
    let p = lid % points;
    let i = p % n;
    let k = p / n;
    let live = j < count;
    var iterations = 20u;
    if live {
        let it = items[slot(q, first + j)];
        let fi = f32(i) / f32(n - 1u);
        let fk = f32(k) / f32(n - 1u);
        let u = mix(it.u0, it.u1, fi);
        let v = mix(it.v0, it.v1, fk);
        let pi = it.patch_index;
        let sp = evaluate_patch(pi, u, v);
        let normal = grid_normal(pi, u, v, sp);
        let mat = materials[patches[pi].attributes];
        let shaded = shade_point(mat, sp.p, normal);
        if frame.capture_capacity != 0u {
            let c = atomicAdd(&control.stats[ST_CAPTURED], 1u);
            if c < frame.capture_capacity {
                captured[c] = CapturedPoint(vec4<f32>(sp.p, u), vec4<f32>(normal, v), pi, 0u, 0u, 0u);
            }
        }
        iterations += mat.light_count;
        wg_point[lid] = vec4<f32>(project(sp.p), 0.0);
        wg_colour[lid] = vec4<f32>(shaded.ci, 1.0);
    }
    workgroupBarrier();
    if live && i + 1u < n && k + 1u < n {
        let r = rasterize_quad(
            wg_point[lid], wg_point[lid + 1u], wg_point[lid + n + 1u], wg_point[lid + n],
            wg_colour[lid].rgb, wg_colour[lid + 1u].rgb, wg_colour[lid + n + 1u].rgb, wg_colour[lid + n].rgb,
        );
        iterations += r.iterations;
        count_stat(ST_MICROPOLYS, 1u);
        count_stat(ST_HIST + r.bucket, 1u);
        if r.clamped {
            count_stat(ST_CLAMPED, 1u);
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
