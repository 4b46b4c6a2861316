// Bound-and-split step over a batch of split-queue items: each invocation
// bounds one item and emits its two halves (a Bezier split), its four
// children (a table patch's Catmull-Clark step, with records and rings
// from the pools), or itself (dice). Returns the loop iterations spent,
// for the back-edge budget.

var<workgroup> wg_pool_count: array<atomic<u32>, 2>;
var<workgroup> wg_pool_base: array<u32, 2>;

// Called by every invocation together: reserves `records` patch records
// and `points` ring points for this invocation (one atomicAdd per pool and
// workgroup); returns the first of each, as absolute indices.
fn pool_reserve(lid: u32, records: u32, points: u32) -> vec2<u32> {
    var local = vec2<u32>(0u);
    if records > 0u {
        local.x = atomicAdd(&wg_pool_count[0], records);
        local.y = atomicAdd(&wg_pool_count[1], points);
    }
    workgroupBarrier();
    if lid == 0u {
        let r = atomicExchange(&wg_pool_count[0], 0u);
        let p = atomicExchange(&wg_pool_count[1], 0u);
        if r > 0u {
            wg_pool_base[0] = frame.patch_base + atomicAdd(&control.patch_alloc, r);
            wg_pool_base[1] = frame.point_base + atomicAdd(&control.point_alloc, p);
        }
    }
    workgroupBarrier();
    return vec2<u32>(wg_pool_base[0], wg_pool_base[1]) + local;
}

fn split_batch(lid: u32, first: u32, count: u32) -> u32 {
    let live = lid < count;
    var decision = BOUND_CULL;
    var it: WorkItem;
    if live {
        it = items_split[first + lid];
        decision = bound_item(it);
    }
    var q_out = 0u;
    var n_out = 0u;
    let kind = decision & 7u;
    // a Bezier net splits over as many steps as its order needs
    // (bezier_net.wgsl): its first reserves the pools, its last emits
    var net = NetSplit(false, 0u, 0u, true);
    if live && kind == BOUND_SPLIT4 {
        net = net_split_plan(it, patches[patch_record(it.patch_index)]);
    }
    // the stages' counts count a net's split once
    let fresh = net.first == 0u;
    let once = select(0u, 1u, fresh);
    if live {
        count_stat(ST_BOUNDS, once);
        if kind == BOUND_SPLIT_U || kind == BOUND_SPLIT_V {
            q_out = Q_SPLIT;
            n_out = 2u;
            count_stat(ST_SPLITS, 1u);
        } else if kind == BOUND_SPLIT4 {
            q_out = Q_SPLIT;
            n_out = 4u;
            count_stat(ST_SPLITS, once);
            count_stat(ST_TABLE_SPLITS, once);
        } else if kind == BOUND_DICE16 {
            q_out = Q_DICE16;
            n_out = 1u;
        } else if kind == BOUND_DICE8 {
            q_out = Q_DICE8;
            n_out = 1u;
        } else if kind == BOUND_DICE4 {
            q_out = Q_DICE4;
            n_out = 1u;
        } else if kind == BOUND_EYE_DROP {
            count_stat(ST_EYE_DROPS, 1u);
        } else {
            count_stat(ST_CULLED, 1u);
        }
    }
    let convert = frame.subdiv_convert != 0u;
    var points = 0u;
    if n_out == 4u && fresh {
        points = table_child_points(it.patch_index, convert);
    }
    var pool = pool_reserve(lid, select(0u, 4u, n_out == 4u && fresh), points);
    // A full pool drops the children (dead items keep the queue protocol)
    // and asks for a re-run with larger pools.
    let fits = !fresh || (pool.x + 4u <= frame.patch_capacity && pool.y + points <= frame.point_capacity);
    if !fresh {
        pool = net_split_pools(it);
    }
    var cost = 56u;
    if net.is_net && fits {
        cost += net_split_units(it.patch_index, pool.y, net.first, net.to);
        if !net.last {
            n_out = 1u;
        }
    }
    let first_out = emit_reserve(lid, q_out, n_out);
    if n_out == 1u && net.is_net && !net.last {
        emit_store(q_out, first_out, net_split_pending(it, net.to, pool));
    } else if n_out == 4u {
        let info = split_info(it, decision);
        var ring = pool.y;
        for (var c = 0u; c < 4u; c++) {
            var child = WorkItem(pool.x + c, info, 0.0, 1.0, 0.0, 1.0);
            if fits {
                cost += write_table_child(it.patch_index, c, pool.x + c, ring, convert);
                let pa = patches[patch_record(it.patch_index)];
                if child_converts(pa, c, convert) {
                    count_stat(ST_TABLE_TO_BEZIER, 1u);
                } else {
                    ring += table_child_ring(pa, c, convert);
                }
            } else {
                child = WorkItem(it.patch_index, ITEM_DEAD, 0.0, 1.0, 0.0, 1.0);
            }
            emit_store(q_out, first_out + c, child);
        }
        if !fits {
            atomicOr(&control.failure, FAIL_QUEUE_OVERFLOW);
        }
    } else if n_out == 2u {
        let children = split_children(it, decision);
        emit_store(q_out, first_out, children[0]);
        emit_store(q_out, first_out + 1u, children[1]);
    } else if n_out == 1u {
        var diced = it;
        diced.info = (it.info & ~ITEM_GRID_MASK) | (decision & ITEM_GRID_MASK);
        emit_store(q_out, first_out, diced);
    }
    emit_publish(lid, q_out, first_out, n_out, count);
    // sub_patch, bound and split loops: 4 + 4 + 16 + 16 + 12 + 4; a table
    // patch's ring loops and child rows on top
    let record = patch_record(it.patch_index);
    if live && is_table(patches[record].kind) {
        cost += 2u * subdiv_tables[patches[record].config + CFG_N];
    }
    // a quadric's grid and hull loops
    if live && is_quadric(patches[record].kind) {
        cost += 48u;
    }
    return cost;
}
