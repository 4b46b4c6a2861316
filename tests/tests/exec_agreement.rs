//! The two executors and the two depth paths must render the same image,
//! bit for bit: they run the same WGSL stage code, and the z-test is an
//! order-independent atomic min (depth, then a tie-break on the packed
//! value), so neither the megakernel's scheduling nor the multipass
//! levels nor the fallback's two 32-bit passes can change which sample
//! wins. No tolerance: any difference is a bug.

use reyes_pipeline::{Exec, Frame, RenderSettings, Scene};
use reyes_tests::{compare_images, default_scene_path, load_scene, overrides, render, Tolerance};
use std::path::Path;

/// The variants compared with the megakernel on the 64-bit atomic path.
const VARIANTS: [(&str, Exec, bool); 3] = [
    ("multipass", Exec::Multipass, false),
    ("megakernel-fallback", Exec::Megakernel, true),
    ("multipass-fallback", Exec::Multipass, true),
];

fn settings(exec: Exec, force_depth_fallback: bool) -> RenderSettings {
    RenderSettings {
        exec,
        force_depth_fallback,
        ..Default::default()
    }
}

/// Renders `rib` at `resolution` with 1 and 2x2 samples per pixel in every
/// executor and depth path; every image must equal the megakernel's with
/// 64-bit atomics.
fn check_agreement(name: &str, rib: &Path, resolution: [u32; 2]) {
    let mut failures = Vec::new();
    for samples in [1, 2] {
        let scene: Scene = load_scene(rib, &overrides(Some(resolution), Some(samples)));
        let case = format!("{name}_{}spp", samples * samples);
        let base: Frame = render(&case, &scene, &settings(Exec::Megakernel, false));
        // Without 64-bit atomics the comparison with the fallback would
        // compare the fallback with itself.
        assert_eq!(
            base.stats.depth_path, "64-bit atomic min",
            "{case}: the adapter ({}) has no 64-bit atomics, so the fallback cannot be cross-checked",
            base.stats.adapter
        );
        assert!(base.stats.micropolygons > 0, "{case}: nothing rendered");
        for (variant, exec, fallback) in VARIANTS {
            let frame = render(&case, &scene, &settings(exec, fallback));
            let label = format!("{case}_{variant}");
            match compare_images(&label, &frame.image, &base.image, Tolerance::EXACT) {
                Ok(_) => println!("{label}: identical to the megakernel"),
                Err(e) => failures.push(format!(
                    "{e}\n  {variant}: {} micropolygons, megakernel: {}",
                    frame.stats.micropolygons, base.stats.micropolygons
                )),
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn default_scene_agrees() {
    check_agreement("agree_default", &default_scene_path(), [160, 120]);
}

#[test]
fn uteapot_agrees() {
    let shared = reyes_tests::shared_or_skip!("uteapot executor agreement");
    check_agreement(
        "agree_uteapot",
        &shared.join("scenes/bezier/uteapot.rib"),
        [320, 200],
    );
}

#[test]
fn dragonhead_agrees() {
    let shared = reyes_tests::shared_or_skip!("dragonhead executor agreement");
    check_agreement(
        "agree_dragonhead",
        &shared.join("scenes/bezier/dragonhead.rib"),
        [320, 240],
    );
}

/// Many RSL shaders at once (`scenes/shaders.rib`: eight surfaces, a
/// displacement, four light shaders) in both build modes: dice batches then
/// hold grids of several instances, and each step's loop cost varies by
/// lane. This caught megakernel lanes leaving their loop apart (broken
/// barriers) and a slice budget too close to lavapipe's loop limit, which
/// both lost micropolygons only in the megakernel.
#[test]
fn shader_gallery_agrees_in_both_build_modes() {
    let rib = reyes_tests::workspace_root().join("scenes/shaders.rib");
    let scene = load_scene(&rib, &overrides(Some([240, 135]), Some(1)));
    let mut failures = Vec::new();
    for shading in [
        reyes_pipeline::Shading::Link,
        reyes_pipeline::Shading::Inline,
    ] {
        let with = |exec| RenderSettings {
            exec,
            shading,
            ..Default::default()
        };
        let base = render("gallery", &scene, &with(Exec::Megakernel));
        let other = render("gallery", &scene, &with(Exec::Multipass));
        assert_eq!(
            base.stats.micropolygons, other.stats.micropolygons,
            "{shading:?}: micropolygons lost"
        );
        let label = format!("agree_gallery_{shading:?}");
        match compare_images(&label, &base.image, &other.image, Tolerance::EXACT) {
            Ok(_) => println!("{label}: megakernel = multipass"),
            Err(e) => failures.push(e),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
