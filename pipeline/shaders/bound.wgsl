// Bound stage: cull against the frustum, handle the eye plane, and decide
// between dicing (and at which size) and splitting (and in which direction).

const BOUND_CULL: u32 = 0u;
const BOUND_SPLIT_U: u32 = 1u;
const BOUND_SPLIT_V: u32 = 2u;
const BOUND_DICE16: u32 = 3u;
const BOUND_DICE8: u32 = 4u;
const BOUND_DICE4: u32 = 5u;
const BOUND_EYE_DROP: u32 = 6u;
// table patches: split into the 4 children of a Catmull-Clark step
const BOUND_SPLIT4: u32 = 7u;
// Eye splits set this flag so the split is counted apart.
const BOUND_EYE_SPLIT: u32 = 8u;

// Split depth after which a patch is diced whatever its size (its
// micropolygons are then clamped by the sampler and counted).
const MAX_SPLIT_DEPTH: u32 = 40u;

// WorkItem.info bit: the item lost its patch record to a full pool (the
// frame is re-run); it is retired unseen.
const ITEM_DEAD: u32 = 0x80000000u;

const BOUND_FORMULA_BBOX: u32 = 0u;

// Longest control-polygon run along u (x) and along v (y); `planar`
// measures in xy only (raster space), else in 3D (camera space).
fn polygon_lengths(r: array<vec3<f32>, 16>, planar: bool) -> vec2<f32> {
    let mask = select(vec3<f32>(1.0), vec3<f32>(1.0, 1.0, 0.0), planar);
    var lu = 0.0;
    var lv = 0.0;
    for (var j = 0u; j < 4u; j++) {
        var su = 0.0;
        var sv = 0.0;
        for (var i = 0u; i < 3u; i++) {
            su += length((r[j * 4u + i + 1u] - r[j * 4u + i]) * mask);
            sv += length((r[(i + 1u) * 4u + j] - r[i * 4u + j]) * mask);
        }
        lu = max(lu, su);
        lv = max(lv, sv);
    }
    return vec2<f32>(lu, lv);
}

// How much camera-space depth changes along u and along v.
fn depth_ranges(c: array<vec3<f32>, 16>) -> vec2<f32> {
    var du = 0.0;
    var dv = 0.0;
    for (var j = 0u; j < 4u; j++) {
        du = max(du, abs(c[j * 4u + 3u].z - c[j * 4u].z));
        dv = max(dv, abs(c[12u + j].z - c[j].z));
    }
    if du == 0.0 && dv == 0.0 {
        return polygon_lengths(c, false);
    }
    return vec2<f32>(du, dv);
}

// The raster rectangle (x0, y0, x1, y1) of the bucket's sample window:
// pieces outside it (widened by the cull margin) write none of its
// samples. One bucket: the image.
fn bucket_pixels() -> vec4<f32> {
    let ns = vec2<f32>(frame.pixel_samples);
    return vec4<f32>(vec2<f32>(frame.window_origin) / ns, vec2<f32>(frame.window_origin + frame.window_size) / ns);
}

// Whether all control points (hence the patch) lie outside one side plane
// of the perspective frustum, widened by the cull margin. The planes pass
// through the eye, so this also culls pieces that reach behind it.
fn outside_side_planes(c: array<vec3<f32>, 16>) -> bool {
    let m = frame.cull_margin;
    let w = bucket_pixels();
    // screen-space bounds of the widened raster window
    let a = (w.xy - m - frame.screen_offset) / frame.screen_scale;
    let b = (w.zw + m - frame.screen_offset) / frame.screen_scale;
    let lo = min(a, b);
    let hi = max(a, b);
    var below = vec2<bool>(true);
    var above = vec2<bool>(true);
    for (var i = 0u; i < 16u; i++) {
        let s = c[i].xy * frame.projection_scale;
        let z = c[i].z;
        // inside: lo * z <= s <= hi * z
        below = below & (s < lo * z);
        above = above & (s > hi * z);
    }
    return any(below) || any(above);
}

// The dice decision for an nu x nv point grid: the queue whose slots
// (16x16, 8x8 or 4x4 points) hold it, with the grid in the bits of
// ITEM_GRID_MASK.
fn dice_grid(nu: u32, nv: u32) -> u32 {
    let points = nu * nv;
    var kind = BOUND_DICE16;
    if points <= 16u {
        kind = BOUND_DICE4;
    } else if points <= 64u {
        kind = BOUND_DICE8;
    }
    return kind | grid_bits(nu, nv);
}

fn split_direction(l: vec2<f32>) -> u32 {
    if l.x >= l.y {
        return BOUND_SPLIT_U;
    }
    return BOUND_SPLIT_V;
}

// The eight corners of the control points' box widened by `d` (twice
// each): they contain every point displacement can move the patch to.
fn widened_box(c: array<vec3<f32>, 16>, d: f32) -> array<vec3<f32>, 16> {
    var lo = c[0];
    var hi = c[0];
    for (var i = 1u; i < 16u; i++) {
        lo = min(lo, c[i]);
        hi = max(hi, c[i]);
    }
    return box_corners(lo - vec3<f32>(d), hi + vec3<f32>(d));
}

fn bound_item(it: WorkItem) -> u32 {
    if (it.info & ITEM_DEAD) != 0u {
        return BOUND_CULL;
    }
    let pr = patch_ref(it.patch_index);
    let pa = patches[pr.x];
    let table = is_table(pa.kind);
    // Attribute "displacementbound": cull and clip against where displaced
    // points may be, not where the patch is.
    let mat = materials[patch_attributes(it.patch_index)];
    let db = mat.displacement_bound;
    // c contains the piece (control points or box corners), hull also
    // where displacement may move it; grid is laid out as control points
    // (u fastest) for lengths and depth ranges: the control points, or a
    // quadric's surface points
    let quadric = is_quadric(pa.kind);
    var c: array<vec3<f32>, 16>;
    var hull: array<vec3<f32>, 16>;
    var grid: array<vec3<f32>, 16>;
    if table {
        c = table_hull(pa, pr.y, 0.0);
        hull = table_hull(pa, pr.y, db);
    } else if quadric {
        let qb = quadric_bound(it);
        c = qb.hull;
        grid = qb.grid;
        hull = c;
        if db > 0.0 {
            hull = widened_box(c, db);
        }
    } else {
        c = sub_patch(it);
        grid = c;
        hull = c;
        if db > 0.0 {
            hull = widened_box(c, db);
        }
    }
    var zmin = hull[0].z;
    var zmax = hull[0].z;
    for (var i = 1u; i < 16u; i++) {
        zmin = min(zmin, hull[i].z);
        zmax = max(zmax, hull[i].z);
    }
    let near = frame.clipping.x;
    let far = frame.clipping.y;
    if zmax < near || zmin > far {
        return BOUND_CULL;
    }
    let depth = (it.info >> 8u) & 0xffu;
    if frame.perspective != 0u && outside_side_planes(hull) {
        return BOUND_CULL;
    }
    // The eye-plane case is the patch's own: the displacement box never
    // shrinks under splitting, so it would split and drop patches that
    // merely come within the bound of the near plane.
    var pzmin = c[0].z;
    var pzmax = c[0].z;
    for (var i = 1u; i < 16u; i++) {
        pzmin = min(pzmin, c[i].z);
        pzmax = max(pzmax, c[i].z);
    }
    if frame.perspective != 0u && pzmin < max(near, pzmax * 1e-5) {
        // The patch reaches the eye plane: it cannot be projected. Split it
        // where its depth changes most, so that the pieces in front of the
        // near plane come apart from those behind, a bounded number of times.
        let eye = it.info & 0xffu;
        if eye >= frame.eye_splits || depth >= MAX_SPLIT_DEPTH {
            return BOUND_EYE_DROP;
        }
        if table {
            return BOUND_SPLIT4 | BOUND_EYE_SPLIT;
        }
        // A quadric piece wrapping around the eye (a sphere around the
        // camera) may change depth only along v: its sweep is split first,
        // to eighths of a turn, which one side plane culls beside and
        // behind the eye.
        if quadric && abs(pa.cp[4].w * (it.u1 - it.u0)) > 0.7853982 {
            return BOUND_SPLIT_U | BOUND_EYE_SPLIT;
        }
        return split_direction(depth_ranges(grid)) | BOUND_EYE_SPLIT;
    }
    var r: array<vec3<f32>, 16>;
    var lo = vec2<f32>(3.0e38);
    var hi = vec2<f32>(-3.0e38);
    for (var i = 0u; i < 16u; i++) {
        r[i] = project(c[i]);
        lo = min(lo, r[i].xy);
        hi = max(hi, r[i].xy);
    }
    let w = bucket_pixels();
    var m = frame.cull_margin;
    if db > 0.0 {
        // zmin > 0 here: the eye-plane case returned above
        let scale = max(abs(frame.screen_scale.x), abs(frame.screen_scale.y)) * frame.projection_scale;
        m += db * scale / select(1.0, max(zmin, near), frame.perspective != 0u);
    }
    if hi.x < w.x - m || hi.y < w.y - m || lo.x > w.z + m || lo.y > w.w + m {
        return BOUND_CULL;
    }
    let mp = sqrt(max(mat.color.w, 1e-4));
    var l: vec2<f32>;
    if table {
        l = table_lengths(pa, pr.y);
    } else if quadric {
        var rg: array<vec3<f32>, 16>;
        for (var i = 0u; i < 16u; i++) {
            rg[i] = project(grid[i]);
        }
        // chords of arcs: at most a third of a turn each, whose arc is
        // up to 1.21 times longer (2 pi / 3 against sqrt 3)
        l = polygon_lengths(rg, true) * 1.21;
    } else {
        l = polygon_lengths(r, true);
    }
    let bbox = frame.bound_formula == BOUND_FORMULA_BBOX && !table;
    var size: f32;
    if bbox {
        let e = hi - lo;
        size = max(e.x, e.y) / mp;
    } else {
        size = max(l.x, l.y) / mp;
    }
    if table {
        // Table grids are square, 8x8 or 4x4 points (their dice tables).
        if size > 7.0 && depth < MAX_SPLIT_DEPTH {
            return BOUND_SPLIT4;
        }
        if size > 3.0 {
            return dice_grid(8u, 8u);
        }
        return dice_grid(4u, 4u);
    }
    if size > 15.0 && depth < MAX_SPLIT_DEPTH {
        return split_direction(l);
    }
    if frame.single_dice_size != 0u {
        return dice_grid(16u, 16u);
    }
    if bbox {
        // The thesis's square grids of 16, 8 or 4 points.
        if size > 7.0 {
            return dice_grid(16u, 16u);
        }
        if size > 3.0 {
            return dice_grid(8u, 8u);
        }
        return dice_grid(4u, 4u);
    }
    // As many micropolygons along u and along v as the shading rate asks
    // (Aqsis and prman dice each direction on its own): a long thin patch
    // gets a long thin grid, a patch below the rate one micropolygon.
    var segments = clamp(ceil(l / mp), vec2<f32>(1.0), vec2<f32>(15.0));
    if quadric {
        // arcs get a segment per eighth of a turn at least, so that a
        // small sphere, disk or point is a polygon, not a sliver
        segments = min(max(segments, ceil(quadric_turns(it) * 8.0 - 1e-3)), vec2<f32>(15.0));
    }
    return dice_grid(u32(segments.x) + 1u, u32(segments.y) + 1u);
}

// The two halves of a split item.
// A split child's info: one level deeper, one more eye split if it was one.
fn split_info(it: WorkItem, decision: u32) -> u32 {
    let eye = (decision & BOUND_EYE_SPLIT) != 0u;
    let depth = ((it.info >> 8u) & 0xffu) + 1u;
    var eyes = it.info & 0xffu;
    if eye {
        eyes += 1u;
    }
    return (depth << 8u) | eyes;
}

fn split_children(it: WorkItem, decision: u32) -> array<WorkItem, 2> {
    var a = it;
    var b = it;
    let info = split_info(it, decision);
    a.info = info;
    b.info = info;
    if (decision & 7u) == BOUND_SPLIT_U {
        let m = 0.5 * (it.u0 + it.u1);
        a.u1 = m;
        b.u0 = m;
    } else {
        let m = 0.5 * (it.v0 + it.v1);
        a.v1 = m;
        b.v0 = m;
    }
    return array<WorkItem, 2>(a, b);
}
