// Bound-and-split step over a batch of split-queue items: each invocation
// bounds one item and emits its two halves (split) or itself (dice).
// Returns the loop iterations spent, for the back-edge budget.

fn split_batch(lid: u32, first: u32, count: u32) -> u32 {
    let live = lid < count;
    var decision = BOUND_CULL;
    var it: WorkItem;
    if live {
        it = items[slot(Q_SPLIT, first + lid)];
        decision = bound_item(it);
    }
    var q_out = 0u;
    var n_out = 0u;
    let kind = decision & 7u;
    if live {
        count_stat(ST_BOUNDS, 1u);
        if kind == BOUND_SPLIT_U || kind == BOUND_SPLIT_V {
            q_out = Q_SPLIT;
            n_out = 2u;
            count_stat(ST_SPLITS, 1u);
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
    let first_out = emit_reserve(lid, q_out, n_out);
    if n_out == 2u {
        let children = split_children(it, decision);
        emit_store(q_out, first_out, children[0]);
        emit_store(q_out, first_out + 1u, children[1]);
    } else if n_out == 1u {
        emit_store(q_out, first_out, it);
    }
    emit_publish(lid, q_out, first_out, n_out, count);
    // sub_patch, bound and split loops: 4 + 4 + 16 + 16 + 12 + 4
    return 56u;
}
