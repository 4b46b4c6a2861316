//! The `reyes` command line: `reyes render a.rib [b.rib ...] [options]`
//! reads the RIB files in order as one stream (`-` is standard input),
//! builds the scene, renders it on the GPU and writes the image;
//! `reyes check` stops after building (no GPU needed).
//!
//! Exit status ([`EXIT_CODES`]): 0 done, 1 a scene, shader or output error
//! (a failed render or write), 2 a usage error or no GPU adapter (the
//! message says how to install one).

use crate::display;
use crate::output;
use crate::progress::{self, ProgressMode};
use crate::quality::{pixel_samples_for, Quality};
use crate::scene_builder::{self, BuildOptions, DisplaySpec, Overrides, RenderJob, RibSource};
use crate::shadow_map;
use clap::{Args, Parser, Subcommand, ValueEnum};
use reyes_pipeline::gpu::exec_choice::ExecChoices;
use reyes_pipeline::{BoundFormula, Exec, RenderError, RenderSettings, Renderer};
use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// The exit status table, as `--help` prints it.
pub const EXIT_CODES: &str = "Exit status: 0 done; 1 a scene, shader or output error; \
2 a usage error or no GPU adapter.";

#[derive(Parser, Debug)]
#[command(
    name = "reyes",
    version,
    about = "A GPU Reyes renderer for RenderMan RIB scenes",
    after_help = EXIT_CODES
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Render a RIB file to an image.
    #[command(after_help = EXIT_CODES)]
    Render(RenderArgs),
    /// Read a RIB file and build its scene without rendering; prints a
    /// summary and the warnings.
    #[command(after_help = EXIT_CODES)]
    Check(CheckArgs),
    /// Open a window that renders the scene continuously, with camera
    /// controls and hot reload of the RIB.
    View(ViewArgs),
    /// Make a texture, environment or shadow map file from pictures (as
    /// txmake or teqser do): a float TIFF this renderer reads.
    #[command(
        after_help = "Exit status: 0 done; 1 a file that cannot be read or written; 2 a usage error."
    )]
    Maketx(crate::maketx::MaketxArgs),
}

/// `reyes view`'s flags (the viewer takes them as `view::ViewOptions`).
#[derive(Args, Debug, Clone)]
#[command(after_help = crate::view::overlay::HELP)]
pub struct ViewArgs {
    /// The RIB file (watched, with the shader sources and textures it
    /// uses: saving one reloads the scene).
    pub scene: PathBuf,
    /// Initial window size in pixels (the render resolution follows the
    /// window); default: the RIB's Format, scaled down to fit 1600x1000.
    #[arg(long, num_args = 2, value_names = ["W", "H"], value_parser = clap::value_parser!(u32).range(1..=16384))]
    pub size: Option<Vec<u32>>,
    /// Samples per pixel, replacing PixelSamples (as `render --samples`).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=4096))]
    pub samples: Option<u32>,
    /// How the Reyes stages are scheduled (M toggles it).
    #[arg(long, value_enum, default_value_t = ExecArg::Auto)]
    pub exec: ExecArg,
    /// How RSL shaders are built into the megakernel: link (generic
    /// dispatch, a shader edit rebuilds only when its code changed), inline
    /// (specialised to the scene) or builtin (no RSL); default link. L
    /// toggles link/inline.
    #[arg(long, value_enum)]
    pub mode: Option<ModeArg>,
    /// Quit after presenting N frames.
    #[arg(long, value_name = "N")]
    pub frames: Option<u64>,
    /// Save the last frame to FILE (PNG) when quitting; P saves here too.
    #[arg(long, value_name = "FILE")]
    pub screenshot: Option<PathBuf>,
    /// Debounce time of the file watcher in milliseconds.
    #[arg(long, value_name = "MS", default_value_t = 30)]
    pub debounce_ms: u64,
    /// Measure reload latency over N edits of a copy of the scene (in a
    /// temporary folder) per row: the RIB, then a shader it uses, then a
    /// texture it reads (if any), in link then inline mode (or only
    /// --mode, when given); print p50/p95 and quit.
    #[arg(long, value_name = "N")]
    pub bench_reload: Option<u32>,
}

impl ViewArgs {
    pub fn options(&self) -> crate::view::ViewOptions {
        crate::view::ViewOptions {
            scene: self.scene.clone(),
            size: self.size.as_ref().map(|s| [s[0], s[1]]),
            samples: self.samples,
            exec: self.exec.exec(),
            shading: self.mode.map(ModeArg::shading),
            frames: self.frames,
            screenshot: self.screenshot.clone(),
            debounce_ms: self.debounce_ms,
            bench_reload: self.bench_reload,
        }
    }
}

#[derive(Args, Debug)]
pub struct CheckArgs {
    /// The RIB files, read in order as one stream; `-` reads standard input.
    #[arg(required = true, value_name = "RIB")]
    pub scenes: Vec<PathBuf>,
}

#[derive(Args, Debug)]
pub struct RenderArgs {
    /// The RIB files, read in order as one stream (options in one file,
    /// the world in the next, as prman reads them); `-` reads standard
    /// input (RIB piped from an exporter).
    #[arg(required = true, value_name = "RIB")]
    pub scenes: Vec<PathBuf>,
    /// Output image (.png, .tif, .tiff or .exr); default: the RIB's
    /// Display name, relative to the current directory.
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Print progress as plain `R90000 NN%` lines on stderr (prman's
    /// -progress), also when stderr is not a terminal. Without it a
    /// terminal gets a progress bar for frames over a second, and a pipe
    /// gets nothing.
    #[arg(long)]
    pub progress: bool,
    /// Not used: reyes renders on the GPU (the CPU threads only feed it).
    /// Given, it is an error that says so, rather than silently ignored.
    #[arg(short = 't', long, value_name = "N", hide = true)]
    pub threads: Option<String>,
    /// Image resolution, replacing the RIB's Format (its pixel aspect stays).
    #[arg(long, num_args = 2, value_names = ["W", "H"], value_parser = clap::value_parser!(u32).range(1..=65536))]
    pub res: Option<Vec<u32>>,
    /// Samples per pixel, replacing PixelSamples: N = x*y with x >= y and
    /// the factors as close as possible (4 -> 2x2, 8 -> 4x2, 7 -> 7x1).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=4096))]
    pub samples: Option<u32>,
    /// Render the image in buckets (tiles) of W x H pixels, each with
    /// sample buffers of its own; default: the whole image where its
    /// samples fit the device's bindings and --gpu-memory, else the
    /// largest buckets that do. The image is the same either way.
    #[arg(long, num_args = 2, value_names = ["W", "H"], value_parser = clap::value_parser!(u32).range(1..=65536))]
    pub bucket_size: Option<Vec<u32>>,
    /// The GPU memory budget of a frame's buffers in MiB, a quarter each
    /// for one bucket's samples and pixels (smaller buckets where they
    /// would take more), the work queues, the patch pool (the patch
    /// records in smaller batches where they would take more) and the
    /// point pool.
    #[arg(long, value_name = "MIB", value_parser = clap::value_parser!(u64).range(1..=1 << 30))]
    pub gpu_memory: Option<u64>,
    /// The GPU memory textures may take, in MiB (replaces `Option "limits"
    /// "texturememory"`; default: what one buffer binding holds). Textures
    /// past it are paged: the tiles lookups need are loaded as they need
    /// them, at full resolution.
    #[arg(long, value_name = "MIB", value_parser = clap::value_parser!(u64).range(1..=1 << 30))]
    pub texture_memory: Option<u64>,
    /// How the Reyes stages are scheduled on the GPU.
    #[arg(long, value_enum, default_value_t = ExecArg::Auto)]
    pub exec: ExecArg,
    /// How shaders join the megakernel: link (generic dispatch, parameters
    /// from buffers), inline (specialised to the scene, parameters folded),
    /// or builtin (no RSL: built-in plastic/matte/constant, the baseline).
    #[arg(long, value_enum, default_value_t = ModeArg::Link)]
    pub mode: ModeArg,
    /// Print the render statistics.
    #[arg(long)]
    pub stats: bool,
    /// Micropolygon enlargement factor that closes cracks [default: 0.1,
    /// or the --quality preset's].
    #[arg(long, value_name = "F", value_parser = parse_hole_factor)]
    pub hole_factor: Option<f32>,
    /// The split/dice test: the raster bounding box or the edge lengths
    /// [default: edge, or the --quality preset's].
    #[arg(long, value_enum)]
    pub bound: Option<BoundArg>,
    /// A speed/accuracy preset chosen from the measured Pareto front
    /// (docs/tradeoff.md). It replaces every ShadingRate of the RIB and its
    /// PixelSamples, and sets the hole factor and bound formula; --samples,
    /// --hole-factor and --bound still override it. Without it the RIB's
    /// ShadingRate and PixelSamples are used.
    #[arg(long, value_enum, value_name = "PRESET")]
    pub quality: Option<Quality>,
    /// Write 32-bit float samples (TIFF and EXR; EXR is half otherwise).
    #[arg(long)]
    pub float: bool,
    /// What the image shows: the shaded image or a debug view.
    #[arg(long, value_enum, default_value_t = AovArg::Shaded)]
    pub aov: AovArg,
    /// Subdivision patch kinds: all (regular faces and the regular
    /// children of every split as Bezier patches), init-all (regular faces
    /// as Bezier, split children keep their parent's kind), only-border
    /// (every face split and diced through the tables) — the thesis's
    /// Table 7.3.
    #[arg(long, value_enum, default_value_t = SubdivKindsArg::All)]
    pub subdiv_kinds: SubdivKindsArg,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SubdivKindsArg {
    All,
    InitAll,
    OnlyBorder,
}

impl SubdivKindsArg {
    pub fn kinds(self) -> reyes_pipeline::SubdivKinds {
        match self {
            SubdivKindsArg::All => reyes_pipeline::SubdivKinds::All,
            SubdivKindsArg::InitAll => reyes_pipeline::SubdivKinds::InitAll,
            SubdivKindsArg::OnlyBorder => reyes_pipeline::SubdivKinds::OnlyBorder,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum AovArg {
    /// The shaded image.
    Shaded,
    /// Grids by dice size: 16x16 green, 8x8 yellow, 4x4 red.
    DiceSize,
    /// Micropolygons by raster area: blue < 1/4 px, green 1 px, red >= 4 px.
    MpSize,
    /// Grids by the kind of patch they came from: Bezier input blue,
    /// regular subdivision faces as Bezier green; table patches: regular
    /// teal, extraordinary vertex red, boundary/crease/corner orange.
    PatchKind,
}

impl AovArg {
    pub fn aov(self) -> reyes_pipeline::Aov {
        match self {
            AovArg::Shaded => reyes_pipeline::Aov::Shaded,
            AovArg::DiceSize => reyes_pipeline::Aov::DiceSize,
            AovArg::MpSize => reyes_pipeline::Aov::MicropolygonSize,
            AovArg::PatchKind => reyes_pipeline::Aov::PatchKind,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ModeArg {
    /// Generic shader dispatch; parameters read from buffers.
    Link,
    /// The megakernel specialised to the scene's shader instances.
    Inline,
    /// The built-in shaders only (no RSL).
    Builtin,
}

impl ModeArg {
    pub fn shading(self) -> reyes_pipeline::Shading {
        match self {
            ModeArg::Link => reyes_pipeline::Shading::Link,
            ModeArg::Inline => reyes_pipeline::Shading::Inline,
            ModeArg::Builtin => reyes_pipeline::Shading::Builtin,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ExecArg {
    /// The faster for the scene on this device, measured on its first
    /// render (both executors) and kept in $REYES_EXEC_CHOICES or
    /// $XDG_CACHE_HOME/reyes/exec-choices.txt (`reyes view` measures each
    /// scene's first frame in any case); without either, the megakernel
    /// on a GPU and multipass on a CPU adapter
    Auto,
    /// One persistent megakernel.
    Mega,
    /// One dispatch per stage and split level.
    Multipass,
}

impl ExecArg {
    pub fn exec(self) -> Exec {
        match self {
            ExecArg::Auto => Exec::Auto,
            ExecArg::Mega => Exec::Megakernel,
            ExecArg::Multipass => Exec::Multipass,
        }
    }
}

// `--quality NAME`: the presets' names (`Quality` itself knows no clap).
impl ValueEnum for Quality {
    fn value_variants<'a>() -> &'a [Self] {
        &[Quality::Draft, Quality::Default, Quality::Final]
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        let p = self.preset();
        let plural = if p.samples == 1 { "" } else { "s" };
        let mut help = format!(
            "ShadingRate {}, {} sample{plural} per pixel, hole factor {}",
            p.shading_rate, p.samples, p.hole_factor
        );
        help += match self {
            Quality::Draft => ": previews",
            Quality::Default => "",
            Quality::Final => ": final frames",
        };
        Some(clap::builder::PossibleValue::new(self.name()).help(help))
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum BoundArg {
    /// Raster bounding box of the control points (the thesis's).
    Bbox,
    /// Longest control-polygon edge run in u and v.
    Edge,
}

impl RenderArgs {
    pub fn overrides(&self) -> Overrides {
        let samples = self.samples.or(self.quality.map(|q| q.preset().samples));
        Overrides {
            resolution: self.res.as_ref().map(|r| [r[0], r[1]]),
            pixel_samples: samples.map(pixel_samples_for),
            world: None,
            texture_memory: self.texture_memory.map(|m| m << 20),
        }
    }

    /// The ShadingRate that replaces the RIB's (from `--quality`).
    pub fn shading_rate(&self) -> Option<f32> {
        self.quality.map(|q| q.preset().shading_rate)
    }

    pub fn settings(&self) -> RenderSettings {
        let preset = self.quality.map(Quality::preset);
        let defaults = RenderSettings::default();
        RenderSettings {
            shading: self.mode.shading(),
            aov: self.aov.aov(),
            subdiv_kinds: self.subdiv_kinds.kinds(),
            exec: self.exec.exec(),
            bound: match self.bound {
                Some(BoundArg::Bbox) => BoundFormula::BoundingBox,
                Some(BoundArg::Edge) => BoundFormula::EdgeLength,
                None => preset.map_or(defaults.bound, |p| p.bound),
            },
            hole_factor: self
                .hole_factor
                .or(preset.map(|p| p.hole_factor))
                .unwrap_or(defaults.hole_factor),
            bucket_size: self.bucket_size.as_ref().map(|b| [b[0], b[1]]),
            gpu_memory: self.gpu_memory.map(|m| m << 20),
            ..defaults
        }
    }
}

/// Where the image goes: `-o`, else the `Display` name (a name without an
/// extension gets the one its display type writes: `.exr` for "exr" and
/// "openexr", else `.tif`, as RenderMan's "file" display writes TIFF), else
/// the first RIB's file stem (`reyes` for standard input) with `.tif`.
pub fn output_path(explicit: Option<&Path>, job: &RenderJob, scene: &Path) -> PathBuf {
    if let Some(p) = explicit {
        return p.to_path_buf();
    }
    let mut path = match &job.display_name {
        Some(name) if !name.is_empty() => PathBuf::from(name),
        _ if scene == Path::new(STDIN) => PathBuf::from("reyes"),
        _ => PathBuf::from(scene.file_stem().unwrap_or_default()),
    };
    if path.extension().is_none() {
        path.set_extension(output::extension_for_display_type(&job.display_type));
    }
    path
}

/// Fails before rendering if the image could not be written afterwards:
/// a format without a writer, a directory that does not exist, a file
/// that cannot be opened for writing.
pub fn check_output(path: &Path, float: bool) -> Result<(), String> {
    output::check_path(path, float)?;
    if let Some(dir) = path.parent() {
        if !dir.as_os_str().is_empty() && !dir.is_dir() {
            return Err(format!(
                "{}: the directory {} does not exist",
                path.display(),
                dir.display()
            ));
        }
    }
    // that the file can be written is found out before rendering: opened
    // to append (an existing file is left as it is), a new one removed
    let existed = path.exists();
    match std::fs::OpenOptions::new()
        .append(true)
        .create(true)
        .open(path)
    {
        Ok(_) => {
            if !existed {
                let _ = std::fs::remove_file(path);
            }
            Ok(())
        }
        Err(e) => Err(format!("{}: cannot be written: {e}", path.display())),
    }
}

/// The name standing for standard input among the RIB files.
pub const STDIN: &str = "-";

/// Reads the RIB inputs (`-` is standard input, named `<stdin>` in
/// messages). `Err` is the message to print as it is: `reyes: …` for an
/// input that cannot be read, a located error for one that is not UTF-8.
pub fn read_sources(paths: &[PathBuf]) -> Result<Vec<RibSource>, String> {
    let mut sources = Vec::with_capacity(paths.len());
    let mut stdin_read = false;
    for path in paths {
        let (name, bytes) = if path == Path::new(STDIN) {
            if stdin_read {
                return Err("reyes: standard input (-) can be read only once".into());
            }
            stdin_read = true;
            let bytes = crate::rib::source::read_limited(std::io::stdin().lock(), "standard input")
                .map_err(|e| format!("reyes: {e}"))?;
            ("<stdin>".to_string(), bytes)
        } else {
            let name = path.display().to_string();
            let file =
                std::fs::File::open(path).map_err(|e| format!("reyes: cannot read {name}: {e}"))?;
            let bytes =
                crate::rib::source::read_limited(file, &name).map_err(|e| format!("reyes: {e}"))?;
            (name, bytes)
        };
        let text = crate::rib::source::decode(&name, bytes)?;
        sources.push(RibSource { name, text });
    }
    Ok(sources)
}

/// Reads and builds the RIB files as one stream, printing diagnostics to
/// stderr. `Err` carries the exit code.
pub fn load(paths: &[PathBuf], overrides: &Overrides) -> Result<RenderJob, ExitCode> {
    let sources = read_sources(paths).map_err(|e| {
        eprintln!("{e}");
        ExitCode::from(1)
    })?;
    build_once(&sources, overrides, &mut HashSet::new())
}

/// Builds `sources`, printing only the warnings not in `printed` (the
/// frames of one file share the requests outside their world blocks),
/// which it extends.
pub fn build_once(
    sources: &[RibSource],
    overrides: &Overrides,
    printed: &mut HashSet<String>,
) -> Result<RenderJob, ExitCode> {
    let mut print = |diags: Vec<&crate::diag::Diagnostic>, archives: &[RibSource]| {
        let files: Vec<_> = sources.iter().chain(archives).cloned().collect();
        for d in diags {
            let text = scene_builder::render_all_in([d], &files);
            if printed.insert(text.clone()) {
                eprint!("{text}");
            }
        }
    };
    match scene_builder::build(sources, &BuildOptions::with_overrides(overrides)) {
        Ok(scene_builder::Built { job, .. }) => {
            print(job.warnings.iter().collect(), &job.archives);
            Ok(job)
        }
        Err(e) => {
            let mut all: Vec<_> = e.warnings.iter().collect();
            all.push(&e.error);
            print(all, &e.archives);
            Err(ExitCode::from(1))
        }
    }
}

/// The RISpec's imaging steps on the rendered frame, for the file `out`:
/// `Exposure`, then `Quantize` unless the samples go out as floats
/// (`--float`, or `Quantize "rgba" 0 0 0 0` in a format that has floats).
/// Debug views (`--aov`) are false colour and go out as rendered. Returns
/// the image and whether it is written as floats.
fn finish_image(
    mut image: reyes_pipeline::Image,
    job: &RenderJob,
    out: &Path,
    args: &RenderArgs,
) -> (reyes_pipeline::Image, bool) {
    let quantize = job.colour_quantize();
    let mut float = args.float;
    if quantize.is_some_and(|q| q.is_float()) {
        if output::check_path(out, true).is_ok() {
            float = true;
        } else {
            eprintln!(
                "reyes: warning: `Quantize \"rgba\" 0` asks for float samples, which {} cannot hold; writing 8-bit samples",
                out.display()
            );
        }
    }
    if args.aov != AovArg::Shaded {
        return (image, float);
    }
    if let Some(imager) = &job.imager {
        output::imaging::run_imager(&mut image, imager);
    }
    let [gain, gamma] = job.exposure;
    output::imaging::expose(&mut image, gain, gamma);
    if !float {
        if let Some(q) = quantize.filter(|q| !q.is_float()) {
            output::imaging::quantize(&mut image, &q);
        }
    }
    (image, float)
}

fn render_error(e: &RenderError) -> ExitCode {
    eprintln!("reyes: {e}");
    match e {
        RenderError::NoAdapter(_) => ExitCode::from(2),
        _ => ExitCode::from(1),
    }
}

/// `--hole-factor`: a finite number from 0 to 10 (a micropolygon grown
/// by more than ten times itself covers what it should not).
fn parse_hole_factor(text: &str) -> Result<f32, String> {
    let v: f32 = text.parse().map_err(|e| format!("{e}"))?;
    if (0.0..=10.0).contains(&v) {
        Ok(v)
    } else {
        Err(format!("must be from 0 to 10, got {text}"))
    }
}

pub fn render(args: &RenderArgs) -> ExitCode {
    if let Some(n) = &args.threads {
        eprintln!(
            "reyes: --threads {n}: reyes renders on the GPU, so a CPU thread count does not apply; leave it out"
        );
        return ExitCode::from(2);
    }
    let overrides = args.overrides();
    // standard input can be read only once: the sources serve every build
    let sources = match read_sources(&args.scenes) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(1);
        }
    };
    // The world blocks, from a quiet first build (nothing in them built):
    // each renders in turn, to its own file (depth passes to their maps).
    let scan = Overrides {
        world: Some(usize::MAX),
        ..overrides.clone()
    };
    let blocks = scene_builder::build(&sources, &BuildOptions::with_overrides(&scan))
        .map(|b| b.job.world_blocks)
        .unwrap_or_default();
    // Every world block renders, depth passes (shadow maps) first where
    // the file puts them first, as a later pass reads their maps.
    let frames: Vec<usize> = (0..blocks.len()).collect();
    // the images: more than one are numbered
    let beauty_passes = blocks.iter().filter(|b| !b.depth_pass).count();
    let mut printed = HashSet::new();
    if frames.len() <= 1 && !blocks.iter().any(|b| b.depth_pass) {
        let job = match build_once(&sources, &overrides, &mut printed) {
            Ok(job) => job,
            Err(code) => return code,
        };
        let out = output_path(args.output.as_deref(), &job, &args.scenes[0]);
        return match render_job(args, None, job, out, &sources) {
            Ok(()) => ExitCode::SUCCESS,
            Err(code) => code,
        };
    }
    let mut renderer = None;
    let mut paths: Vec<PathBuf> = Vec::new();
    for (n, &k) in frames.iter().enumerate() {
        let world = Overrides {
            world: Some(k),
            ..overrides.clone()
        };
        // each warning once, whichever frame gives it first
        let job = match build_once(&sources, &world, &mut printed) {
            Ok(job) => job,
            Err(code) => return code,
        };
        let number = job.frame_number.unwrap_or(n as i32 + 1);
        let mut out = output_path(args.output.as_deref(), &job, &args.scenes[0]);
        // a depth map goes where the RIB names it: a later pass reads it
        // there (`-o` names the images)
        let depth_map = job
            .display
            .as_ref()
            .filter(|d| shadow_map::is_depth_map_type(&d.kind));
        if let Some(d) = depth_map {
            out = PathBuf::from(&d.name);
        } else if args.output.is_some() && beauty_passes > 1
            || paths.contains(&out)
            || beauty_passes > 1 && job.display_name.is_none()
        {
            // frames that would overwrite each other's file get their number
            out = frame_path(&out, number);
        }
        paths.push(out.clone());
        if let Err(code) = render_job(args, Some(&mut renderer), job, out, &sources) {
            return code;
        }
    }
    ExitCode::SUCCESS
}

/// Writes one display through its driver: the file driver gets the
/// imaging steps for its format (`finish_image`), a plugin the exposed
/// float pixels, which `display::send` converts to the types it asks for.
/// A plugin that cannot be loaded gives a located warning naming the
/// library and the symbol, and the file driver writes the image instead;
/// one that fails later, a warning; the render goes on. A file that cannot
/// be written is an error.
#[allow(clippy::too_many_arguments)]
fn write_display(
    args: &RenderArgs,
    job: &RenderJob,
    spec: &DisplaySpec,
    mode: &str,
    imaging: bool,
    path: &Path,
    raw: &reyes_pipeline::Image,
    depth: &[f32],
    sources: &[RibSource],
) -> Result<(), ExitCode> {
    let warn = |library: &Path, e: &display::DriverError, then: &str| {
        let d = crate::diag::Diagnostic::warning(
            &spec.at,
            format!(
                "display driver {} ({}): {}{then}",
                library.display(),
                e.symbol,
                e.message
            ),
        );
        let files: Vec<_> = sources.iter().chain(&job.archives).cloned().collect();
        eprint!("{}", scene_builder::render_all_in([&d], &files));
    };
    let [width, height] = [raw.width, raw.height];
    if let Some(library) = &spec.library {
        match display::plugin::PluginDriver::load(library) {
            Ok(mut driver) => {
                let mut image = raw.clone();
                if imaging && args.aov == AovArg::Shaded {
                    if let Some(imager) = &job.imager {
                        output::imaging::run_imager(&mut image, imager);
                    }
                    let [gain, gamma] = job.exposure;
                    output::imaging::expose(&mut image, gain, gamma);
                }
                let info = display::OpenInfo {
                    driver: spec.kind.clone(),
                    // the file name the frame gets (numbered where frames
                    // or -o ask), as the file driver writes it
                    filename: path.display().to_string(),
                    width,
                    height,
                    params: driver_params(job, spec),
                };
                let pixels = display::Pixels {
                    image: &image,
                    depth,
                };
                let quantize = job.colour_quantize().filter(|_| imaging);
                let sent = display::send(&mut driver, &info, mode, &pixels, quantize);
                if let Err(e) = sent {
                    warn(library, &e, "");
                }
                return Ok(());
            }
            Err(e) => {
                // a name the file driver cannot write gets the TIFF extension
                let file = match output::check_path(path, args.float) {
                    Ok(()) => path.to_path_buf(),
                    Err(_) => PathBuf::from(format!("{}.tif", path.display())),
                };
                let then = format!("; the image is written to {} instead", file.display());
                warn(library, &e, &then);
                return write_file(args, job, spec, mode, imaging, &file, raw, depth);
            }
        }
    }
    write_file(args, job, spec, mode, imaging, path, raw, depth)
}

/// Writes one display with the file driver, after the imaging steps for
/// its format (`imaging`; an output variable's values are written as they
/// are, as floats where the format holds them).
#[allow(clippy::too_many_arguments)]
fn write_file(
    args: &RenderArgs,
    job: &RenderJob,
    spec: &DisplaySpec,
    mode: &str,
    imaging: bool,
    path: &Path,
    raw: &reyes_pipeline::Image,
    depth: &[f32],
) -> Result<(), ExitCode> {
    let [width, height] = [raw.width, raw.height];
    let (image, float) = if imaging {
        finish_image(raw.clone(), job, path, args)
    } else {
        (raw.clone(), output::check_path(path, true).is_ok())
    };
    let info = display::OpenInfo {
        driver: spec.kind.clone(),
        filename: path.display().to_string(),
        width,
        height,
        params: Vec::new(),
    };
    let mut driver = display::file::FileDriver::new(path, mode, float);
    let pixels = display::Pixels {
        image: &image,
        depth,
    };
    display::send(&mut driver, &info, mode, &pixels, None).map_err(|e| {
        eprintln!("reyes: {}", e.message);
        ExitCode::from(1)
    })
}

/// Writes a depth pass's `Display` of type `zfile` or `shadow`: the
/// nearest surface's camera z per pixel with the camera it was seen from.
fn write_depth_map(
    job: &RenderJob,
    spec: &DisplaySpec,
    path: &Path,
    depth: &[f32],
) -> Result<(), ExitCode> {
    let [width, height] = job.scene.camera.resolution;
    if depth.len() != width as usize * height as usize {
        eprintln!(
            "reyes: {}: the frame's depth has {} values for {width}x{height} pixels (a renderer defect)",
            path.display(),
            depth.len()
        );
        return Err(ExitCode::from(1));
    }
    let map = shadow_map::DepthMap {
        width,
        height,
        depths: depth.to_vec(),
        camera: shadow_map::light_projection(&job.scene.camera, job.world_to_camera),
    };
    let written = if spec.kind.eq_ignore_ascii_case("zfile") {
        shadow_map::write_zfile(path, &map)
    } else {
        shadow_map::write_shadow_map(path, &map)
    };
    written.map_err(|e| {
        eprintln!("reyes: {e}");
        ExitCode::from(1)
    })
}

/// Output variable `v`'s image from the frame, scalars in all three
/// colour channels (a grey image), alpha the coverage.
fn variable_image(
    variables: &[(reyes_pipeline::OutputVariable, reyes_pipeline::Image)],
    v: reyes_pipeline::OutputVariable,
) -> reyes_pipeline::Image {
    let mut image = variables
        .iter()
        .find(|(w, _)| *w == v)
        .map(|(_, i)| i.clone())
        .expect("the frame has the variables the settings asked for");
    if v.components() == 1 {
        for p in image.rgba.chunks_exact_mut(4) {
            p[1] = p[0];
            p[2] = p[0];
        }
    }
    image
}

/// The parameters a plugin driver is opened with: the Display's own,
/// then the renderer's (prman's names).
fn driver_params(job: &RenderJob, spec: &DisplaySpec) -> Vec<(String, display::ParamValue)> {
    use display::ParamValue::{Floats, Ints, Strings};
    let c = &job.scene.camera;
    let [w, h] = c.resolution.map(|v| v as i32);
    let nl = job.world_to_camera.to_cols_array().map(|v| v as f32);
    let mut params = spec.params.clone();
    params.extend([
        ("origin".to_string(), Ints(vec![0, 0])),
        ("OriginalSize".to_string(), Ints(vec![w, h])),
        ("PixelAspectRatio".to_string(), Floats(vec![c.pixel_aspect])),
        ("near".to_string(), Floats(vec![c.clipping[0]])),
        ("far".to_string(), Floats(vec![c.clipping[1]])),
        ("Nl".to_string(), Floats(nl.to_vec())),
        (
            "Software".to_string(),
            Strings(vec![format!("reyes {}", env!("CARGO_PKG_VERSION"))]),
        ),
    ]);
    params
}

/// `out` with the frame number before its extension: `a.tif` → `a.0003.tif`.
pub fn frame_path(out: &Path, number: i32) -> PathBuf {
    let stem = out.file_stem().unwrap_or_default().to_string_lossy();
    let name = match out.extension() {
        Some(ext) => format!("{stem}.{number:04}.{}", ext.to_string_lossy()),
        None => format!("{stem}.{number:04}"),
    };
    out.with_file_name(name)
}

/// Renders one job to `out` (and its extra displays), on `renderer` if
/// one is kept across frames.
fn render_job(
    args: &RenderArgs,
    renderer: Option<&mut Option<Renderer>>,
    mut job: RenderJob,
    out: PathBuf,
    sources: &[RibSource],
) -> Result<(), ExitCode> {
    if let Some(rate) = args.shading_rate() {
        for a in &mut job.scene.attributes {
            a.shading_rate = rate;
        }
    }
    // The primary display (to `-o` when given: then always a file), then
    // the Display "+name" outputs, each through its driver.
    let primary = job.display.clone().unwrap_or_else(|| DisplaySpec {
        name: out.display().to_string(),
        kind: job.display_type.clone(),
        mode: job.display_mode.clone(),
        params: Vec::new(),
        at: crate::diag::Location::new(&std::sync::Arc::from(""), 0, 0),
        library: None,
    });
    let primary = DisplaySpec {
        library: primary.library.clone().filter(|_| args.output.is_none()),
        ..primary
    };
    let primary_map = shadow_map::is_depth_map_type(&primary.kind);
    let mut displays = vec![(primary, out.clone())];
    for d in &job.extra_displays {
        let mut path = PathBuf::from(&d.name);
        if path.extension().is_none() {
            path.set_extension(output::extension_for_display_type(&d.kind));
        }
        displays.push((d.clone(), path));
    }
    // a file the file driver cannot write is found out before rendering
    if displays[0].0.library.is_none() && !primary_map {
        if let Err(e) = check_output(&out, args.float) {
            eprintln!("reyes: {e}");
            return Err(ExitCode::from(1));
        }
    }
    // a depth image needs float samples: found out before rendering
    let depth_only = |mode: &str, path: &Path| {
        mode.eq_ignore_ascii_case("z") && output::check_path(path, true).is_err()
    };
    if depth_only(&job.display_mode, &out) && !primary_map {
        eprintln!(
            "reyes: {}: display mode \"z\" needs a float format (.tif or .exr)",
            out.display()
        );
        return Err(ExitCode::from(1));
    }
    if job.scene.patches.is_empty()
        && job.scene.subdivision_meshes.is_empty()
        && job.scene.quadrics.is_empty()
    {
        eprintln!(
            "reyes: warning: the scene has no primitive this renderer draws; writing an empty image"
        );
    }
    let mut own = None;
    let slot = renderer.unwrap_or(&mut own);
    if slot.is_none() {
        let mut r = Renderer::new().map_err(|e| render_error(&e))?;
        // `--exec auto` measures each scene once where the choices can be
        // kept for the next render (a one-frame render would pay both
        // executors every time otherwise)
        r.set_exec_choices(ExecChoices::file_from_env().map(|f| ExecChoices::with_file(&f)));
        *slot = Some(r);
    }
    let renderer = slot.as_mut().expect("made above");
    let label = out.display().to_string();
    renderer.set_progress(progress::sink(ProgressMode::choose(args.progress), &label));
    // depth is read back only where a display asks for it
    let wants_depth = displays
        .iter()
        .any(|(d, _)| output::mode_has_depth(&d.mode) || shadow_map::is_depth_map_type(&d.kind));
    // each output variable a display asks for, once
    let mut variables = Vec::new();
    for (d, _) in &displays {
        if let Some(v) = scene_builder::output_variable(&d.mode, &job.scene) {
            if !variables.contains(&v) {
                variables.push(v);
            }
        }
    }
    let settings = RenderSettings {
        read_back_depth: wants_depth,
        output_variables: variables,
        ..args.settings()
    };
    let result = renderer.render(&job.scene, &settings);
    // Ends (and clears) the bar before anything else is printed.
    renderer.set_progress(None);
    let mut frame = result.map_err(|e| render_error(&e))?;
    // an RSL imager runs over the shaded pixels on the GPU (the standard
    // ones with the other imaging steps, per display)
    if let (Some(output::imaging::Imager::Shader(program)), AovArg::Shaded) =
        (&job.imager, args.aov)
    {
        let report = renderer
            .run_imager(&job.scene, program, &mut frame.image)
            .map_err(|e| render_error(&e))?;
        if report.loop_cuts > 0 {
            eprintln!(
                "reyes: warning: imager shader {:?}: the loop at {} ran past the loop budget at {} pixels, which left it there",
                program.code.name,
                report.cut_loop.as_deref().unwrap_or("?"),
                report.loop_cuts
            );
        }
    }
    let depth = frame.depth.unwrap_or_default();
    for (spec, path) in &displays {
        if shadow_map::is_depth_map_type(&spec.kind) {
            write_depth_map(&job, spec, path, &depth)?;
            continue;
        }
        let (image, mode, imaging) = match scene_builder::output_variable(&spec.mode, &job.scene) {
            Some(v) => (variable_image(&frame.variables, v), "rgb", false),
            None => (frame.image.clone(), spec.mode.as_str(), true),
        };
        write_display(
            args, &job, spec, mode, imaging, path, &image, &depth, sources,
        )?;
    }
    for w in frame.stats.warnings() {
        eprintln!("reyes: warning: {w}");
    }
    if args.stats {
        println!("{}", frame.stats);
    }
    Ok(())
}

pub fn check(args: &CheckArgs) -> ExitCode {
    match load(&args.scenes, &Overrides::default()) {
        Ok(job) => {
            let c = &job.scene.camera;
            let names: Vec<String> = args
                .scenes
                .iter()
                .map(|p| p.display().to_string())
                .collect();
            let quadrics = match job.scene.quadrics.len() {
                0 => String::new(),
                n => format!(", {n} quadrics"),
            };
            println!(
                "{}: {} patches{quadrics}, {} lights, {} attribute sets, {}x{}, {:?}, {} warnings",
                names.join(" "),
                job.scene.patches.len(),
                job.scene.lights.len(),
                job.scene.attributes.len(),
                c.resolution[0],
                c.resolution[1],
                c.projection,
                job.warnings.len()
            );
            ExitCode::SUCCESS
        }
        Err(code) => code,
    }
}

pub fn run(cli: &Cli) -> ExitCode {
    match &cli.command {
        Command::Render(args) => render(args),
        Command::Check(args) => check(args),
        Command::View(args) => crate::view::run(&args.options()),
        Command::Maketx(args) => crate::maketx::run(args),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_factorization() {
        let cases = [
            (1, [1, 1]),
            (4, [2, 2]),
            (8, [4, 2]),
            (16, [4, 4]),
            (6, [3, 2]),
            (7, [7, 1]),
            (12, [4, 3]),
        ];
        for (n, want) in cases {
            assert_eq!(pixel_samples_for(n), want, "{n}");
        }
    }

    #[test]
    fn parses_render_flags() {
        let cli = Cli::try_parse_from([
            "reyes",
            "render",
            "a.rib",
            "-o",
            "x.png",
            "--res",
            "320",
            "200",
            "--samples",
            "9",
            "--exec",
            "multipass",
            "--stats",
            "--hole-factor",
            "0.2",
            "--bound",
            "bbox",
        ])
        .unwrap();
        let Command::Render(args) = cli.command else {
            panic!("not render")
        };
        assert_eq!(args.overrides().resolution, Some([320, 200]));
        assert_eq!(args.overrides().pixel_samples, Some([3, 3]));
        let s = args.settings();
        assert_eq!(
            (s.exec, s.bound, s.hole_factor),
            (Exec::Multipass, BoundFormula::BoundingBox, 0.2)
        );
        assert!(args.stats && !args.float);
        assert!(Cli::try_parse_from(["reyes", "render", "a.rib", "--res", "0", "5"]).is_err());
        assert!(Cli::try_parse_from(["reyes", "render", "a.rib", "--exec", "fast"]).is_err());
        for bad in ["nan", "inf", "-0.5", "11"] {
            let r = Cli::try_parse_from(["reyes", "render", "a.rib", "--hole-factor", bad]);
            assert!(r.is_err(), "--hole-factor {bad} accepted");
        }
    }

    #[test]
    fn quality_presets_map_and_yield_to_flags() {
        let parse = |extra: &[&str]| {
            let mut argv = vec!["reyes", "render", "a.rib"];
            argv.extend_from_slice(extra);
            let Command::Render(args) = Cli::try_parse_from(argv).unwrap().command else {
                panic!("not render")
            };
            args
        };
        // No preset: the RIB's ShadingRate and PixelSamples, default knobs.
        let plain = parse(&[]);
        assert_eq!(plain.shading_rate(), None);
        assert_eq!(plain.overrides().pixel_samples, None);
        // The executor is `auto` (the library's default is the megakernel).
        assert_eq!(
            plain.settings(),
            RenderSettings {
                exec: Exec::Auto,
                ..RenderSettings::default()
            }
        );
        for (name, q) in [
            ("draft", Quality::Draft),
            ("default", Quality::Default),
            ("final", Quality::Final),
        ] {
            let args = parse(&["--quality", name]);
            let p = q.preset();
            assert_eq!(q.name(), name);
            assert_eq!(args.shading_rate(), Some(p.shading_rate));
            assert_eq!(
                args.overrides().pixel_samples,
                Some(pixel_samples_for(p.samples))
            );
            let s = args.settings();
            assert_eq!((s.hole_factor, s.bound), (p.hole_factor, p.bound));
            // Explicit flags win over the preset.
            let args = parse(&[
                "--quality",
                name,
                "--samples",
                "2",
                "--hole-factor",
                "0.3",
                "--bound",
                "bbox",
            ]);
            assert_eq!(args.overrides().pixel_samples, Some([2, 1]));
            let s = args.settings();
            assert_eq!((s.hole_factor, s.bound), (0.3, BoundFormula::BoundingBox));
        }
        // Draft is cheaper than default, default than final.
        let [d, m, f] = [Quality::Draft, Quality::Default, Quality::Final].map(Quality::preset);
        assert!(d.shading_rate > m.shading_rate && m.shading_rate > f.shading_rate);
        assert!(d.samples < m.samples && m.samples < f.samples);
        assert!(Cli::try_parse_from(["reyes", "render", "a.rib", "--quality", "best"]).is_err());
    }

    #[test]
    fn output_checks() {
        assert!(check_output(Path::new("a.png"), false).is_ok());
        assert!(check_output(Path::new("a.PNG"), true).is_err());
        assert!(check_output(Path::new("a.tiff"), true).is_ok());
        assert!(check_output(Path::new("a.jpg"), false).is_err());
        assert!(check_output(Path::new("a.exr"), true).is_ok());
        assert!(check_output(Path::new("a.exr"), false).is_ok());
        assert!(check_output(Path::new("no/such/dir/a.png"), false)
            .unwrap_err()
            .contains("does not exist"));
        // a place no file can be made (procfs), even as root
        if Path::new("/proc/self").is_dir() {
            let e = check_output(Path::new("/proc/reyes-unwritable.png"), false).unwrap_err();
            assert!(e.contains("cannot be written"), "{e}");
        }
        // checking leaves no file behind
        let dir = std::env::temp_dir().join(format!("reyes-check-output-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        assert!(check_output(&dir.join("new.png"), false).is_ok());
        assert!(!dir.join("new.png").exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
