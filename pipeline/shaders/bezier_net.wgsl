// Bezier nets (the knot spans of a NuPatch of order above 4; pipeline/src/
// bezier_net.rs): table patches whose ring is their (p + 1) x (q + 1)
// control net, diced by the table path's dice rows. A net splits into its
// four de Casteljau quarters separably, in place in each child's ring:
// every row of the net is copied into the child and halved along s, then
// every column halved along t. That costs O(n^3) per child where rows over
// the ring would cost O(n^4), and it goes in units (one row or one column
// of one child) of bounded cost, so that a net of any order splits over as
// many steps as it needs without one invocation passing lavapipe's loop
// wall: an unfinished split goes back to the split queue carrying its
// progress and the pools it reserved (`net_split_plan`).
//
// Values are kept relative to the parent's first ring point while they are
// averaged (as apply_row sums), so rounding follows the net's size, not its
// distance from the camera; siblings compute their shared edges with the
// same operations on the same values, bit for bit.

// The target cost of one split step's units (back-edges).
const NET_STEP_EDGES: u32 = 1500u;
// An item's u0 word while its split is under way: the next unit (the
// exponent bit keeps the float normal, so no device flushes it).
const NET_PENDING: u32 = 0x40000000u;
const NET_VALUE_MASK: u32 = 0x3fffffffu;

// Ring index of point (i, j) of a (p, q) net: its corners (0, 0), (p, 0),
// (p, q), (0, q) first, then the others row by row (bezier_net.rs
// ring_order).
fn net_ring_index(p: u32, q: u32, i: u32, j: u32) -> u32 {
    if (i == 0u || i == p) && (j == 0u || j == q) {
        if j == 0u {
            return select(0u, 1u, i == p);
        }
        return select(3u, 2u, i == p);
    }
    let l = j * (p + 1u) + i;
    // the corners before l in row order: (0, 0), (p, 0), (0, q)
    let before = 1u + select(0u, 1u, l > p) + select(0u, 1u, l > q * (p + 1u));
    return 4u + l - before;
}

// Where child c of a (p, q) net keeps point (a, b) of its quadrant, (a, b)
// in the parent's own frame: the child's own (s, t) are turned c quarter
// turns (subdiv.wgsl), so an odd child is a (q, p) net.
fn net_child_index(p: u32, q: u32, c: u32, a: u32, b: u32) -> u32 {
    switch c {
        case 1u: { return net_ring_index(q, p, b, p - a); }
        case 2u: { return net_ring_index(p, q, p - a, q - b); }
        case 3u: { return net_ring_index(q, p, q - b, a); }
        default: { return net_ring_index(p, q, a, b); }
    }
}

// A net configuration keeps its degrees (p | q << 16) where other table
// configurations keep their child rows, which a net has none of.
const CFG_NET_DEGREES: u32 = CFG_ROWS;

fn net_degrees(pa: Patch) -> vec2<u32> {
    let d = subdiv_tables[pa.config + CFG_NET_DEGREES];
    return vec2<u32>(d & 0xffffu, d >> 16u);
}

// Units of a (p, q) net's split: per child, q + 1 rows then p + 1 columns.
fn net_units(d: vec2<u32>) -> u32 {
    return 4u * (d.x + d.y + 2u);
}

// Units per step: as many as fit NET_STEP_EDGES, at least one.
fn net_units_per_step(d: vec2<u32>) -> u32 {
    let row = d.x + 1u + d.x * (d.x + 1u) / 2u;
    let column = d.y + 1u + d.y * (d.y + 1u) / 2u;
    return max(1u, NET_STEP_EDGES / max(row, column));
}

struct NetSplit {
    // whether the item is a net being split
    is_net: bool,
    // the units this step runs, [first, to)
    first: u32,
    to: u32,
    // whether they finish the split
    last: bool,
}

// The part of a split table item `it` this step does, if it is a net.
fn net_split_plan(it: WorkItem, pa: Patch) -> NetSplit {
    var plan = NetSplit(false, 0u, 0u, true);
    if pa.kind != PATCH_TABLE_BEZIER {
        return plan;
    }
    let d = net_degrees(pa);
    let total = net_units(d);
    let word = bitcast<u32>(it.u0);
    plan.is_net = true;
    plan.first = select(0u, word & NET_VALUE_MASK, (word & NET_PENDING) != 0u);
    plan.to = min(total, plan.first + net_units_per_step(d));
    plan.last = plan.to == total;
    return plan;
}

// The pools an unfinished split reserved (records, ring points).
fn net_split_pools(it: WorkItem) -> vec2<u32> {
    return vec2<u32>(bitcast<u32>(it.u1), bitcast<u32>(it.v0)) & vec2<u32>(NET_VALUE_MASK);
}

// `it` carrying its split's progress: the next unit and its pools.
fn net_split_pending(it: WorkItem, next: u32, pools: vec2<u32>) -> WorkItem {
    var out = it;
    out.u0 = bitcast<f32>(NET_PENDING | next);
    out.u1 = bitcast<f32>(NET_PENDING | pools.x);
    out.v0 = bitcast<f32>(NET_PENDING | pools.y);
    return out;
}

// Runs units [first, to) of net patch `pi`'s split into the children's
// rings from `ring` (child c's at ring + c n); returns the loop iterations.
fn net_split_units(pi: u32, ring: u32, first: u32, to: u32) -> u32 {
    let pr = patch_ref(pi);
    let pa = patches[pr.x];
    let d = net_degrees(pa);
    let p = d.x;
    let q = d.y;
    let n = (p + 1u) * (q + 1u);
    let origin = instance_homogeneous(pr.y, subdiv_points[pa.ring]);
    var cost = 0u;
    for (var u = first; u < to; u++) {
        let c = u / (p + q + 2u);
        let r = u % (p + q + 2u);
        let child = ring + c * n;
        if r <= q {
            // row j: copied from the parent, then halved along s
            let j = r;
            for (var a = 0u; a <= p; a++) {
                let h = instance_homogeneous(pr.y, subdiv_points[pa.ring + net_ring_index(p, q, a, j)]);
                subdiv_points[child + net_child_index(p, q, c, a, j)] = h - origin;
            }
            if c == 1u || c == 2u {
                for (var k = 1u; k <= p; k++) {
                    for (var a = 0u; a + k <= p; a++) {
                        let x = child + net_child_index(p, q, c, a, j);
                        let y = child + net_child_index(p, q, c, a + 1u, j);
                        subdiv_points[x] = 0.5 * (subdiv_points[x] + subdiv_points[y]);
                    }
                }
            } else {
                for (var k = 1u; k <= p; k++) {
                    for (var a = p; a >= k; a--) {
                        let x = child + net_child_index(p, q, c, a - 1u, j);
                        let y = child + net_child_index(p, q, c, a, j);
                        subdiv_points[y] = 0.5 * (subdiv_points[x] + subdiv_points[y]);
                    }
                }
            }
            cost += p + 1u + p * (p + 1u) / 2u;
        } else {
            // column i: halved along t, then moved back from the origin
            let i = r - q - 1u;
            if c >= 2u {
                for (var k = 1u; k <= q; k++) {
                    for (var b = 0u; b + k <= q; b++) {
                        let x = child + net_child_index(p, q, c, i, b);
                        let y = child + net_child_index(p, q, c, i, b + 1u);
                        subdiv_points[x] = 0.5 * (subdiv_points[x] + subdiv_points[y]);
                    }
                }
            } else {
                for (var k = 1u; k <= q; k++) {
                    for (var b = q; b >= k; b--) {
                        let x = child + net_child_index(p, q, c, i, b - 1u);
                        let y = child + net_child_index(p, q, c, i, b);
                        subdiv_points[y] = 0.5 * (subdiv_points[x] + subdiv_points[y]);
                    }
                }
            }
            for (var b = 0u; b <= q; b++) {
                let x = child + net_child_index(p, q, c, i, b);
                subdiv_points[x] = subdiv_points[x] + origin;
            }
            cost += q + 1u + q * (q + 1u) / 2u;
        }
    }
    return cost;
}
