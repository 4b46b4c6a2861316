//! Queue overflow: a frame whose work queues are too small re-runs with
//! larger ones, and the re-run frame is the frame that big-enough queues
//! give, bit for bit (nothing of the overflowed run may leak into it).

use reyes_pipeline::{Exec, RenderSettings};
use reyes_tests::{compare_images, default_scene_path, load_scene, overrides, render, Tolerance};

#[test]
fn tiny_queues_rerun_to_the_same_image() {
    // 25 patches: the capacity floor (2 x patches, at least 64) leaves 64.
    let scene = load_scene(&default_scene_path(), &overrides(Some([160, 120]), None));
    let mut failures = Vec::new();
    for exec in [Exec::Megakernel, Exec::Multipass] {
        let base = render(
            "default capacity",
            &scene,
            &RenderSettings {
                exec,
                ..Default::default()
            },
        );
        assert_eq!(
            base.stats.overflow_reruns, 0,
            "{exec:?}: the default capacity overflowed"
        );
        // The split queue alone takes about 400 items here, so both
        // capacities must overflow.
        assert!(
            base.stats.queue_items[0] > 256,
            "{exec:?}: the scene no longer needs more than 256 queue items:\n{}",
            base.stats
        );
        for capacity in [64, 256] {
            let name = format!("overflow_{exec:?}_{capacity}");
            let frame = render(
                &name,
                &scene,
                &RenderSettings {
                    exec,
                    queue_capacity: Some(capacity),
                    ..Default::default()
                },
            );
            let s = &frame.stats;
            println!(
                "{name}: {} re-runs, final capacity {}, split queue {} items",
                s.overflow_reruns, s.queue_capacity[0], s.queue_items[0]
            );
            if s.overflow_reruns == 0 {
                failures.push(format!("{name}: no overflow re-run\n{s}"));
            }
            if let Err(e) = compare_images(&name, &frame.image, &base.image, Tolerance::EXACT) {
                failures.push(e);
            }
            // The re-run's counters are those of one complete frame.
            for (what, got, want) in [
                ("micropolygons", s.micropolygons, base.stats.micropolygons),
                ("bounds", s.bounds, base.stats.bounds),
                ("splits", s.splits, base.stats.splits),
            ] {
                if got != want {
                    failures.push(format!("{name}: {what} {got}, default capacity {want}"));
                }
            }
            if s.grids != base.stats.grids || s.queue_items != base.stats.queue_items {
                failures.push(format!(
                    "{name}: grids {:?} / queue items {:?}, default capacity {:?} / {:?}",
                    s.grids, s.queue_items, base.stats.grids, base.stats.queue_items
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
