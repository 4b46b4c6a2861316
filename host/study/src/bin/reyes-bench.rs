//! The render benchmark: dragonhead and uteapot (from `../shared/scenes`)
//! and the default scene at 1280x720 and 1920x1080, 1 and 16 samples per
//! pixel, megakernel against multipass in the same run. Prints a Markdown
//! table of median GPU ms/frame, micropolygons/s and the Table 7.6
//! histogram.
//!
//! Every case runs in a new renderer after a timed warm-up
//! ([`reyes_study::bench`]).
//!
//! `cargo run --release -p reyes-study --bin reyes-bench -- [--frames N] [--quick]
//! [--workgroups N] [--warmup-ms MS] [--reuse-renderer] [--shared DIR]` from
//! the workspace root.

use clap::Parser;
use reyes::scene_builder::{build, BuildOptions, Overrides, RibSource};
use reyes_pipeline::{Exec, RenderSettings, Renderer};
use reyes_study::bench::{median, renderer_or_exit, warm_up};
use std::path::PathBuf;

/// Megakernel against multipass on our scenes and the shared ones, in one
/// run; prints a Markdown table. Run from the workspace root.
#[derive(Parser)]
#[command(name = "reyes-bench")]
struct Args {
    /// Timed frames per case (after the warm-up); default 7, 2 with --quick.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    frames: Option<u64>,
    /// 320x180 and 1 and 4 samples per pixel only.
    #[arg(long)]
    quick: bool,
    /// Megakernel workgroups (default: the renderer's).
    #[arg(long)]
    workgroups: Option<u32>,
    /// The shared folder (its scenes/bezier and scenes/subdiv).
    #[arg(long, default_value = "../shared")]
    shared: PathBuf,
    /// One renderer for all cases instead of a new one per case (measured
    /// up to 5x slower once it has run both executors; see `reyes_study::bench`).
    #[arg(long)]
    reuse_renderer: bool,
    /// Untimed frames for at least this long before each case's timed ones
    /// (at least one frame).
    #[arg(long, default_value_t = 300)]
    warmup_ms: u64,
}

fn main() {
    let args = Args::parse();
    let quick = args.quick;
    let frames = args.frames.unwrap_or(if quick { 2 } else { 7 }) as usize;
    let workgroups = args.workgroups;
    // Paths relative to the current directory (the workspace root) so that
    // a copied binary runs elsewhere; `--shared DIR` points at shared/.
    let shared_root = args.shared;
    let mut scenes = vec![("default", PathBuf::from("scenes/default.rib"))];
    let shared = shared_root.join("scenes/bezier");
    if shared.is_dir() {
        scenes.insert(0, ("uteapot", shared.join("uteapot.rib")));
        scenes.insert(0, ("dragonhead", shared.join("dragonhead.rib")));
        // Subdivision meshes (converted to Bezier patches on the CPU in
        // `prepare`, outside the frame time).
        let subdiv = shared_root.join("scenes/subdiv");
        for name in ["pawn", "helmet", "cube"] {
            scenes.push((name, subdiv.join(format!("{name}.rib"))));
        }
    } else {
        eprintln!("SKIP: ../shared not found (dragonhead and uteapot are not benchmarked)");
    }
    let sizes: &[[u32; 2]] = if quick {
        &[[320, 180]]
    } else {
        &[[1280, 720], [1920, 1080]]
    };
    let samples: &[[u32; 2]] = if quick {
        &[[1, 1], [2, 2]]
    } else {
        &[[1, 1], [4, 4]]
    };
    let mut renderer = renderer_or_exit("reyes-bench");
    println!("adapter: {}\n", renderer.adapter());
    let fresh = !args.reuse_renderer;
    if !fresh {
        println!("One renderer for every case (--reuse-renderer).\n");
    }
    println!("| scene | size | spp | exec | GPU ms/frame | of which composite | wall ms stages | wall ms composite+read-back | micropolygons | Mmp/s | grids 16/8/4 | bbox px 0/1/2-3/4+ (%) | slices | queue capacity |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for (name, path) in &scenes {
        let src = match std::fs::read_to_string(path) {
            Ok(s) => s,
            Err(e) => {
                eprintln!("reyes-bench: {}: {e}", path.display());
                std::process::exit(1);
            }
        };
        for &res in sizes {
            for &spp in samples {
                let overrides = Overrides {
                    world: None,
                    resolution: Some(res),
                    pixel_samples: Some(spp),
                    ..Overrides::default()
                };
                let job = match build(
                    &[RibSource::new(path.display().to_string(), &src)],
                    &BuildOptions::with_overrides(&overrides),
                )
                .map(|b| b.job)
                {
                    Ok(j) => j,
                    Err(e) => {
                        eprint!("{}", e.render(Some(&src)));
                        std::process::exit(1);
                    }
                };
                let prepare = |renderer: &mut Renderer| match renderer.prepare(&job.scene) {
                    Ok(p) => p,
                    Err(e) => {
                        eprintln!("reyes-bench: {name}: {e}");
                        std::process::exit(1);
                    }
                };
                // with --reuse-renderer both executors share one prepare
                let mut shared = None;
                let mut images = Vec::new();
                for exec in [Exec::Megakernel, Exec::Multipass] {
                    if fresh {
                        renderer = renderer_or_exit("reyes-bench");
                        shared = None;
                    }
                    let prepared = shared.get_or_insert_with(|| prepare(&mut renderer));
                    let settings = RenderSettings {
                        exec,
                        workgroups,
                        ..Default::default()
                    };
                    let mut gpu = Vec::new();
                    let mut wall = Vec::new();
                    let mut comp = Vec::new();
                    let mut comp_wall = Vec::new();
                    let mut last = None;
                    // warm-up (pipeline JIT, buffer sizing, GPU clocks)
                    let warmup = std::time::Duration::from_millis(args.warmup_ms);
                    if let Err(e) = warm_up(&mut renderer, prepared, &settings, 1, warmup) {
                        eprintln!("reyes-bench: {name}: {e}");
                        std::process::exit(1);
                    }
                    for i in 1..frames + 1 {
                        match renderer.render_prepared(prepared, &settings) {
                            Ok(f) => {
                                gpu.push(f.stats.gpu_ms);
                                wall.push(f.stats.stage_wall_ms);
                                comp.push(f.stats.gpu_composite_ms);
                                comp_wall.push(f.stats.composite_wall_ms);
                                last = Some(f.stats);
                                if i == frames {
                                    images.push(f.image);
                                }
                            }
                            Err(e) => {
                                eprintln!("reyes-bench: {name}: {e}");
                                std::process::exit(1);
                            }
                        }
                    }
                    let s = last.expect("at least one frame");
                    let g = median(&gpu);
                    let total = s.histogram.iter().sum::<u64>().max(1) as f64;
                    let h: Vec<String> = s
                        .histogram
                        .iter()
                        .map(|&n| format!("{:.1}", 100.0 * n as f64 / total))
                        .collect();
                    println!(
                        "| {name} | {}x{} | {} | {} | {:.3} | {:.3} | {:.3} | {:.3} | {} | {:.0} | {}/{}/{} | {} | {} | {} |",
                        res[0],
                        res[1],
                        spp[0] * spp[1],
                        s.exec,
                        g,
                        median(&comp),
                        median(&wall),
                        median(&comp_wall),
                        s.micropolygons,
                        s.micropolygons as f64 / (g * 1e3),
                        s.grids[0],
                        s.grids[1],
                        s.grids[2],
                        h.join("/"),
                        s.slices,
                        s.queue_capacity[0],
                    );
                }
                let (a, b) = (&images[0], &images[1]);
                let differing = a
                    .rgba
                    .chunks(4)
                    .zip(b.rgba.chunks(4))
                    .filter(|(p, q)| p != q)
                    .count();
                let max = a
                    .rgba
                    .iter()
                    .zip(&b.rgba)
                    .map(|(p, q)| (p - q).abs())
                    .fold(0.0f32, f32::max);
                println!("| {name} | {}x{} | {} | megakernel = multipass: {} pixels differ, max diff {max} | | | | | | | | | | |", res[0], res[1], spp[0] * spp[1], differing);
            }
        }
    }
    println!(
        "\nGPU time: timestamp queries around every pass where the adapter has them, \
         else wall clock ({frames} frames after {} ms of warm-up frames, median)",
        args.warmup_ms
    );
}
