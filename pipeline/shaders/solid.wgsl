// Solid resolve stage (constructive solid geometry, RISpec SolidBegin):
// after the frame's stages, each sample's list of solid fragments
// (sample.wgsl) is sorted front to back and walked with every leaf's
// inside state; the first fragment at which its solid's state changes is
// the visible surface, and it joins the sample's ordinary z-test. The CPU
// reference is pipeline/src/solid.rs (`first_visible`).

#ifdef INT64
@group(0) @binding(8) var<storage, read_write> samples: array<atomic<u64>>;
#else
@group(0) @binding(8) var<storage, read_write> sample_depth: array<atomic<u32>>;
@group(0) @binding(9) var<storage, read_write> sample_colour: array<atomic<u32>>;
#endif
@group(0) @binding(21) var<storage, read_write> solid_fragments: array<atomic<u32>>;
// The solids: their count, a (first node word, node count) pair each, then
// the nodes in post-order: the operation in bits 0..1, its argument (leaf
// bit or child count) in bits 8..15.
@group(0) @binding(22) var<storage, read> solid_nodes: array<u32>;

const SOLID_OP_LEAF: u32 = 0u;
const SOLID_OP_UNION: u32 = 1u;
const SOLID_OP_INTERSECTION: u32 = 2u;
// Fragments one sample keeps (the nearest); list entries walked at most,
// so that a pathological sample stays within the loop budget.
const MAX_SAMPLE_FRAGMENTS: u32 = 16u;
const MAX_LIST_WALK: u32 = 1024u;

// Whether solid `s` contains a point inside the leaves of `inside`.
fn solid_contains(s: u32, inside: u32) -> bool {
    let first = solid_nodes[1u + 2u * s];
    let count = solid_nodes[2u + 2u * s];
    // a stack of values, the newest in bit 0
    var stack = 0u;
    for (var i = 0u; i < count; i++) {
        let node = solid_nodes[first + i];
        let op = node & 3u;
        let arg = (node >> 8u) & 0xffu;
        var v = false;
        if op == SOLID_OP_LEAF {
            v = ((inside >> arg) & 1u) != 0u;
        } else {
            // arg children (at most 31): the first is the highest bit
            let mask = (1u << arg) - 1u;
            let bits = stack & mask;
            stack = stack >> arg;
            if op == SOLID_OP_UNION {
                v = bits != 0u;
            } else if op == SOLID_OP_INTERSECTION {
                v = bits == mask;
            } else {
                v = ((bits >> (arg - 1u)) & 1u) != 0u && (bits & ((1u << (arg - 1u)) - 1u)) == 0u;
            }
        }
        stack = (stack << 1u) | select(0u, 1u, v);
    }
    return (stack & 1u) != 0u;
}

// Fragment order: depth, then info and colour, so that the list's order
// (which depends on execution order) does not matter.
fn fragment_before(d: u32, i: u32, c: u32, d2: u32, i2: u32, c2: u32) -> bool {
    if d != d2 {
        return d < d2;
    }
    if i != i2 {
        return i < i2;
    }
    return c < c2;
}

@compute @workgroup_size(16, 16)
fn resolve_solids(@builtin(global_invocation_id) gid: vec3<u32>) {
    let grid = frame.window_size;
    if gid.x >= grid.x || gid.y >= grid.y {
        return;
    }
    let index = gid.y * grid.x + gid.x;
    var head = atomicLoad(&solid_fragments[index]);
    if head == 0u {
        return;
    }
    let heads = grid.x * grid.y;
    var depth: array<u32, MAX_SAMPLE_FRAGMENTS>;
    var info: array<u32, MAX_SAMPLE_FRAGMENTS>;
    var colour: array<u32, MAX_SAMPLE_FRAGMENTS>;
    var n = 0u;
    var crowded = false;
    for (var walked = 0u; walked < MAX_LIST_WALK && head != 0u; walked++) {
        let base = heads + 4u * (head - 1u);
        let d = atomicLoad(&solid_fragments[base]);
        let c = atomicLoad(&solid_fragments[base + 1u]);
        let f = atomicLoad(&solid_fragments[base + 2u]);
        head = atomicLoad(&solid_fragments[base + 3u]);
        var k = n;
        if n == MAX_SAMPLE_FRAGMENTS {
            crowded = true;
            if !fragment_before(d, f, c, depth[n - 1u], info[n - 1u], colour[n - 1u]) {
                continue;
            }
            k = n - 1u;
        } else {
            n += 1u;
        }
        while k > 0u && fragment_before(d, f, c, depth[k - 1u], info[k - 1u], colour[k - 1u]) {
            depth[k] = depth[k - 1u];
            info[k] = info[k - 1u];
            colour[k] = colour[k - 1u];
            k -= 1u;
        }
        depth[k] = d;
        info[k] = f;
        colour[k] = c;
    }
    crowded = crowded || head != 0u;

    // The solids met at this sample: their leaves' states. A leaf's state
    // before its first fragment is inferred from it: leaving means the
    // ray started inside (an open surface, or the eye inside).
    var solid_id: array<u32, MAX_SAMPLE_FRAGMENTS>;
    var known: array<u32, MAX_SAMPLE_FRAGMENTS>;
    var state: array<u32, MAX_SAMPLE_FRAGMENTS>;
    var slot_of: array<u32, MAX_SAMPLE_FRAGMENTS>;
    var solids = 0u;
    for (var j = 0u; j < n; j++) {
        let id = (info[j] & SOLID_ID_MASK) - 1u;
        let s = id >> 5u;
        var slot = 0u;
        while slot < solids && solid_id[slot] != s {
            slot += 1u;
        }
        if slot == solids {
            solid_id[slot] = s;
            known[slot] = 0u;
            state[slot] = 0u;
            solids += 1u;
        }
        slot_of[j] = slot;
        let bit = 1u << (id & 31u);
        if (known[slot] & bit) == 0u {
            known[slot] |= bit;
            if (info[j] & SOLID_FRAGMENT_ENTERING) == 0u {
                state[slot] |= bit;
            }
        }
    }
    var winner = n;
    for (var j = 0u; j < n; j++) {
        let slot = slot_of[j];
        let s = solid_id[slot];
        let bit = 1u << (((info[j] & SOLID_ID_MASK) - 1u) & 31u);
        let before = solid_contains(s, state[slot]);
        if (info[j] & SOLID_FRAGMENT_ENTERING) != 0u {
            state[slot] |= bit;
        } else {
            state[slot] &= ~bit;
        }
        // A change the transparency test dropped lets the ray go on.
        if solid_contains(s, state[slot]) != before && (info[j] & SOLID_FRAGMENT_COVERED) != 0u {
            winner = j;
            break;
        }
    }
    atomicAdd(&control.stats[ST_SOLID_SAMPLES], 1u);
    if crowded {
        atomicAdd(&control.stats[ST_SOLID_CROWDED], 1u);
    }
    if winner == n {
        return;
    }
#ifdef INT64
    let key = (u64(depth[winner]) << 32u) | u64(colour[winner]);
    atomicMax(&samples[index], ~key);
#else
    // Between the fallback's depth pass and its colour pass: the depth
    // joins the z-test, and the colour where it won (the colour pass then
    // adds equal-depth colours of other surfaces, smaller first).
    let d = ~depth[winner];
    atomicMax(&sample_depth[index], d);
    if atomicLoad(&sample_depth[index]) == d {
        atomicMax(&sample_colour[index], ~colour[winner]);
    }
#endif
}
