//! The shading benchmark (the thesis's Table 7.2 for our scenes): per
//! scene, frame time with the built-in shaders ("no shader" baseline), RSL
//! link mode and RSL inline mode; pipeline build time cold and through the
//! driver's pipeline cache; and the cost of swapping one shader's code in
//! link mode (recompile with rslc, rebuild the scene, upload, rebuild the
//! pipelines). All in one run on one device.
//!
//! `cargo run --release -p reyes-study --bin shading-bench -- [--frames N]
//! [--res W H] [--shared DIR]` from the workspace root. Set
//! `__GL_SHADER_DISK_CACHE=0` on NVIDIA so "cold" is cold.

use clap::Parser;
use reyes::scene_builder::{build, BuildOptions, Overrides, RibSource};
use reyes::shading::ShaderEnv;
use reyes_pipeline::{RenderSettings, Renderer, Shading};
use reyes_study::bench::median;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Built-in, link and inline shading, pipeline builds and a link-mode
/// shader swap, in one run; prints Markdown. Run from the workspace root.
#[derive(Parser)]
#[command(name = "shading-bench")]
struct Args {
    /// Timed frames per case (after one warm-up).
    #[arg(long, default_value_t = 7, value_parser = clap::value_parser!(u64).range(1..))]
    frames: u64,
    /// Resolution: width and height.
    #[arg(long, num_args = 2, value_names = ["W", "H"], default_values_t = [1280, 720])]
    res: Vec<u32>,
    /// The shared folder (its scenes/bezier).
    #[arg(long, default_value = "../shared")]
    shared: PathBuf,
}

fn fail(m: String) -> ! {
    eprintln!("shading-bench: {m}");
    std::process::exit(1)
}

const MODES: [(Shading, &str); 3] = [
    (Shading::Builtin, "builtin"),
    (Shading::Link, "link"),
    (Shading::Inline, "inline"),
];

fn main() {
    let args = Args::parse();
    let frames = args.frames as usize;
    let res: [u32; 2] = [args.res[0], args.res[1]];
    let shared = args.shared;
    // (name, RIB, the surface shader whose code the swap test edits)
    let mut scenes = vec![
        ("default", PathBuf::from("scenes/default.rib"), "plastic"),
        ("shaders", PathBuf::from("scenes/shaders.rib"), "plastic"),
    ];
    let bezier = shared.join("scenes/bezier");
    if bezier.is_dir() {
        scenes.push(("uteapot", bezier.join("uteapot.rib"), "wood2"));
        scenes.push(("dragonhead", bezier.join("dragonhead.rib"), "plastic"));
    } else {
        eprintln!(
            "SKIP: {} not found (uteapot, dragonhead not benchmarked)",
            bezier.display()
        );
    }
    let mut renderer = Renderer::new().unwrap_or_else(|e| fail(e.to_string()));
    println!("adapter: {}\n", renderer.adapter());
    println!(
        "Frame time (GPU ms, median of {frames} after one warm-up), {}x{}, 1 sample per pixel:\n",
        res[0], res[1]
    );
    println!("| scene | shaders / instances | builtin ms | link ms | inline ms | link/inline | build cold ms (builtin / link / inline) | build with pipeline cache ms (builtin / link / inline) |");
    println!("|---|---|---|---|---|---|---|---|");
    let overrides = Overrides {
        world: None,
        resolution: Some(res),
        pixel_samples: Some([1, 1]),
        ..Overrides::default()
    };
    let mut swaps = Vec::new();
    for (name, path, swap_shader) in &scenes {
        let src = std::fs::read_to_string(path)
            .unwrap_or_else(|e| fail(format!("{}: {e}", path.display())));
        let file = path.display().to_string();
        let job = build(
            &[RibSource::new(&file, &src)],
            &BuildOptions::with_overrides(&overrides),
        )
        .map(|b| b.job)
        .unwrap_or_else(|e| fail(e.render(Some(&src))));
        let prepared = renderer
            .prepare(&job.scene)
            .unwrap_or_else(|e| fail(format!("{name}: {e}")));
        let mut ms = Vec::new();
        let mut cold = Vec::new();
        for (shading, _) in MODES {
            let settings = RenderSettings {
                shading,
                ..Default::default()
            };
            renderer.clear_pipelines();
            cold.push(renderer.build_pipelines(&prepared, &settings));
            let mut gpu = Vec::new();
            for i in 0..=frames {
                let f = renderer
                    .render_prepared(&prepared, &settings)
                    .unwrap_or_else(|e| fail(format!("{name}: {e}")));
                if i > 0 {
                    gpu.push(f.stats.gpu_ms);
                }
            }
            ms.push(median(&gpu));
        }
        // Through the pipeline cache: one build fills it, a fresh cache
        // seeded with its data builds again.
        let mut cached = Vec::new();
        for (shading, _) in MODES {
            let settings = RenderSettings {
                shading,
                ..Default::default()
            };
            if !renderer.use_pipeline_cache(None) {
                cached.push(f64::NAN);
                continue;
            }
            renderer.build_pipelines(&prepared, &settings);
            let data = renderer.pipeline_cache_data();
            renderer.use_pipeline_cache(data.as_deref());
            cached.push(renderer.build_pipelines(&prepared, &settings));
        }
        let lib = &job.scene.shaders;
        println!(
            "| {name} | {} / {} | {:.3} | {:.3} | {:.3} | {:.2}x | {:.0} / {:.0} / {:.0} | {} |",
            lib.shaders.len(),
            lib.instances.len(),
            ms[0],
            ms[1],
            ms[2],
            ms[1] / ms[2],
            cold[0],
            cold[1],
            cold[2],
            if cached.iter().any(|c| c.is_nan()) {
                "no pipeline cache on this adapter".to_string()
            } else {
                format!("{:.0} / {:.0} / {:.0}", cached[0], cached[1], cached[2])
            }
        );
        swaps.push(swap(
            &mut renderer,
            name,
            path,
            &src,
            swap_shader,
            &overrides,
        ));
    }
    println!("\nLink mode: swapping one shader's code (edit the .sl, then rslc, scene rebuild, upload, pipeline rebuild), median of 5 edits:\n");
    println!("| scene | shader | rslc compile ms | scene rebuild ms (incl. compile) | upload ms | pipeline build ms | total ms |");
    println!("|---|---|---|---|---|---|---|");
    for s in swaps {
        println!("{s}");
    }
}

/// Edits `shader` (a copy of the standard library's in a temporary
/// directory searched first) five times and measures each swap.
fn swap(
    renderer: &mut Renderer,
    name: &str,
    path: &Path,
    src: &str,
    shader: &str,
    overrides: &Overrides,
) -> String {
    let original = reyes::shading::stdlib::source(shader)
        .unwrap_or_else(|| fail(format!("{shader} is not in the standard library")));
    let dir = std::env::temp_dir().join(format!("reyes-shading-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| fail(format!("{}: {e}", dir.display())));
    // The RIB's own directory stays first for everything else; the edited
    // shader shadows the standard library through the searchpath.
    let rib_dir = path
        .parent()
        .unwrap_or(Path::new("."))
        .canonicalize()
        .unwrap_or_default();
    let search = format!(
        "Option \"searchpath\" \"shader\" [\"{}:{}:@\"]\n",
        dir.display(),
        rib_dir.display()
    );
    let src = format!("{search}{src}");
    let settings = RenderSettings::default();
    let (mut compile, mut rebuild, mut upload, mut pipelines, mut total) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let env = ShaderEnv::for_file(&path.display().to_string());
    static EDITS: std::sync::atomic::AtomicU32 = std::sync::atomic::AtomicU32::new(1);
    for k in 0..6 {
        // a real code change, new every time: the WGSL differs, so rslc
        // compiles and the pipelines must rebuild
        let edit = EDITS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let edited = match original.rfind('}') {
            Some(i) => format!("{}    Ci *= 1 + {edit}e-7;\n}}\n", &original[..i]),
            None => fail(format!("{shader}.sl has no body")),
        };
        let file = dir.join(format!("{shader}.sl"));
        std::fs::write(&file, &edited).unwrap_or_else(|e| fail(format!("{}: {e}", file.display())));
        let t0 = Instant::now();
        let c0 = Instant::now();
        env.cache
            .compile(&file.display().to_string(), &edited, &[])
            .unwrap_or_else(|e| fail(format!("{shader}: {e}")));
        let c = c0.elapsed().as_secs_f64() * 1e3;
        // the scene build finds the bundle in the cache it just filled;
        // time the build from the edit on, compile included
        let t1 = Instant::now();
        let job = build(
            &[RibSource::new(path.display().to_string(), &src)],
            &BuildOptions {
                shaders: Some(env.clone()),
                ..BuildOptions::with_overrides(overrides)
            },
        )
        .map(|b| b.job)
        .unwrap_or_else(|e| fail(e.render(Some(&src))));
        let b = t1.elapsed().as_secs_f64() * 1e3 + c;
        let t2 = Instant::now();
        let prepared = renderer
            .prepare(&job.scene)
            .unwrap_or_else(|e| fail(format!("{name}: {e}")));
        let u = t2.elapsed().as_secs_f64() * 1e3;
        let p = renderer.build_pipelines(&prepared, &settings);
        let t = t0.elapsed().as_secs_f64() * 1e3;
        if k > 0 {
            compile.push(c);
            rebuild.push(b);
            upload.push(u);
            pipelines.push(p);
            total.push(t);
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    format!(
        "| {name} | {shader} | {:.1} | {:.1} | {:.1} | {:.0} | {:.0} |",
        median(&compile),
        median(&rebuild),
        median(&upload),
        median(&pipelines),
        median(&total)
    )
}
