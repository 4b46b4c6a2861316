//! The history benchmark (issue 17, "performance history"): does a
//! renderer that has run both executors render slower than a new one, and
//! what undoes it? One scene, one renderer, in turn: megakernel frames,
//! multipass frames, megakernel frames again, then megakernel frames after
//! each of the renderer's caches is let go (the frame's buffers, then the
//! pipelines too, then the scene's buffers), and last in a new renderer
//! (a new device). Per series: the median GPU
//! ms of the frame and of its composite pass, and the wall ms.
//!
//! `cargo run --release -p reyes-study --bin history-bench -- [SCENE.rib]
//! [--res W H] [--spp N] [--frames N] [--warmup-ms MS]
//! [--multipass-first] [--idle-ms MS]` (default: `scenes/default.rib`,
//! 1280x720, 16 spp, 9 frames a series after 300 ms of warm-up).
//! `--idle-ms` adds two series to the new renderer's, with no pipeline
//! build before them and no warm-up: after the GPU sat idle for MS ms, and
//! after the host's threads were busy for MS ms (what a driver compile
//! does to both), with the first frames' GPU ms, so that a slowdown after
//! a compile can be told from one after any pause.

use clap::Parser;
use reyes::scene_builder::{build, BuildOptions, Overrides, RibSource};
use reyes_pipeline::{Exec, PreparedScene, RenderSettings, Renderer, Shading};
use reyes_study::bench::{median, renderer_or_exit, warm_up};
use std::path::PathBuf;
use std::time::{Duration, Instant};

#[derive(Parser)]
#[command(name = "history-bench")]
struct Args {
    /// The scene (run from the workspace root for the default).
    #[arg(default_value = "scenes/default.rib")]
    scene: PathBuf,
    #[arg(long, num_args = 2, default_values_t = [1280, 720])]
    res: Vec<u32>,
    /// Samples per pixel: a square (16: 4x4).
    #[arg(long, default_value_t = 16)]
    spp: u32,
    /// Timed frames per series.
    #[arg(long, default_value_t = 9)]
    frames: usize,
    /// Series 0 first: multipass in the new renderer, before its
    /// megakernel.
    #[arg(long)]
    multipass_first: bool,
    /// Untimed frames for at least this long before each series.
    #[arg(long, default_value_t = 300)]
    warmup_ms: u64,
    /// Add the series after an idle GPU and after a busy host, this long.
    #[arg(long)]
    idle_ms: Option<u64>,
}

fn fail(what: String) -> ! {
    eprintln!("history-bench: {what}");
    std::process::exit(1);
}

/// One series: warm-up, then `frames` timed frames; (GPU ms, composite GPU
/// ms, wall ms) of each frame.
fn series(
    renderer: &mut Renderer,
    scene: &PreparedScene,
    exec: Exec,
    frames: usize,
    warmup: Duration,
) -> [Vec<f64>; 3] {
    let settings = RenderSettings {
        exec,
        shading: Shading::Builtin,
        ..Default::default()
    };
    warm_up(
        renderer,
        scene,
        &settings,
        usize::from(!warmup.is_zero()),
        warmup,
    )
    .unwrap_or_else(|e| fail(e.to_string()));
    let mut out = [Vec::new(), Vec::new(), Vec::new()];
    for _ in 0..frames {
        let start = Instant::now();
        let f = renderer
            .render_prepared(scene, &settings)
            .unwrap_or_else(|e| fail(e.to_string()));
        out[0].push(f.stats.gpu_ms);
        out[1].push(f.stats.gpu_composite_ms);
        out[2].push(start.elapsed().as_secs_f64() * 1e3);
    }
    out
}

/// Keeps every host thread busy for `length` (as a driver compile does).
fn busy_host(length: Duration) {
    let threads = std::thread::available_parallelism().map_or(4, |n| n.get());
    let end = Instant::now() + length;
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| {
                let mut x = 1u64;
                while Instant::now() < end {
                    for _ in 0..10_000 {
                        x = x.wrapping_mul(6364136223846793005).wrapping_add(1);
                    }
                    std::hint::black_box(x);
                }
            });
        }
    });
}

fn main() {
    let args = Args::parse();
    let src = std::fs::read_to_string(&args.scene)
        .unwrap_or_else(|e| fail(format!("{}: {e}", args.scene.display())));
    let side = (args.spp as f64).sqrt().round().max(1.0) as u32;
    let overrides = Overrides {
        resolution: Some([args.res[0], args.res[1]]),
        pixel_samples: Some([side, side]),
        ..Overrides::default()
    };
    let name = args.scene.display().to_string();
    let scene = build(
        &[RibSource::new(name.clone(), &src)],
        &BuildOptions::with_overrides(&overrides),
    )
    .unwrap_or_else(|e| fail(e.render(Some(&src))))
    .job
    .scene;
    let mut renderer = renderer_or_exit("history-bench");
    println!("adapter: {}", renderer.adapter());
    println!(
        "{name}, {}x{}, {side}x{side} spp, {} frames a series (medians)\n",
        args.res[0], args.res[1], args.frames
    );
    // when each series ended, to set beside a log of the GPU's clocks
    let t0 = Instant::now();
    let at = || format!("{:.1}", t0.elapsed().as_secs_f64());
    println!("| series | exec | GPU ms | composite GPU ms | wall ms | ended at s |");
    println!("|---|---|---|---|---|---|");
    let prepared = renderer
        .prepare(&scene)
        .unwrap_or_else(|e| fail(e.to_string()));
    let frames = args.frames;
    let warmup = Duration::from_millis(args.warmup_ms);
    let row = |what: &str, renderer: &mut Renderer, prepared: &PreparedScene, exec: Exec| {
        let [gpu, composite, wall] =
            series(renderer, prepared, exec, frames, warmup).map(|v| median(&v));
        println!(
            "| {what} | {exec:?} | {gpu:.3} | {composite:.3} | {wall:.3} | {} |",
            at()
        );
    };
    let p = &prepared;
    if args.multipass_first {
        row("0. new renderer", &mut renderer, p, Exec::Multipass);
    }
    row("1. new renderer", &mut renderer, p, Exec::Megakernel);
    row("2. then multipass", &mut renderer, p, Exec::Multipass);
    row("3. megakernel again", &mut renderer, p, Exec::Megakernel);
    renderer.release_frame_buffers();
    row(
        "4. after the frame buffers are let go",
        &mut renderer,
        p,
        Exec::Megakernel,
    );
    renderer.release_frame_buffers();
    renderer.clear_pipelines();
    row(
        "5. after the pipelines are let go too",
        &mut renderer,
        p,
        Exec::Megakernel,
    );
    drop(prepared);
    let again = renderer
        .prepare(&scene)
        .unwrap_or_else(|e| fail(e.to_string()));
    row(
        "5b. the scene prepared again too",
        &mut renderer,
        &again,
        Exec::Megakernel,
    );
    drop(again);
    drop(renderer);
    // a new device: the scene prepared again on it
    let mut fresh = renderer_or_exit("history-bench");
    let p = fresh
        .prepare(&scene)
        .unwrap_or_else(|e| fail(e.to_string()));
    row("6. another new renderer", &mut fresh, &p, Exec::Megakernel);
    row("7. its multipass", &mut fresh, &p, Exec::Multipass);
    row("8. its megakernel again", &mut fresh, &p, Exec::Megakernel);
    if let Some(ms) = args.idle_ms {
        let pause = Duration::from_millis(ms);
        let after = |what: &str, fresh: &mut Renderer| {
            let [gpu, composite, wall] =
                series(fresh, &p, Exec::Megakernel, frames, Duration::ZERO);
            let first: Vec<String> = gpu.iter().take(4).map(|g| format!("{g:.2}")).collect();
            println!(
                "| {what} (first frames {}) | Megakernel | {:.3} | {:.3} | {:.3} | {} |",
                first.join(", "),
                median(&gpu),
                median(&composite),
                median(&wall),
                at()
            );
        };
        std::thread::sleep(pause);
        after(&format!("9. after {ms} ms idle"), &mut fresh);
        busy_host(pause);
        after(
            &format!("10. after {ms} ms of busy host threads"),
            &mut fresh,
        );
    }
}
