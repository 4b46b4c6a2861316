//! Paged textures (`reyes_pipeline::gpu::texture_pages`), end to end: a
//! texture larger than the texture memory renders at full resolution, the
//! bits of the render that holds it whole, in one bucket or many and in
//! both executors; a texture memory too small for what one bucket touches
//! still renders, with a note, and smaller buckets make it enough.
//!
//! Scene: `tests/shading/texture_plane.rib` (a plane from near the camera
//! to the horizon, so the lookups reach every mip level, the finest at the
//! bottom rows) with `Surface "showtex"` reading a generated 1024x1024
//! 8-bit RGB TIFF (a page is 64 x 128 texels of it: 128 pages at level 0,
//! 170 in all before the tail of 64x64 and smaller, which is stored whole).

use reyes::scene_builder::{build, BuildOptions, Overrides, RibSource};
use reyes_pipeline::{Exec, RenderSettings, Scene, Shading};
use reyes_tests::{render, same_bits, workspace_root};
use std::path::{Path, PathBuf};

const SIZE: u32 = 1024;
const NAME: &str = "paged.tif";

/// A fresh folder under the system temp dir holding the texture, removed
/// on drop.
struct TextureDir(PathBuf);

impl TextureDir {
    fn new(test: &str) -> TextureDir {
        let d = std::env::temp_dir().join(format!("reyes-paged-{}-{test}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        write_texture(&d.join(NAME));
        TextureDir(d)
    }
}

impl Drop for TextureDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Fine detail everywhere (a coarser level is visibly not it): thin lines
/// every 8 texels over smooth colour ramps.
fn write_texture(path: &Path) {
    use tiff::encoder::{colortype::RGB8, TiffEncoder};
    let mut data = Vec::with_capacity((SIZE * SIZE * 3) as usize);
    for y in 0..SIZE {
        for x in 0..SIZE {
            let line = x % 8 == 0 || y % 8 == 0;
            for k in 0..3 {
                let ramp = ((x * (k + 1) + y * (3 - k)) / 8 % 256) as u8;
                data.push(if line { 255 - ramp / 4 } else { ramp });
            }
        }
    }
    let file = std::fs::File::create(path).unwrap();
    let mut enc = TiffEncoder::new(std::io::BufWriter::new(file)).unwrap();
    enc.write_image::<RGB8>(SIZE, SIZE, &data).unwrap();
}

/// The plane with the texture, `texture_memory` bytes for textures.
fn scene(dir: &Path, texture_memory: Option<u64>) -> Scene {
    let path = workspace_root().join("tests/shading/texture_plane.rib");
    let src = std::fs::read_to_string(&path)
        .unwrap()
        .replace("@TEXDIR@", &dir.display().to_string())
        .replace("@SAMPLES@", "2")
        .replace(
            "@SURFACE@",
            &format!("Surface \"showtex\" \"texturename\" \"{NAME}\" \"freq\" 3"),
        );
    let overrides = Overrides {
        texture_memory,
        ..Overrides::default()
    };
    let job = build(
        &[RibSource::new(path.display().to_string(), &src)],
        &BuildOptions::with_overrides(&overrides),
    )
    .unwrap_or_else(|e| panic!("{}", e.render(Some(&src))))
    .job;
    assert!(job.warnings.is_empty(), "{:?}", job.warnings);
    assert_eq!(job.scene.textures.len(), 1);
    assert_eq!(job.scene.textures[0].width, SIZE);
    job.scene
}

fn settings(exec: Exec, bucket_size: Option<[u32; 2]>) -> RenderSettings {
    RenderSettings {
        exec,
        bucket_size,
        shading: Shading::Link,
        ..Default::default()
    }
}

#[test]
fn a_paged_texture_renders_the_bits_of_a_whole_one() {
    let dir = TextureDir::new("bits");
    let whole_scene = scene(&dir.0, None);
    // 2 MiB: the tail and 63 pages (the texture takes 5.6 MB whole)
    let paged_scene = scene(&dir.0, Some(2 << 20));
    for exec in [Exec::Megakernel, Exec::Multipass] {
        let whole = render("whole", &whole_scene, &settings(exec, None));
        assert_eq!(whole.stats.texture_pages_loaded, 0);
        let covered = whole.image.rgba.chunks(4).filter(|p| p[3] > 0.0).count();
        assert!(covered > 4000, "{covered} pixels");
        for bucket in [None, Some([32, 24])] {
            let paged = render("paged", &paged_scene, &settings(exec, bucket));
            let s = &paged.stats;
            eprintln!(
                "{exec:?} {bucket:?}: {} pages loaded, {} bucket re-runs, {} buckets",
                s.texture_pages_loaded, s.texture_reruns, s.buckets
            );
            assert!(
                s.texture_pages_loaded > 10,
                "{} pages",
                s.texture_pages_loaded
            );
            assert!(s.texture_reruns >= 1);
            assert!(s.notes.is_empty(), "{:?}", s.notes);
            assert!(
                same_bits(&whole.image.rgba, &paged.image.rgba),
                "{exec:?} {bucket:?}: the paged render differs"
            );
        }
    }
}

#[test]
fn too_little_texture_memory_renders_coarser_with_a_note() {
    let dir = TextureDir::new("small");
    let whole = render(
        "whole",
        &scene(&dir.0, None),
        &settings(Exec::Multipass, None),
    );
    // 600 KiB: the tail and 18 pages, fewer than the frame touches
    let small = render(
        "small",
        &scene(&dir.0, Some(600 << 10)),
        &settings(Exec::Multipass, None),
    );
    let notes = small.stats.notes.join("\n");
    assert!(
        notes.contains("touched more texture pages than the texture memory holds (600 KiB)"),
        "{notes}"
    );
    assert!(small.stats.texture_pages_loaded >= 18);
    assert!(small.image.rgba.iter().all(|v| v.is_finite()));
    assert!(
        !same_bits(&whole.image.rgba, &small.image.rgba),
        "the coarse fallback gave the full texture's bits"
    );
    // the coverage is the scene's either way
    let alpha = |img: &reyes_pipeline::Image| img.rgba.chunks(4).map(|p| p[3]).collect::<Vec<_>>();
    assert!(same_bits(&alpha(&whole.image), &alpha(&small.image)));
    // 1 MiB (31 pages) is too little for the whole image too; in smaller
    // buckets, as the note advises, each touches fewer pages, and the image
    // is the whole texture's again
    let one_mib = scene(&dir.0, Some(1 << 20));
    let one = render("1 MiB", &one_mib, &settings(Exec::Multipass, None));
    assert_eq!(one.stats.notes.len(), 1);
    let bucketed = render(
        "1 MiB, small buckets",
        &one_mib,
        &settings(Exec::Multipass, Some([32, 24])),
    );
    assert!(
        bucketed.stats.notes.is_empty(),
        "{:?}",
        bucketed.stats.notes
    );
    assert!(same_bits(&whole.image.rgba, &bucketed.image.rgba));
}
