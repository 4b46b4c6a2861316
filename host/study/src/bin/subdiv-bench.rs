//! The subdivision benchmark: the thesis's Table 7.3 (GPU ms/frame with
//! the patch kinds All / Init All / Only Border, in one run) for every
//! subdivision scene we have, and Table 7.6 (ms/frame, micropolygons, the
//! raster-box histogram) for pawn, helmet and cube at 1280x720 with 1 and
//! 16 samples per pixel. Also the CPU time of `prepare` (the CPU step and
//! the tables) and the number of ring configurations.
//!
//! `cargo run --release -p reyes-study --bin subdiv-bench -- [--frames N]
//! [--quick] [--fresh] [--warmup-ms MS] [--shared DIR]` from the workspace
//! root.

use clap::Parser;
use reyes::scene_builder::{build, BuildOptions, Overrides, RibSource};
use reyes_pipeline::{RenderSettings, RenderStats, Renderer, SubdivKinds};
use reyes_study::bench::{median, renderer_or_exit, warm_up};
use std::path::{Path, PathBuf};

/// Tables 7.3 and 7.6 for our subdivision scene and the shared ones, in
/// one run; prints Markdown. Run from the workspace root.
#[derive(Parser)]
#[command(name = "subdiv-bench")]
struct Args {
    /// Timed frames per case (after the warm-up); default 7, 2 with --quick.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    frames: Option<u64>,
    /// 320x180 only.
    #[arg(long)]
    quick: bool,
    /// The shared folder (its scenes/subdiv).
    #[arg(long, default_value = "../shared")]
    shared: PathBuf,
    /// A new renderer (cold buffers and size hints) for every case, so no
    /// case inherits the queue and pool sizes an earlier one grew.
    #[arg(long)]
    fresh: bool,
    /// Untimed frames for at least this long before each case's timed ones
    /// (at least one frame).
    #[arg(long, default_value_t = 300)]
    warmup_ms: u64,
}

/// How every case is timed.
struct Timing {
    frames: usize,
    fresh: bool,
    warmup: std::time::Duration,
}

fn fail(what: &str) -> ! {
    eprintln!("subdiv-bench: {what}");
    std::process::exit(1);
}

struct Run {
    gpu_ms: f64,
    prepare_ms: f64,
    stats: RenderStats,
}

fn run(
    renderer: &mut Renderer,
    path: &Path,
    res: [u32; 2],
    spp: u32,
    kinds: SubdivKinds,
    timing: &Timing,
) -> Run {
    if timing.fresh {
        *renderer = renderer_or_exit("subdiv-bench");
    }
    let src =
        std::fs::read_to_string(path).unwrap_or_else(|e| fail(&format!("{}: {e}", path.display())));
    let overrides = Overrides {
        world: None,
        resolution: Some(res),
        pixel_samples: Some([spp, spp]),
        ..Overrides::default()
    };
    let job = build(
        &[RibSource::new(path.display().to_string(), &src)],
        &BuildOptions::with_overrides(&overrides),
    )
    .map(|b| b.job)
    .unwrap_or_else(|e| fail(&e.render(Some(&src))));
    let start = std::time::Instant::now();
    let prepared = renderer
        .prepare(&job.scene)
        .unwrap_or_else(|e| fail(&format!("{}: {e}", path.display())));
    let prepare_ms = start.elapsed().as_secs_f64() * 1e3;
    let settings = RenderSettings {
        subdiv_kinds: kinds,
        ..Default::default()
    };
    let mut gpu = Vec::new();
    let mut last = None;
    // warm-up (pipeline JIT, buffer and pool sizing, GPU clocks)
    warm_up(renderer, &prepared, &settings, 1, timing.warmup)
        .unwrap_or_else(|e| fail(&format!("{}: {e}", path.display())));
    for _ in 0..timing.frames {
        let f = renderer
            .render_prepared(&prepared, &settings)
            .unwrap_or_else(|e| fail(&format!("{}: {e}", path.display())));
        gpu.push(f.stats.gpu_ms);
        last = Some(f.stats);
    }
    Run {
        gpu_ms: median(&gpu),
        prepare_ms,
        stats: last.expect("a frame ran"),
    }
}

fn main() {
    let args = Args::parse();
    let quick = args.quick;
    let frames = args.frames.unwrap_or(if quick { 2 } else { 7 }) as usize;
    let timing = Timing {
        frames,
        fresh: args.fresh,
        warmup: std::time::Duration::from_millis(args.warmup_ms),
    };
    let shared = args.shared;
    let mut scenes = vec![(
        "subdiv_features".to_string(),
        PathBuf::from("scenes/subdiv_features.rib"),
    )];
    match std::fs::read_dir(shared.join("scenes/subdiv")) {
        Ok(dir) => {
            let mut found: Vec<_> = dir
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|e| e == "rib"))
                .collect();
            found.sort();
            for p in found {
                let name = p
                    .file_stem()
                    .unwrap_or_default()
                    .to_string_lossy()
                    .to_string();
                scenes.push((name, p));
            }
        }
        Err(_) => {
            eprintln!("SKIP: ../shared/scenes/subdiv not found (only our own scene is benchmarked)")
        }
    }
    let res = if quick { [320, 180] } else { [1280, 720] };
    let mut renderer = renderer_or_exit("subdiv-bench");
    println!("adapter: {}\n", renderer.adapter());
    if args.fresh {
        println!("A new renderer for every case (--fresh).\n");
    }
    println!(
        "Table 7.3: GPU ms/frame by patch kinds, {}x{}, 1 spp (table splits; children converted to Bezier; megakernel slices and steps; overflow re-runs)\n",
        res[0], res[1]
    );
    println!("| scene | configurations | prepare ms (CPU) | All | Init All | Only Border | Init All / All | Only Border / All |");
    println!("|---|---|---|---|---|---|---|---|");
    for (name, path) in &scenes {
        let runs: Vec<Run> = [
            SubdivKinds::All,
            SubdivKinds::InitAll,
            SubdivKinds::OnlyBorder,
        ]
        .into_iter()
        .map(|k| run(&mut renderer, path, res, 1, k, &timing))
        .collect();
        let cell = |r: &Run| {
            let reruns = match r.stats.overflow_reruns {
                0 => String::new(),
                n => format!("; {n} re-runs"),
            };
            format!(
                "{:.3} ({} splits; {} to Bezier; {} slices, {} steps{reruns})",
                r.gpu_ms,
                r.stats.table_splits,
                r.stats.table_to_bezier,
                r.stats.slices,
                r.stats.steps,
            )
        };
        println!(
            "| {name} | {} | {:.1} | {} | {} | {} | {:.2} | {:.2} |",
            runs[0].stats.subdivision_configs,
            runs[0].prepare_ms,
            cell(&runs[0]),
            cell(&runs[1]),
            cell(&runs[2]),
            runs[1].gpu_ms / runs[0].gpu_ms,
            runs[2].gpu_ms / runs[0].gpu_ms,
        );
    }
    println!("\nTable 7.6: All, {}x{}\n", res[0], res[1]);
    println!("| scene | spp | GPU ms/frame | micropolygons | grids 16/8/4 | table grids | bbox px 0/1/2-3/4+ (%) |");
    println!("|---|---|---|---|---|---|---|");
    for name in ["pawn", "helmet", "cube"] {
        let Some((_, path)) = scenes.iter().find(|(n, _)| n == name) else {
            continue;
        };
        for spp in [1, 4] {
            let r = run(&mut renderer, path, res, spp, SubdivKinds::All, &timing);
            let s = &r.stats;
            let total = s.histogram.iter().sum::<u64>().max(1) as f64;
            let h: Vec<String> = s
                .histogram
                .iter()
                .map(|&n| format!("{:.1}", 100.0 * n as f64 / total))
                .collect();
            println!(
                "| {name} | {} | {:.3} | {} | {}/{}/{} | {} | {} |",
                spp * spp,
                r.gpu_ms,
                s.micropolygons,
                s.grids[0],
                s.grids[1],
                s.grids[2],
                s.table_grids,
                h.join("/")
            );
        }
    }
    println!(
        "\nGPU time: timestamp queries around every pass where the adapter has them, \
         else wall clock ({frames} frames after {} ms of warm-up frames, median); prepare: one \
         CPU Catmull-Clark step, the ring configurations and their tables, and the upload",
        args.warmup_ms
    );
}
