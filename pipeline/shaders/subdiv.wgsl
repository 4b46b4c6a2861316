// Table patches: Catmull-Clark faces (any valence, creases, corners,
// boundaries) split and diced by linear maps over their ring of control
// points (pipeline/src/subdiv_gpu/tables.rs makes the tables with the f64
// reference). A table patch's record holds its ring's first point in
// `subdiv_points` and its configuration's header in `subdiv_tables`:
//
//   header + 0: ring size n          header + 1: PATCH_TABLE_* kind
//   header + 2, 3: dice tables at 4x4 and 8x8 points
//   header + 4 + c: child c's configuration
//   header + 8 + c: child c's ring rows (child n of them, in ring order)
//   header + 12 + c: child c's 16 Bezier points as rows over this ring, or
//                    NO_TABLE where child c is not a regular patch
//   row: [count, (ring index, weight) x count]
//   dice table: N*N row offsets (own (s, t) order, s fastest), each row
//               [count, (ring index, position, d/ds, d/dt weights) x count]
//
// Child c sits at the patch's own corner c with its (s, t) turned a quarter
// more per c (pipeline/src/cpu/subdiv/mod.rs); `rotation` relates a
// patch's own (s, t) to its axis-aligned (u, v) box in the base face, so
// grids and Bezier children are laid out along u and v like every patch.

@group(0) @binding(19) var<storage, read> subdiv_tables: array<u32>;
#ifdef COHERENT
@group(0) @binding(20) @coherent var<storage, read_write> subdiv_points: array<vec4<f32>>;
#else
@group(0) @binding(20) var<storage, read_write> subdiv_points: array<vec4<f32>>;
#endif

const CFG_N: u32 = 0u;
const CFG_KIND: u32 = 1u;
const CFG_DICE: u32 = 2u;
const CFG_CHILD: u32 = 4u;
const CFG_ROWS: u32 = 8u;
const CFG_BEZIER: u32 = 12u;
const NO_TABLE: u32 = 0xffffffffu;

fn table_weight(at: u32) -> f32 {
    return bitcast<f32>(subdiv_tables[at]);
}

// The box coordinates (in [0, 1]^2, along the box's u and v) of a point of
// the patch's own (s, t) square, `m` = 1 (or the grid's last index).
fn own_to_box(r: u32, s: f32, t: f32, m: f32) -> vec2<f32> {
    switch r {
        case 1u: { return vec2<f32>(m - t, s); }
        case 2u: { return vec2<f32>(m - s, m - t); }
        case 3u: { return vec2<f32>(t, m - s); }
        default: { return vec2<f32>(s, t); }
    }
}

// The inverse: own (s, t) of box point (a, b).
fn box_to_own(r: u32, a: f32, b: f32, m: f32) -> vec2<f32> {
    switch r {
        case 1u: { return vec2<f32>(b, m - a); }
        case 2u: { return vec2<f32>(m - a, m - b); }
        case 3u: { return vec2<f32>(m - b, a); }
        default: { return vec2<f32>(a, b); }
    }
}

struct RowSum {
    // homogeneous: (x w, y w, z w, w); w = 1 on subdivision rings
    p: vec4<f32>,
    // the word after the row
    next: u32,
}

// Σ weight × ring point over the row at `at` (an affine combination: the
// weights sum to 1), summed relative to the ring's first point so that
// rounding follows the ring's size, not its distance from the camera.
// Ring points are homogeneous (rational Bezier nets; w = 1 elsewhere).
fn apply_row(at: u32, ring: u32) -> RowSum {
    let count = subdiv_tables[at];
    let origin = subdiv_points[ring];
    var p = vec4<f32>(0.0);
    for (var k = 0u; k < count; k++) {
        let e = at + 1u + 2u * k;
        p += table_weight(e + 1u) * (subdiv_points[ring + subdiv_tables[e]] - origin);
    }
    return RowSum(origin + p, at + 1u + 2u * count);
}

// Ring point i of a ring as a point (divided by its weight).
fn ring_point(ring: u32, i: u32) -> vec3<f32> {
    let h = subdiv_points[ring + i];
    return h.xyz / h.w;
}

// The axis-aligned box of a table patch's ring (its surface lies in the
// ring's convex hull: the limit surface of a subdivision ring, a Bezier
// net with positive weights), as the 8 corners twice (the Bezier stages'
// 16-point hull shape).
// (`inst`: the object instance whose camera space it is in, or NO_INSTANCE.)
fn table_hull(pa: Patch, inst: u32, widen: f32) -> array<vec3<f32>, 16> {
    let n = subdiv_tables[pa.config + CFG_N];
    var lo = instance_point(inst, ring_point(pa.ring, 0u));
    var hi = lo;
    for (var i = 1u; i < n; i++) {
        let p = instance_point(inst, ring_point(pa.ring, i));
        lo = min(lo, p);
        hi = max(hi, p);
    }
    return box_corners(lo - vec3<f32>(widen), hi + vec3<f32>(widen));
}

// The eight corners of box [lo, hi], twice (the 16-point hull shape the
// bound stage takes).
fn box_corners(lo: vec3<f32>, hi: vec3<f32>) -> array<vec3<f32>, 16> {
    var out: array<vec3<f32>, 16>;
    for (var i = 0u; i < 16u; i++) {
        out[i] = select(lo, hi, vec3<bool>((i & 1u) != 0u, (i & 2u) != 0u, (i & 4u) != 0u));
    }
    return out;
}

// The raster-space lengths of the inner face's control polygon along the
// patch's own s and t (its corners are ring points 0..3; a Bezier net's
// corner points).
fn table_lengths(pa: Patch, inst: u32) -> vec2<f32> {
    let p0 = project(instance_point(inst, ring_point(pa.ring, 0u))).xy;
    let p1 = project(instance_point(inst, ring_point(pa.ring, 1u))).xy;
    let p2 = project(instance_point(inst, ring_point(pa.ring, 2u))).xy;
    let p3 = project(instance_point(inst, ring_point(pa.ring, 3u))).xy;
    return vec2<f32>(max(length(p1 - p0), length(p2 - p3)), max(length(p3 - p0), length(p2 - p1)));
}

// Position and derivatives along the box's u and v (over the whole box) of
// grid point (i, k) of an n x n grid (4 or 8) of table patch `pi`; `cost`
// gets the loop iterations.
struct TablePoint {
    sp: SurfacePoint,
    cost: u32,
}

fn evaluate_table(pi: u32, n: u32, i: u32, k: u32) -> TablePoint {
    let pr = patch_ref(pi);
    let pa = patches[pr.x];
    let m = f32(n - 1u);
    let own = box_to_own(pa.rotation, f32(i), f32(k), m);
    let d = select(1u, 0u, n == 4u);
    let table = subdiv_tables[pa.config + CFG_DICE + d];
    let at = subdiv_tables[table + u32(own.y) * n + u32(own.x)];
    let count = subdiv_tables[at];
    // relative to the ring's first point (see apply_row), homogeneous
    let origin = subdiv_points[pa.ring];
    var h = vec4<f32>(0.0);
    var hs = vec4<f32>(0.0);
    var ht = vec4<f32>(0.0);
    for (var e = 0u; e < count; e++) {
        let w = at + 1u + 4u * e;
        let c = subdiv_points[pa.ring + subdiv_tables[w]] - origin;
        h += table_weight(w + 1u) * c;
        hs += table_weight(w + 2u) * c;
        ht += table_weight(w + 3u) * c;
    }
    // the derivative weights sum to 0: the origin adds to h only
    h += origin;
    // P = X / w, dP = (dX - P dw) / w (w = 1 on subdivision rings)
    let p = h.xyz / h.w;
    let ps = (hs.xyz - p * hs.w) / h.w;
    let pt = (ht.xyz - p * ht.w) / h.w;
    // d/du, d/dv of the box from d/ds, d/dt (box_to_own's derivatives)
    var du = ps;
    var dv = pt;
    switch pa.rotation {
        case 1u: { du = -pt; dv = ps; }
        case 2u: { du = -ps; dv = -pt; }
        case 3u: { du = pt; dv = -ps; }
        default: {}
    }
    // an instance's: evaluated in the prototype's space, then moved
    let sp = SurfacePoint(instance_point(pr.y, p), instance_vector(pr.y, du), instance_vector(pr.y, dv));
    return TablePoint(sp, count);
}

// The corner colours of sub-box [a0, a1] x [b0, b1] (box coordinates) of a
// patch.
fn sub_box_cs(cs: array<vec4<f32>, 4>, a0: f32, a1: f32, b0: f32, b1: f32) -> array<vec4<f32>, 4> {
    return array<vec4<f32>, 4>(
        vec4<f32>(patch_color(cs, a0, b0), 1.0), vec4<f32>(patch_color(cs, a1, b0), 1.0),
        vec4<f32>(patch_color(cs, a0, b1), 1.0), vec4<f32>(patch_color(cs, a1, b1), 1.0));
}

// The corner texture coordinates of sub-box [a0, a1] x [b0, b1] (box
// coordinates) of a patch.
fn sub_box_st(pa: Patch, a0: f32, a1: f32, b0: f32, b1: f32) -> array<vec4<f32>, 2> {
    let at = array<vec2<f32>, 4>(vec2<f32>(a0, b0), vec2<f32>(a1, b0), vec2<f32>(a0, b1), vec2<f32>(a1, b1));
    var st: array<vec2<f32>, 4>;
    for (var c = 0u; c < 4u; c++) {
        let x = at[c];
        st[c] = mix(mix(pa.st[0].xy, pa.st[0].zw, x.x), mix(pa.st[1].xy, pa.st[1].zw, x.x), x.y);
    }
    return array<vec4<f32>, 2>(vec4<f32>(st[0], st[1]), vec4<f32>(st[2], st[3]));
}

// Whether child c of table patch `pa` becomes a Bezier patch: a regular
// child, with `convert`, of a patch without primitive-variable channels
// (a Bezier patch has no ring to carry them).
fn child_converts(pa: Patch, c: u32, convert: bool) -> bool {
    return convert && patch_channels(pa.flags) == 0u && subdiv_tables[pa.config + CFG_BEZIER + c] != NO_TABLE;
}

// Ring points child c of table patch `pa` needs (its ring and one ring per
// channel; none if it becomes a Bezier patch).
fn table_child_ring(pa: Patch, c: u32, convert: bool) -> u32 {
    if child_converts(pa, c, convert) {
        return 0u;
    }
    return subdiv_tables[subdiv_tables[pa.config + CFG_CHILD + c] + CFG_N] * (1u + patch_channels(pa.flags));
}

// Ring points the children of table patch `pi` need.
fn table_child_points(pi: u32, convert: bool) -> u32 {
    let pa = patches[patch_record(pi)];
    var total = 0u;
    for (var c = 0u; c < 4u; c++) {
        total += table_child_ring(pa, c, convert);
    }
    return total;
}

// Channel `ch` of table patch `pi` at grid point (i, k) of an n x n grid:
// its ring of values (behind the ring of points) through the dice table,
// as evaluate_table takes the position.
fn table_channel(pi: u32, n: u32, i: u32, k: u32, ch: u32) -> vec3<f32> {
    let pa = patches[patch_record(pi)];
    let own = box_to_own(pa.rotation, f32(i), f32(k), f32(n - 1u));
    let d = select(1u, 0u, n == 4u);
    let table = subdiv_tables[pa.config + CFG_DICE + d];
    let at = subdiv_tables[table + u32(own.y) * n + u32(own.x)];
    let count = subdiv_tables[at];
    let ring = pa.ring + subdiv_tables[pa.config + CFG_N] * (1u + ch);
    let origin = subdiv_points[ring];
    var h = vec4<f32>(0.0);
    for (var e = 0u; e < count; e++) {
        let w = at + 1u + 4u * e;
        h += table_weight(w + 1u) * (subdiv_points[ring + subdiv_tables[w]] - origin);
    }
    h += origin;
    return h.xyz / h.w;
}

// Writes child `c` of table patch `pi` as record `index` (its ring, if it
// stays a table patch, from point `ring`); returns the loop iterations.
// An object instance's child is written in the instance's camera space,
// a record of its own (concrete: it needs no instance to be read).
fn write_table_child(pi: u32, c: u32, index: u32, ring: u32, convert: bool) -> u32 {
    let pr = patch_ref(pi);
    let pa = patches[pr.x];
    let cfg = pa.config;
    // The child's quadrant of the box: the one at the parent's own corner c.
    let corner = own_to_box(pa.rotation, f32(c == 1u || c == 2u), f32(c >= 2u), 1.0);
    let a0 = 0.5 * corner.x;
    let b0 = 0.5 * corner.y;
    var child: Patch;
    let span = vec2<f32>(pa.uv.y - pa.uv.x, pa.uv.w - pa.uv.z);
    child.uv = vec4<f32>(pa.uv.x + span.x * a0, pa.uv.x + span.x * (a0 + 0.5), pa.uv.z + span.y * b0, pa.uv.z + span.y * (b0 + 0.5));
    child.st = sub_box_st(pa, a0, a0 + 0.5, b0, b0 + 0.5);
    child.cs = sub_box_cs(pa.cs, a0, a0 + 0.5, b0, b0 + 0.5);
    child.attributes = patch_attributes(pi);
    child.source = pa.source;
    // the root's primitive variables: the child reads them at its place
    // in the root (rsl_glue.wgsl rsl_primvar_table_setup)
    child.primvars = pa.primvars;
    let rotation = (pa.rotation + c) & 3u;
    var cost = 0u;
    let bezier = subdiv_tables[cfg + CFG_BEZIER + c];
    if child_converts(pa, c, convert) {
        // The 16 Bezier points, in own order, placed along the box's axes.
        child.kind = PATCH_SUBDIV_BEZIER;
        child.config = NO_TABLE;
        child.ring = NO_TABLE;
        var at = bezier;
        for (var o = 0u; o < 16u; o++) {
            let r = apply_row(at, pa.ring);
            cost += subdiv_tables[at];
            at = r.next;
            let b = own_to_box(rotation, f32(o % 4u), f32(o / 4u), 3.0);
            let h = instance_homogeneous(pr.y, r.p);
            child.cp[u32(b.y) * 4u + u32(b.x)] = vec4<f32>(h.xyz / h.w, 1.0);
        }
    } else {
        let child_cfg = subdiv_tables[cfg + CFG_CHILD + c];
        child.kind = subdiv_tables[child_cfg + CFG_KIND];
        child.config = child_cfg;
        child.ring = ring;
        child.rotation = rotation;
        let m = subdiv_tables[child_cfg + CFG_N];
        let n = subdiv_tables[cfg + CFG_N];
        // the points, then each channel's values by the same rows (the
        // values stay in the prototype's space)
        let channels = patch_channels(pa.flags);
        child.flags = pa.flags & (PATCH_CHANNELS_MASK << PATCH_CHANNELS_SHIFT);
        // a Bezier net's children have their rings already
        // (bezier_net.wgsl net_split_units)
        let rows = select(channels + 1u, 0u, pa.kind == PATCH_TABLE_BEZIER);
        for (var ch = 0u; ch < rows; ch++) {
            var at = subdiv_tables[cfg + CFG_ROWS + c];
            for (var j = 0u; j < m; j++) {
                let r = apply_row(at, pa.ring + n * ch);
                cost += subdiv_tables[at];
                at = r.next;
                subdiv_points[ring + m * ch + j] = select(r.p, instance_homogeneous(pr.y, r.p), ch == 0u);
            }
        }
    }
    patches[index] = child;
    return cost + 16u;
}
