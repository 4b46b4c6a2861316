//! Buckets (`reyes_pipeline::gpu::buckets`): an image rendered in one
//! bucket and in many is the same, bit for bit — colour, alpha, depth and
//! an output variable — with a filter wider than a pixel reaching across
//! bucket borders, jittered samples, stochastic transparency, constructive
//! solid geometry and RSL shading, in both executors. And an image whose
//! samples pass the device's binding limit renders in buckets by itself.

use reyes::scene_builder::{build, BuildOptions, RibSource};
use reyes_pipeline::{Exec, OutputVariable, RenderSettings, Scene};
use reyes_tests::{render, same_bits};

fn scene(format: &str, samples: &str) -> Scene {
    let src = format!(
        "Format {format} 1\nPixelSamples {samples}\nPixelFilter \"gaussian\" 3 3\n\
         Projection \"perspective\" \"fov\" [40]\nTranslate 0 0 6\nWorldBegin\n\
         LightSource \"distantlight\" 1 \"from\" [-1 1 -1] \"to\" [0 0 0]\n\
         LightSource \"ambientlight\" 2 \"intensity\" [0.2]\n\
         AttributeBegin\nSurface \"plastic\"\nColor 0.9 0.4 0.2\nTranslate -0.9 0.3 0\nSphere 1 -1 1 360\nAttributeEnd\n\
         AttributeBegin\nSurface \"matte\"\nOpacity 0.5 0.5 0.5\nColor 0.2 0.5 0.9\nTranslate 0.8 -0.2 -0.5\nSphere 0.9 -0.9 0.9 360\nAttributeEnd\n\
         AttributeBegin\nSurface \"plastic\"\nTranslate 0.3 0.9 1\nSolidBegin \"difference\"\n\
         SolidBegin \"primitive\"\nSphere 0.8 -0.8 0.8 360\nSolidEnd\n\
         SolidBegin \"primitive\"\nTranslate 0.4 0 -0.4\nSphere 0.6 -0.6 0.6 360\nSolidEnd\n\
         SolidEnd\nAttributeEnd\n\
         AttributeBegin\nSurface \"plastic\"\nColor 0.6 0.8 0.3\nTranslate 0 -1.4 0\nRotate 80 1 0 0\n\
         Patch \"bilinear\" \"P\" [-3 -3 0  3 -3 0  -3 3 0  3 3 0]\nAttributeEnd\nWorldEnd\n"
    );
    build(
        &[RibSource::new("buckets.rib", &src)],
        &BuildOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{}", e.render(Some(&src))))
    .job
    .scene
}

#[test]
fn many_buckets_render_the_image_of_one() {
    let s = scene("61 47", "3 2");
    for exec in [Exec::Megakernel, Exec::Multipass] {
        let settings = |bucket_size| RenderSettings {
            exec,
            bucket_size,
            read_back_depth: true,
            output_variables: vec![OutputVariable::N],
            ..Default::default()
        };
        let one = render("one bucket", &s, &settings(None));
        assert_eq!(one.stats.buckets, 1);
        let covered = one.image.rgba.chunks(4).filter(|p| p[3] > 0.0).count();
        assert!(covered > 1000, "{covered} pixels covered");
        // 9 x 8 buckets of 7 x 6 pixels, the last ones narrower
        let many = render("72 buckets", &s, &settings(Some([7, 6])));
        assert_eq!(many.stats.buckets, 72);
        let differ = one
            .image
            .rgba
            .iter()
            .zip(&many.image.rgba)
            .filter(|(a, b)| a.to_bits() != b.to_bits())
            .count();
        assert_eq!(differ, 0, "{exec:?}: {differ} colour words differ");
        let depth = |f: &reyes_pipeline::Frame| f.depth.clone().expect("depth read back");
        assert!(
            same_bits(&depth(&one), &depth(&many)),
            "{exec:?}: depths differ"
        );
        assert_eq!(one.variables.len(), 1);
        let (a, b) = (&one.variables[0].1.rgba, &many.variables[0].1.rgba);
        assert!(same_bits(a, b), "{exec:?}: the N images differ");
    }
}

/// A budget smaller than one bucket's samples makes the buckets smaller,
/// and the image stays the same.
#[test]
fn a_small_gpu_memory_budget_renders_in_buckets() {
    let s = scene("96 64", "4 4");
    let whole = render("whole", &s, &RenderSettings::default());
    assert_eq!(whole.stats.buckets, 1);
    // 96 x 64 pixels x 16 samples x 8 bytes: 786 kB; a quarter of a
    // 2 MiB budget for a bucket
    let budget = RenderSettings {
        gpu_memory: Some(2 << 20),
        ..Default::default()
    };
    let tiled = render("budget", &s, &budget);
    assert!(tiled.stats.buckets > 1, "{} buckets", tiled.stats.buckets);
    assert!(
        same_bits(&whole.image.rgba, &tiled.image.rgba),
        "the image changed"
    );
    // far too small for even a 16 x 16 bucket: an error that says so
    let tiny = RenderSettings {
        gpu_memory: Some(1 << 10),
        ..Default::default()
    };
    let err = reyes_tests::renderer()
        .render(&s, &tiny)
        .map(|_| ())
        .expect_err("a 1 kB budget cannot hold a bucket");
    assert!(err.to_string().contains("16x16-pixel bucket"), "{err}");
}
