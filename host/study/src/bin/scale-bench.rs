//! The scale benchmark (issue 17): generated scenes past one binding —
//! a bilinear `PatchMesh` of N x N points, a `SubdivisionMesh` of N x N
//! faces, an image of many samples, and a plane under a generated texture
//! of T x T texels (16384: a 16K texture, past one binding on many GPUs,
//! paged within `--texture-memory`) — rendered once each after a warm-up
//! frame, with an optional GPU memory budget. The texture case's warm-up
//! frame is its first, which loads the pages its lookups touch: its time
//! and pages are a row of their own. Per case: patch
//! records, buckets and batches, wall and GPU ms of the frame,
//! micropolygons per second, the GPU bytes of the scene and the frame, and
//! the process's peak host memory so far (VmHWM: run one case per process,
//! `--only`, for each case's own).
//!
//! `cargo run --release -p reyes-study --bin scale-bench -- [--patches N]
//! [--faces N] [--image W H SPP] [--texture T] [--gpu-memory MIB]
//! [--texture-memory MIB] [--only NAME]`

use clap::Parser;
use reyes::scene_builder::{build, BuildOptions, Overrides, RibSource};
use reyes_pipeline::{RenderSettings, Shading};
use reyes_study::bench::renderer_or_exit;
use std::fmt::Write;
use std::time::Instant;

#[derive(Parser)]
#[command(name = "scale-bench")]
struct Args {
    /// Points along each side of the PatchMesh (3163: 10 M patches).
    #[arg(long, default_value_t = 600)]
    patches: usize,
    /// Faces along each side of the SubdivisionMesh (1000: 1 M faces).
    #[arg(long, default_value_t = 300)]
    faces: usize,
    /// The many-sample image: width, height, samples per pixel (a square).
    #[arg(long, num_args = 3, value_names = ["W", "H", "SPP"], default_values_t = [1920, 1080, 16])]
    image: Vec<u32>,
    /// The texture's side in texels (8-bit RGB).
    #[arg(long, default_value_t = 4096)]
    texture: u32,
    /// The GPU memory budget in MiB (`--gpu-memory`); default: the
    /// device's binding limit only.
    #[arg(long)]
    gpu_memory: Option<u64>,
    /// The texture memory in MiB (`--texture-memory`); default: one
    /// binding.
    #[arg(long)]
    texture_memory: Option<u64>,
    /// Only the cases whose names contain this.
    #[arg(long)]
    only: Option<String>,
}

const CAMERA: &str = "Projection \"perspective\" \"fov\" 40\nTranslate 0 0 4\nWorldBegin\n\
    LightSource \"distantlight\" 1 \"from\" [-1 1 -1] \"to\" [0 0 0]\nSurface \"matte\"\n";

fn patch_mesh(n: usize) -> String {
    let mut s = format!(
        "Format 1280 720 1\n{CAMERA}PatchMesh \"bilinear\" {n} \"nonperiodic\" {n} \"nonperiodic\" \"P\" ["
    );
    for j in 0..n {
        for i in 0..n {
            let (x, y) = (
                -2.0 + 4.0 * i as f64 / (n - 1) as f64,
                -1.2 + 2.4 * j as f64 / (n - 1) as f64,
            );
            let _ = write!(s, "{x:.5} {y:.5} {:.3} ", 0.05 * ((i + j) % 3) as f64);
        }
    }
    s + "]\nWorldEnd\n"
}

fn subdivision_mesh(n: usize) -> String {
    let mut s = format!("Format 1280 720 1\n{CAMERA}SubdivisionMesh \"catmull-clark\" [");
    for _ in 0..n * n {
        s += "4 ";
    }
    s += "] [";
    for j in 0..n {
        for i in 0..n {
            let a = j * (n + 1) + i;
            let _ = write!(s, "{a} {} {} {} ", a + 1, a + n + 2, a + n + 1);
        }
    }
    s += "] [\"interpolateboundary\"] [0 0] [] [] \"P\" [";
    for j in 0..=n {
        for i in 0..=n {
            let (x, y) = (
                -2.0 + 4.0 * i as f64 / n as f64,
                -1.2 + 2.4 * j as f64 / n as f64,
            );
            let _ = write!(s, "{x:.5} {y:.5} {:.3} ", 0.05 * ((i + j) % 3) as f64);
        }
    }
    s + "]\nWorldEnd\n"
}

fn many_samples(w: u32, h: u32, spp: u32) -> String {
    let side = (spp as f64).sqrt().round().max(1.0) as u32;
    let mut s = format!("Format {w} {h} 1\nPixelSamples {side} {side}\n{CAMERA}");
    for k in 0..12 {
        let (x, y) = (-1.8 + 0.33 * k as f64, 0.6 * ((k % 3) as f64 - 1.0));
        let _ = writeln!(
            s,
            "TransformBegin Translate {x} {y} 0 Sphere 0.3 -0.3 0.3 360 TransformEnd"
        );
    }
    s + "WorldEnd\n"
}

/// The textured plane: seen from near its edge to the horizon (so every
/// mip level is read, level 0 at the bottom of the image), one texture
/// over it.
fn textured_plane() -> String {
    format!(
        "Format 1920 1080 1\nPixelSamples 2 2\nProjection \"perspective\" \"fov\" 40\nClipping 0.1 1000\nWorldBegin\n\
         LightSource \"ambientlight\" 1 \"intensity\" [1]\n\
         Surface \"paintedplastic\" \"texturename\" \"{TEXTURE_NAME}\" \"Ka\" [1] \"Kd\" [0] \"Ks\" [0]\n\
         Patch \"bilinear\" \"P\" [-100 -1 2  100 -1 2  -100 -1 202  100 -1 202]\nWorldEnd\n"
    )
}

const TEXTURE_NAME: &str = "scale-bench.tx";

/// A `side` x `side` 8-bit RGB texture of fine lines over colour ramps
/// (so every texel's value is a multiple of 1/255: stored as 8-bit).
fn texture(side: u32) -> reyes_pipeline::texture::Texture {
    let n = side as usize;
    let mut texels = Vec::with_capacity(n * n * 3);
    for y in 0..side {
        for x in 0..side {
            let line = x % 16 == 0 || y % 16 == 0;
            for k in 0..3u32 {
                let ramp = (x * (k + 1) + y * (3 - k)) / 32 % 256;
                let v = if line { 255 - ramp / 4 } else { ramp };
                texels.push(v as f32 / 255.0);
            }
        }
    }
    reyes_pipeline::texture::Texture::new(TEXTURE_NAME, side, side, 3, texels)
}

/// The process's peak resident memory in MB (VmHWM), if known.
fn peak_rss_mb() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

fn main() {
    let args = Args::parse();
    let fail = |e: String| -> ! {
        eprintln!("scale-bench: {e}");
        std::process::exit(1)
    };
    let mut renderer = renderer_or_exit("scale-bench");
    println!("adapter: {}", renderer.adapter());
    match args.gpu_memory {
        Some(m) => println!("GPU memory budget: {m} MiB\n"),
        None => println!("GPU memory budget: none (the binding limit)\n"),
    }
    let [w, h, spp] = [args.image[0], args.image[1], args.image[2]];
    let (p, f) = (args.patches, args.faces);
    let cases: Vec<(String, Box<dyn Fn() -> String>)> = vec![
        (
            format!("PatchMesh {p}x{p} ({} patches)", (p - 1) * (p - 1)),
            Box::new(move || patch_mesh(p)),
        ),
        (
            format!("SubdivisionMesh {f}x{f} faces"),
            Box::new(move || subdivision_mesh(f)),
        ),
        (
            format!("{w}x{h} at {spp} spp"),
            Box::new(move || many_samples(w, h, spp)),
        ),
        (
            format!("{t}x{t} texture", t = args.texture),
            Box::new(textured_plane),
        ),
    ];
    if let Some(m) = args.texture_memory {
        println!("texture memory: {m} MiB\n");
    }
    println!("| case | patch records | buckets | batches | wall ms | GPU ms | micropolygons | Mmp/s | scene GPU MB | frame GPU MB | peak RSS MB |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    for (name, make) in &cases {
        if args
            .only
            .as_ref()
            .is_some_and(|o| !name.contains(o.as_str()))
        {
            continue;
        }
        let src = make();
        let textured = name.ends_with("texture");
        let overrides = Overrides {
            texture_memory: args.texture_memory.map(|m| m << 20),
            ..Overrides::default()
        };
        let mut job = build(
            &[RibSource::new("scale.rib", &src)],
            &BuildOptions::with_overrides(&overrides),
        )
        .map(|b| b.job)
        .unwrap_or_else(|e| fail(format!("{name}: {}", e.render(None))));
        drop(src);
        if textured {
            // made here, not read from a file (a 16K one is 805 MB)
            job.scene.textures = vec![texture(args.texture)];
        }
        let settings = RenderSettings {
            shading: if textured {
                Shading::Link
            } else {
                Shading::Builtin
            },
            gpu_memory: args.gpu_memory.map(|m| m << 20),
            ..Default::default()
        };
        let prepared = renderer
            .prepare(&job.scene)
            .unwrap_or_else(|e| fail(format!("{name}: {e}")));
        drop(job);
        // one untimed frame (pipelines, queue sizes, texture pages), then
        // the timed one
        let start = Instant::now();
        let first = renderer
            .render_prepared(&prepared, &settings)
            .unwrap_or_else(|e| fail(format!("{name}: {e}")));
        if textured {
            let s = &first.stats;
            println!(
                "| {name}, first frame (less {:.0} ms of pipeline build): {} pages loaded, {} bucket re-runs, paged: {} | {} | {} | {} | {:.0} | {:.1} | {} | | {:.1} | {:.1} | {} |",
                s.pipeline_build_ms,
                s.texture_pages_loaded,
                s.texture_reruns,
                prepared.textures_paged(),
                prepared.patch_records(),
                s.buckets,
                s.batches,
                start.elapsed().as_secs_f64() * 1e3 - s.pipeline_build_ms,
                s.gpu_ms,
                s.micropolygons,
                prepared.gpu_bytes() as f64 / 1e6,
                renderer.frame_gpu_bytes() as f64 / 1e6,
                peak_rss_mb().map_or("?".into(), |m| format!("{m:.0}")),
            );
            for n in &s.notes {
                println!("note: {n}");
            }
        }
        let start = Instant::now();
        let frame = renderer
            .render_prepared(&prepared, &settings)
            .unwrap_or_else(|e| fail(format!("{name}: {e}")));
        let wall = start.elapsed().as_secs_f64() * 1e3;
        let s = &frame.stats;
        println!(
            "| {name} | {} | {} | {} | {wall:.0} | {:.1} | {} | {:.1} | {:.1} | {:.1} | {} |",
            prepared.patch_records(),
            s.buckets,
            s.batches,
            s.gpu_ms,
            s.micropolygons,
            s.micropolygons as f64 / (s.gpu_ms * 1e3),
            prepared.gpu_bytes() as f64 / 1e6,
            renderer.frame_gpu_bytes() as f64 / 1e6,
            peak_rss_mb().map_or("?".into(), |m| format!("{m:.0}")),
        );
    }
}
