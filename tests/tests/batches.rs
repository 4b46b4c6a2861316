//! Batches (`reyes_pipeline::gpu::batches`): a scene's patch records
//! rendered in batches, one after another into the same samples, give the
//! image of one batch, bit for bit — Bezier patches, quadrics, the table
//! patches of a subdivision mesh (whose splits fill the pools per batch),
//! stochastic transparency (seeded by scene-wide record indices) and RSL
//! shading, in both executors. And a scene whose records pass the GPU
//! memory budget renders in batches by itself, in smaller ones where its
//! splits overflow the pools.

use reyes::scene_builder::{build, BuildOptions, RibSource};
use reyes_pipeline::{Exec, RenderSettings, Scene};
use reyes_tests::{render, same_bits};

/// A bumpy bilinear PatchMesh of `n` x `n` points, spheres, a
/// subdivision cube and a transparent disk.
fn scene(n: usize) -> Scene {
    let mut p = String::new();
    for j in 0..n {
        for i in 0..n {
            let (x, y) = (
                -2.0 + 4.0 * i as f64 / (n - 1) as f64,
                -2.0 + 4.0 * j as f64 / (n - 1) as f64,
            );
            p += &format!("{x:.4} {y:.4} {:.4} ", 0.15 * ((i * 7 + j * 3) % 5) as f64);
        }
    }
    let src = format!(
        "Format 64 48 1\nPixelSamples 2 2\nProjection \"perspective\" \"fov\" 45\n\
         Translate 0 0 6\nWorldBegin\n\
         LightSource \"distantlight\" 1 \"from\" [-1 1 -1] \"to\" [0 0 0]\n\
         AttributeBegin\nSurface \"matte\"\nRotate -30 1 0 0\nTranslate 0 0 1\n\
         PatchMesh \"bilinear\" {n} \"nonperiodic\" {n} \"nonperiodic\" \"P\" [{p}]\nAttributeEnd\n\
         AttributeBegin\nSurface \"plastic\"\nTranslate -1 0.5 -0.5\nSphere 0.7 -0.7 0.7 360\nAttributeEnd\n\
         AttributeBegin\nSurface \"matte\"\nOpacity 0.5 0.5 0.5\nTranslate 1 0.6 -1\nDisk 0 0.8 360\nAttributeEnd\n\
         AttributeBegin\nSurface \"plastic\"\nTranslate 0.6 -0.8 -0.5\nRotate 30 1 1 0\nScale 0.5 0.5 0.5\n\
         SubdivisionMesh \"catmull-clark\" [4 4 4 4 4 4] [0 1 3 2 2 3 5 4 4 5 7 6 6 7 1 0 1 7 5 3 6 0 2 4] \
         [\"interpolateboundary\"] [0 0] [] [] \"P\" [-1 -1 1 1 -1 1 -1 1 1 1 1 1 -1 1 -1 1 1 -1 -1 -1 -1 1 -1 -1]\n\
         AttributeEnd\nWorldEnd\n"
    );
    build(
        &[RibSource::new("batches.rib", &src)],
        &BuildOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{}", e.render(Some(&src))))
    .job
    .scene
}

#[test]
fn batches_render_the_image_of_one() {
    let s = scene(24);
    for exec in [Exec::Megakernel, Exec::Multipass] {
        let settings = |batch_records| RenderSettings {
            exec,
            batch_records,
            read_back_depth: true,
            ..Default::default()
        };
        let one = render("one batch", &s, &settings(None));
        let covered = one.image.rgba.chunks(4).filter(|p| p[3] > 0.0).count();
        assert!(covered > 1000, "{covered} pixels covered");
        // 529 + 2 + ... records in batches of 97
        let many = render("batches of 97", &s, &settings(Some(97)));
        assert!(many.stats.batches > 5, "{} batches", many.stats.batches);
        assert!(
            same_bits(&one.image.rgba, &many.image.rgba),
            "{exec:?}: the image changed"
        );
        assert!(
            same_bits(
                one.depth.as_deref().unwrap(),
                many.depth.as_deref().unwrap()
            ),
            "{exec:?}: the depths changed"
        );
        assert_eq!(one.stats.micropolygons, many.stats.micropolygons);
    }
}

/// A 150 x 150 PatchMesh (22,201 records, 8.9 MB) under a 4 MiB budget
/// (a quarter of it for the patch pool: 1,310 records a batch) renders in
/// batches to the image of one.
#[test]
fn a_small_budget_renders_the_records_in_batches() {
    let s = scene(150);
    let whole = render("whole", &s, &RenderSettings::default());
    let budget = RenderSettings {
        gpu_memory: Some(4 << 20),
        ..Default::default()
    };
    let batched = render("budget", &s, &budget);
    assert_eq!(whole.stats.batches, 1);
    assert!(
        batched.stats.batches >= 17,
        "{} batches",
        batched.stats.batches
    );
    assert!(
        same_bits(&whole.image.rgba, &batched.image.rgba),
        "the image changed"
    );
    assert_eq!(whole.stats.micropolygons, batched.stats.micropolygons);
}

/// A subdivision mesh whose splits need more pool than a quarter of a
/// 1 MiB budget holds renders in smaller batches (the pools filled afresh
/// per batch, each with its records' rings) to the image of one.
#[test]
fn pools_past_the_budget_make_the_batches_smaller() {
    let n = 40;
    let mut p = String::new();
    let mut idx = String::new();
    for j in 0..=n {
        for i in 0..=n {
            let (x, y) = (
                -2.0 + 4.0 * i as f64 / n as f64,
                -2.0 + 4.0 * j as f64 / n as f64,
            );
            p += &format!("{x:.4} {y:.4} {:.3} ", 0.2 * ((i + 2 * j) % 3) as f64);
        }
    }
    for j in 0..n {
        for i in 0..n {
            let a = j * (n + 1) + i;
            idx += &format!("{a} {} {} {} ", a + 1, a + n + 2, a + n + 1);
        }
    }
    let src = format!(
        "Format 64 48 1\nPixelSamples 2 2\nProjection \"perspective\" \"fov\" 45\nTranslate 0 0 6\n\
         WorldBegin\nLightSource \"distantlight\" 1\nSurface \"matte\"\nRotate -30 1 0 0\n\
         SubdivisionMesh \"catmull-clark\" [{}] [{idx}] [\"interpolateboundary\"] [0 0] [] [] \"P\" [{p}]\nWorldEnd\n",
        vec!["4"; n * n].join(" ")
    );
    let s = build(
        &[RibSource::new("mesh.rib", &src)],
        &BuildOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{}", e.render(Some(&src))))
    .job
    .scene;
    let whole = render("whole", &s, &RenderSettings::default());
    assert_eq!(whole.stats.batches, 1);
    let budget = RenderSettings {
        gpu_memory: Some(1 << 20),
        ..Default::default()
    };
    let small = render("1 MiB", &s, &budget);
    // about 3,000 records: 10 batches of the 327 that half a quarter MiB
    // holds, more once the splits overflow the pool's other half and the
    // batches halve
    assert!(small.stats.batches > 10, "{} batches", small.stats.batches);
    // the rings come in batches too: each batch copies its own
    eprintln!(
        "{} batches, at most {} of the {} ring points each",
        small.stats.batches, small.stats.batch_ring_points, whole.stats.batch_ring_points
    );
    assert!(
        small.stats.batch_ring_points * 4 < whole.stats.batch_ring_points,
        "{} of {} ring points in a batch",
        small.stats.batch_ring_points,
        whole.stats.batch_ring_points
    );
    assert!(
        same_bits(&whole.image.rgba, &small.image.rgba),
        "the image changed"
    );
}
