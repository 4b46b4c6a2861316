//! Batches: a scene whose patch records, ring points or work items do not
//! fit one of the device's bindings (a 600x600 `PatchMesh` is 360,000 records of 400
//! bytes) renders its records in batches, one after another, into the same
//! sample buffers: each batch's records go to the front of the frame's
//! patch pool and its initial work items to the split queue (copied by
//! the GPU, from the GPU or from host memory: `gpu::staged`; rebased to
//! the batch's records by `init_frame`), and every stage runs over them. The z-test merges the batches
//! as it merges any fragments, and seeds and captured points use
//! scene-wide record indices (`FrameUniforms::record_offset`), so the
//! image does not depend on the batches (`tests/tests/batches.rs`).
//! Scenes with object instances render in one batch (an instance's
//! virtual index may reach any prototype record).

use crate::layout::{GpuPatch, WorkItem};

/// One batch: a range of scene records and the initial items over them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Batch {
    pub first_record: u32,
    pub records: u32,
    /// The range of the initial items (in the scene's order) it starts.
    pub first_item: u32,
    pub items: u32,
    /// The range of the scene's ring points its table records read (they
    /// go to the front of the point pool, and `init_frame` rebases the
    /// records' rings to them).
    pub first_point: u32,
    pub points: u32,
}

/// The ring a table record reads: the record, its first ring point and
/// the end of its points.
pub type RingSpan = [u32; 3];

/// The rings of `records` (table patches' `ring`, in record order; the
/// others have none): each ring ends where the next ring in the pool
/// starts, the last at `num_points`.
pub fn ring_spans(records: &[GpuPatch], num_points: u32) -> Vec<RingSpan> {
    use crate::layout::*;
    let table = |k: u32| {
        matches!(
            k,
            PATCH_TABLE_REGULAR | PATCH_TABLE_IRREGULAR | PATCH_TABLE_BORDER | PATCH_TABLE_BEZIER
        )
    };
    let mut starts: Vec<u32> = records
        .iter()
        .filter(|r| table(r.kind) && r.ring < num_points)
        .map(|r| r.ring)
        .collect();
    starts.sort_unstable();
    starts.dedup();
    records
        .iter()
        .enumerate()
        .filter(|(_, r)| table(r.kind) && r.ring < num_points)
        .map(|(i, r)| {
            let next = starts.partition_point(|&s| s <= r.ring);
            [
                i as u32,
                r.ring,
                starts.get(next).copied().unwrap_or(num_points),
            ]
        })
        .collect()
}

/// The batches over `num_records` records, whose initial `items` name
/// records in ascending order and whose table records read `rings` (in
/// record order): each of at most `max_records` records, and of ring
/// points spanning at most `max_points` (a single record's ring may pass
/// it: a batch of one).
pub fn plan(
    num_records: u32,
    items: &[WorkItem],
    max_records: u32,
    rings: &[RingSpan],
    max_points: u32,
) -> Vec<Batch> {
    let max_records = max_records.max(1);
    let mut out = Vec::new();
    let mut item = 0usize;
    let mut ring = 0usize;
    let mut first = 0u32;
    loop {
        let mut end = first.saturating_add(max_records).min(num_records);
        // the rings of records first..end, cut where they pass max_points
        let mut span: Option<[u32; 2]> = None;
        let mut r = ring;
        while r < rings.len() && rings[r][0] < end {
            let [record, start, stop] = rings[r];
            let grown = span.map_or([start, stop], |[a, b]| [a.min(start), b.max(stop)]);
            if span.is_some() && grown[1] - grown[0] > max_points {
                end = record;
                break;
            }
            span = Some(grown);
            r += 1;
        }
        ring = r;
        let start = item;
        while item < items.len() && items[item].patch_index < end {
            item += 1;
        }
        let [first_point, end_point] = span.unwrap_or([0, 0]);
        out.push(Batch {
            first_record: first,
            records: end - first,
            first_item: start as u32,
            items: (item - start) as u32,
            first_point,
            points: end_point - first_point,
        });
        // (no records: one empty batch)
        if end >= num_records {
            return out;
        }
        first = end;
    }
}

/// Whether the items name records in ascending order (what [`plan`]
/// needs; the scene's items do, `upload::scene_data`).
pub fn ascending(items: &[WorkItem]) -> bool {
    items
        .windows(2)
        .all(|w| w[0].patch_index <= w[1].patch_index)
}

/// Records per batch so that a batch's records take at most `bytes`.
pub fn records_within(bytes: u64) -> u32 {
    (bytes / std::mem::size_of::<GpuPatch>() as u64).clamp(1, u32::MAX as u64 / 4) as u32
}

#[cfg(test)]
mod tests {
    use super::*;

    fn item(i: u32) -> WorkItem {
        WorkItem::whole(i)
    }

    #[test]
    fn batches_cover_every_record_and_item_once() {
        // records 3, 4 and 9 start no item (as regular subdivision faces'
        // table twins do)
        let items: Vec<WorkItem> = (0..12)
            .filter(|i| ![3, 4, 9].contains(i))
            .map(item)
            .collect();
        let b = plan(12, &items, 5, &[], u32::MAX);
        assert_eq!(b.len(), 3);
        assert_eq!(b.iter().map(|b| b.records).sum::<u32>(), 12);
        assert_eq!(b.iter().map(|b| b.items).sum::<u32>(), 9);
        assert_eq!(
            b[1],
            Batch {
                first_record: 5,
                records: 5,
                first_item: 3,
                items: 4,
                first_point: 0,
                points: 0,
            }
        );
        let range = b[1].first_item as usize..(b[1].first_item + b[1].items) as usize;
        assert_eq!(
            items[range]
                .iter()
                .map(|i| i.patch_index)
                .collect::<Vec<_>>(),
            vec![5, 6, 7, 8]
        );
        assert!(ascending(&items));
        assert_eq!(plan(4, &items[..4], 100, &[], u32::MAX).len(), 1);
    }

    #[test]
    fn batches_end_where_their_rings_would_pass_the_points() {
        use crate::layout::{PATCH_BEZIER, PATCH_TABLE_IRREGULAR, PATCH_TABLE_REGULAR};
        use bytemuck::Zeroable;
        // records 0-5: tables with rings of 16, 25, 16, 16, 40, 16 points
        // in order; 6, 7 Bezier patches
        let sizes = [16, 25, 16, 16, 40, 16];
        let mut records = Vec::new();
        let mut at = 0;
        for (i, &n) in sizes.iter().enumerate() {
            let mut r = GpuPatch::zeroed();
            r.kind = if i == 4 {
                PATCH_TABLE_IRREGULAR
            } else {
                PATCH_TABLE_REGULAR
            };
            r.ring = at;
            at += n;
            records.push(r);
        }
        for _ in 0..2 {
            let mut r = GpuPatch::zeroed();
            r.kind = PATCH_BEZIER;
            r.ring = u32::MAX;
            records.push(r);
        }
        let rings = ring_spans(&records, at);
        assert_eq!(rings[1], [1, 16, 41]);
        assert_eq!(rings[5], [5, 113, 129]);
        let items: Vec<WorkItem> = (0..8).map(item).collect();
        let b = plan(8, &items, 100, &rings, 60);
        // 16 + 25 + 16 = 57, and 16 more would pass 60; 16 + 40 = 56, and
        // 16 more would pass; then 16 and the two Bezier patches (no rings)
        let got: Vec<[u32; 4]> = b
            .iter()
            .map(|b| [b.first_record, b.records, b.first_point, b.points])
            .collect();
        assert_eq!(got, vec![[0, 3, 0, 57], [3, 2, 57, 56], [5, 3, 113, 16]]);
        assert_eq!(b.iter().map(|b| b.items).sum::<u32>(), 8);
    }
}
