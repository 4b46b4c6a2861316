// Frame start: the split queue already holds one item per input patch
// (copied by the host); rebase them to the batch's records (a batch's
// records are at the front of the patch pool; gpu/batches.rs), mark them
// ready and count them outstanding.

@compute @workgroup_size(256)
fn init_frame(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if i < frame.batch_records && frame.point_offset != 0u {
        let kind = patches[i].kind;
        if is_table(kind) && patches[i].ring != 0xffffffffu {
            patches[i].ring -= frame.point_offset;
        }
    }
    // (the host copies at most queue_capacity items)
    if i < min(frame.num_patches, frame.queue_capacity) {
        items_split[i].patch_index -= frame.record_offset;
        atomicStore(&ready[slot(Q_SPLIT, i)], 1u);
    }
    if i == 0u {
        atomicStore(&control.reserve[Q_SPLIT], frame.num_patches);
        atomicStore(&control.outstanding, frame.num_patches);
    }
}
