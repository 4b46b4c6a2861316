// Multipass execution of the same stage code: per split level, one
// `prepare` dispatch turns what the queues hold into indirect dispatch sizes,
// then one dispatch per queue processes exactly those items.

@group(0) @binding(10) var<storage, read_write> levels: array<vec4<u32>, 4>;
@group(0) @binding(11) var<storage, read_write> indirect: array<u32, 12>;

@compute @workgroup_size(1)
fn prepare() {
    let cap = frame.queue_capacity;
    for (var q = 0u; q < NUM_QUEUES; q++) {
        let start = atomicLoad(&control.claim[q]);
        let end = max(start, min(atomicLoad(&control.reserve[q]), cap));
        atomicStore(&control.claim[q], end);
        let count = end - start;
        levels[q] = vec4<u32>(start, count, 0u, 0u);
        let per = items_per_step(q);
        indirect[q * 3u] = (count + per - 1u) / per;
        indirect[q * 3u + 1u] = 1u;
        indirect[q * 3u + 2u] = 1u;
    }
}

fn level_batch(q: u32, wid: u32) -> vec2<u32> {
    let r = levels[q];
    let per = items_per_step(q);
    let first = wid * per;
    return vec2<u32>(r.x + first, min(per, r.y - first));
}

@compute @workgroup_size(256)
fn split_level(@builtin(local_invocation_index) lid: u32, @builtin(workgroup_id) wid: vec3<u32>) {
    let b = level_batch(Q_SPLIT, wid.x);
    split_batch(lid, b.x, b.y);
    flush_stats(lid);
}

fn dice_level(lid: u32, q: u32, wid: u32) {
    let b = level_batch(q, wid);
    dice_batch(lid, q, b.x, b.y);
    flush_stats(lid);
}

@compute @workgroup_size(256)
fn dice16_level(@builtin(local_invocation_index) lid: u32, @builtin(workgroup_id) wid: vec3<u32>) {
    dice_level(lid, Q_DICE16, wid.x);
}

@compute @workgroup_size(256)
fn dice8_level(@builtin(local_invocation_index) lid: u32, @builtin(workgroup_id) wid: vec3<u32>) {
    dice_level(lid, Q_DICE8, wid.x);
}

@compute @workgroup_size(256)
fn dice4_level(@builtin(local_invocation_index) lid: u32, @builtin(workgroup_id) wid: vec3<u32>) {
    dice_level(lid, Q_DICE4, wid.x);
}
