//! Batches: a scene whose patch records or work items do not fit one of
//! the device's bindings (a 600x600 `PatchMesh` is 360,000 records of 400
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
}

/// The batches of at most `max_records` records each over `num_records`
/// records, whose initial `items` name records in ascending order.
pub fn plan(num_records: u32, items: &[WorkItem], max_records: u32) -> Vec<Batch> {
    let max_records = max_records.max(1);
    let mut out = Vec::new();
    let mut item = 0usize;
    let mut first = 0u32;
    loop {
        let end = first.saturating_add(max_records).min(num_records);
        let start = item;
        while item < items.len() && items[item].patch_index < end {
            item += 1;
        }
        out.push(Batch {
            first_record: first,
            records: end - first,
            first_item: start as u32,
            items: (item - start) as u32,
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
        let b = plan(12, &items, 5);
        assert_eq!(b.len(), 3);
        assert_eq!(b.iter().map(|b| b.records).sum::<u32>(), 12);
        assert_eq!(b.iter().map(|b| b.items).sum::<u32>(), 9);
        assert_eq!(
            b[1],
            Batch {
                first_record: 5,
                records: 5,
                first_item: 3,
                items: 4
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
        assert_eq!(plan(4, &items[..4], 100).len(), 1);
    }
}
