// The persistent megakernel: every workgroup loops over the stage queues,
// claiming batches, until the frame is done or its slice budget is spent.
// lavapipe stops any invocation after 65,535 loop back-edges, so a slice
// tracks the iterations it spent and yields well before; the host relaunches
// slices until `control.outstanding` is zero. A workgroup's unfinished claims
// survive the relaunch in `wg_state`.

@group(0) @binding(10) var<storage, read_write> wg_state: array<vec2<u32>>;

const ACTION_IDLE: u32 = 0u;
const ACTION_WORK: u32 = 1u;
const ACTION_DONE: u32 = 2u;

// Back-edges a slice may spend, and the most one step can spend (a clamped
// micropolygon, the light loop, the bound loops). RSL shaders make a step's
// cost scene-dependent: a slice also stops when twice the costliest step it
// has seen would not fit. The counts are estimates (library and driver
// loops are not all counted), so the budget keeps a wide margin below
// lavapipe's 65,535: at 30,000 the RSL default scene and uteapot with
// wood2 lost a grid (an invocation stopped mid-step) in about a third of
// their renders (2026-12-21, lavapipe, Mesa 22.3.6); at 10,000 none did
// in 15 renders. GPUs have no such wall and keep the larger budget (fewer
// slices, so fewer host round trips).
#ifdef CPU_ADAPTER
const EDGE_BUDGET: u32 = 10000u;
#else
const EDGE_BUDGET: u32 = 30000u;
#endif
const MAX_STEP_EDGES: u32 = 1700u;
// A slice's first guess of a step's cost: RSL dice steps cost far more than
// built-in ones, and a slice learns their cost only after the first.
#ifdef RSL
const FIRST_STEP_EDGES: u32 = 7500u;
#else
const FIRST_STEP_EDGES: u32 = MAX_STEP_EDGES;
#endif
// Consecutive idle steps after which a workgroup without claims ends its
// slice early. A workgroup that holds a claimed batch whose first slot is
// not ready yet keeps waiting (up to the edge budget): nobody else may take
// those slots, so leaving would stall them until the next slice (measured
// on the H100: a chain of splits at an extraordinary vertex took 3 to 7
// slices and 3x the time). Usually the slot's producer is mid-step; a batch
// claimed past the reservation (two claims racing in `decide`) waits for
// later producers or, at worst, spends the slice's edge budget.
const IDLE_LIMIT: u32 = 256u;

var<workgroup> wg_pending: array<vec2<u32>, 4>;
var<workgroup> wg_action: vec4<u32>;
var<workgroup> wg_first_unready: atomic<u32>;
var<workgroup> wg_ready_count: u32;
var<workgroup> wg_edges: atomic<u32>;
var<workgroup> wg_edges_seen: u32;
// the largest per-lane cost of the current step
var<workgroup> wg_step_cost: atomic<u32>;
var<workgroup> wg_step_cost_seen: u32;

fn claim_batch_size(q: u32, available: u32) -> u32 {
    let per_workgroup = (available + frame.num_workgroups - 1u) / frame.num_workgroups;
    return clamp(per_workgroup, 1u, min(available, items_per_step(q) * 4u));
}

// Run by invocation 0: claim new batches where none is pending, then pick the
// most downstream queue whose next pending slot is ready.
fn decide() {
    let cap = frame.queue_capacity;
    for (var q = 0u; q < NUM_QUEUES; q++) {
        if wg_pending[q].y == 0u {
            let reserved = min(atomicLoad(&control.reserve[q]), cap);
            let claimed = atomicLoad(&control.claim[q]);
            if reserved > claimed {
                let n = claim_batch_size(q, reserved - claimed);
                let start = atomicAdd(&control.claim[q], n);
                wg_pending[q] = vec2<u32>(start, n);
            }
        }
    }
    for (var k = 0u; k < NUM_QUEUES; k++) {
        let q = NUM_QUEUES - 1u - k;
        let pending = wg_pending[q];
        if pending.y > 0u && pending.x < cap && atomicLoad(&ready[slot(q, pending.x)]) != 0u {
            let n = min(pending.y, items_per_step(q));
            wg_action = vec4<u32>(ACTION_WORK, q, pending.x, n);
            atomicStore(&wg_first_unready, n);
            return;
        }
    }
    if atomicLoad(&control.outstanding) == 0u {
        wg_action = vec4<u32>(ACTION_DONE, 0u, 0u, 0u);
    } else {
        var holding = 0u;
        for (var q = 0u; q < NUM_QUEUES; q++) {
            holding |= u32(wg_pending[q].y > 0u);
        }
        wg_action = vec4<u32>(ACTION_IDLE, 0u, 0u, holding);
    }
}

@compute @workgroup_size(256)
fn megakernel(@builtin(local_invocation_index) lid: u32, @builtin(workgroup_id) wid: vec3<u32>) {
    if lid < NUM_QUEUES {
        wg_pending[lid] = wg_state[wid.x * NUM_QUEUES + lid];
    }
    workgroupBarrier();
    var edges = 0u;
    var step_max = FIRST_STEP_EDGES;
    var seen = 0u;
    var idle = 0u;
    var steps = 0u;
    var idle_steps = 0u;
    loop {
        edges += 12u;
        if lid == 0u {
            decide();
        }
        let action = workgroupUniformLoad(&wg_action);
        if action.x == ACTION_DONE {
            break;
        }
        if action.x == ACTION_IDLE {
            idle += 1u;
            idle_steps += 1u;
            // Uniform: `seen` is the workgroup's largest count at its last
            // step and every lane adds 12 per loop since (the lanes' own
            // `edges` differ, and lanes leaving the loop apart would break
            // the barriers).
            let holding = action.w != 0u;
            if (idle >= IDLE_LIMIT && !holding) || seen + 12u * idle + step_max > EDGE_BUDGET {
                break;
            }
            continue;
        }
        idle = 0u;
        steps += 1u;
        let q = action.y;
        let start = action.z;
        // The ready prefix of the pending batch.
        if lid < action.w && atomicLoad(&ready[slot(q, start + lid)]) == 0u {
            atomicMin(&wg_first_unready, lid);
        }
        // Acquire: the payloads behind the flags seen are visible after this.
        storageBarrier();
        workgroupBarrier();
        if lid == 0u {
            let n = atomicLoad(&wg_first_unready);
            wg_ready_count = n;
            wg_pending[q] = vec2<u32>(wg_pending[q].x + n, wg_pending[q].y - n);
            atomicStore(&wg_step_cost, 0u);
        }
        let n = workgroupUniformLoad(&wg_ready_count);
        let before = edges;
        if q == Q_SPLIT {
            edges += split_batch(lid, start, n);
        } else {
            edges += dice_batch(lid, q, start, n);
        }
        atomicMax(&wg_edges, edges);
        atomicMax(&wg_step_cost, edges - before);
        workgroupBarrier();
        if lid == 0u {
            wg_edges_seen = atomicLoad(&wg_edges);
            wg_step_cost_seen = atomicLoad(&wg_step_cost);
        }
        let now = workgroupUniformLoad(&wg_edges_seen);
        step_max = max(step_max, 2u * workgroupUniformLoad(&wg_step_cost_seen));
        seen = now;
        if now + step_max > EDGE_BUDGET {
            break;
        }
    }
    if lid == 0u {
        count_stat(ST_ITERATIONS, steps);
        count_stat(ST_IDLE, idle_steps);
    }
    workgroupBarrier();
    if lid < NUM_QUEUES {
        var pending = wg_pending[lid];
        if wg_action.x == ACTION_DONE {
            pending = vec2<u32>(0u);
        }
        wg_state[wid.x * NUM_QUEUES + lid] = pending;
    }
    flush_stats(lid);
}
