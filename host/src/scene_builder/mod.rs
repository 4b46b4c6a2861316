//! Builds a [`reyes_pipeline::Scene`] from RIB requests: the RISpec 3.2
//! options, graphics state stack and transforms, with every primitive
//! converted to the pipeline's camera-space primitives.
//!
//! [`build`] is the entry. The builder ([`SceneBuilder`], `builder.rs`) is
//! a router: each request goes to the part that owns it — `frame.rs`
//! (blocks, options in force, the camera), `options.rs` (the option
//! requests), `state.rs` (transforms and attributes), `shaders/` (shaders,
//! lights, named spaces) or one file per primitive kind in `geometry/` —
//! and every part writes into `output.rs` (the scene, its world copy, the
//! warnings).
//!
//! Matrices are glam `DMat4`s in glam's column-vector convention: a RIB
//! row-vector matrix `M` is stored as `Mᵀ` (`DMat4::from_cols_array` of the
//! RIB numbers), so "premultiply the CTM" (RISpec) is `ctm = ctm * t` here,
//! and `t` applies to points first.

mod attribute_lookups;
mod builder;
mod detail;
mod dynamic_load;
mod frame;
mod geometry;
mod hider;
mod instancing;
mod make_texture;
mod options;
mod output;
mod procedurals;
mod shaders;
mod solids;
mod state;
mod trim;
mod world;

use crate::diag::Diagnostic;
use crate::rib::{self, ParamList};
use crate::shading::{ShaderEnv, Strict};
use glam::DMat4;
use reyes_pipeline::Scene;
use std::path::PathBuf;

pub use builder::SceneBuilder;
pub use options::{output_variable, DisplaySpec, QuantizeSpec};
pub use world::{WorldLight, WorldScene};

/// Command-line settings that replace the RIB's options.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Overrides {
    /// Replaces `Format`'s resolution (the pixel aspect ratio stays). The
    /// default screen window follows it; an explicit `ScreenWindow` or
    /// `FrameAspectRatio` in the RIB is kept as written.
    pub resolution: Option<[u32; 2]>,
    /// Replaces `PixelSamples`.
    pub pixel_samples: Option<[u32; 2]>,
    /// Renders world block `k` (0-based, in file order) and skips the
    /// others silently; `None`: the first that is not a depth pass, later
    /// ones warned about (`reyes render` renders each block in turn).
    pub world: Option<usize>,
    /// Replaces `Option "limits" "texturememory"` (bytes).
    pub texture_memory: Option<u64>,
}

/// One world block of the input, as the build saw it.
#[derive(Clone, Debug, PartialEq)]
pub struct WorldBlock {
    /// The `FrameBegin` number around it, if any.
    pub frame: Option<i32>,
    /// Its display is a depth pass (a shadow map's): `reyes render`
    /// renders it, `reyes view` shows the next block.
    pub depth_pass: bool,
}

/// A scene ready to render and what to do with the image.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderJob {
    pub scene: Scene,
    /// The primary `Display`'s name; `None` when the RIB has no `Display`.
    pub display_name: Option<String>,
    /// `"file"`, `"framebuffer"`, ... (`"file"` when not given).
    pub display_type: String,
    /// `"rgb"`, `"rgba"`, ... (`"rgba"` when not given).
    pub display_mode: String,
    /// `Display "+name"` outputs (name without the `+`, type, mode).
    pub extra_displays: Vec<DisplaySpec>,
    /// The primary `Display` in full (its driver and parameters); the
    /// fields above give its name, type and mode with their defaults.
    pub display: Option<DisplaySpec>,
    /// World to camera space (`Nl` for display drivers).
    pub world_to_camera: glam::DMat4,
    /// Every world block of the input, in order (the job renders one).
    pub world_blocks: Vec<WorldBlock>,
    /// The `FrameBegin` number of the world block rendered, if any.
    pub frame_number: Option<i32>,
    /// `Exposure` gain and gamma.
    pub exposure: [f64; 2],
    /// `Imager`: the standard imager run on the final pixels, if any.
    pub imager: Option<crate::output::imaging::Imager>,
    /// `Quantize` requests in order (later ones of a type win).
    pub quantize: Vec<QuantizeSpec>,
    /// `Option` requests, in order, for later consumers.
    pub options: Vec<(String, ParamList)>,
    /// Warnings in source order.
    pub warnings: Vec<Diagnostic>,
    /// The archives `ReadArchive` read (their text for the messages).
    pub archives: Vec<RibSource>,
    /// The files the build read, normalized
    /// ([`crate::shading::normalize_path`]) and sorted: every `.sl` compiled
    /// from disk and the includes rslc read (the embedded standard library
    /// `@` has no files), the `manifest.json` of prebuilt bundles, every
    /// texture file loaded (or found and unreadable). What `reyes view`
    /// watches besides the RIB.
    pub dependencies: Vec<PathBuf>,
    /// The files looked for and missing, whose appearance would change the
    /// result: `dir/name.sl` of the shader searchpath's directories before
    /// the one `name` was found in (all of them when it was not found),
    /// likewise for textures. `reyes view` watches them too.
    pub candidates: Vec<PathBuf>,
    /// The textures loaded from files, so that a viewer can reload one.
    pub texture_files: Vec<TextureSource>,
}

impl RenderJob {
    /// The `Quantize "rgba"` in force (the last one given), if any.
    pub fn colour_quantize(&self) -> Option<crate::output::imaging::Quantize> {
        self.quantize
            .iter()
            .rev()
            .find(|q| q.kind.eq_ignore_ascii_case("rgba"))
            .map(|q| crate::output::imaging::Quantize {
                one: q.one,
                min: q.min,
                max: q.max,
                dither: q.dither,
            })
    }
}

/// A texture the build loaded from a file.
#[derive(Clone, Debug, PartialEq)]
pub struct TextureSource {
    /// The file, normalized as [`RenderJob::dependencies`].
    pub path: PathBuf,
    /// The name shaders look it up by.
    pub name: String,
    /// Its index in `Scene::textures`.
    pub index: u32,
}

/// Building failed: the error, and the warnings that came before it.
#[derive(Clone, Debug, PartialEq)]
pub struct BuildError {
    pub warnings: Vec<Diagnostic>,
    pub error: Diagnostic,
    /// The archives read until it failed (their text for the messages;
    /// boxed to keep the error small).
    pub archives: Box<[RibSource]>,
    /// The files the build read and looked for until it failed
    /// ([`RenderJob::dependencies`] then [`RenderJob::candidates`]): a
    /// viewer watches them so that fixing a broken shader recovers.
    pub files: Vec<PathBuf>,
}

impl BuildError {
    /// Warnings then the error, each with its source line and caret.
    pub fn render(&self, source: Option<&str>) -> String {
        let mut all: Vec<&Diagnostic> = self.warnings.iter().collect();
        all.push(&self.error);
        render_with_archives(all, source, &self.archives)
    }
}

/// One RIB input: its text and the name messages give it (a path, or
/// `<stdin>`).
#[derive(Clone, Debug, PartialEq)]
pub struct RibSource {
    pub name: String,
    pub text: String,
}

/// Renders diagnostics one after another, each with the source line of the
/// input it names (matched by file name among `sources`).
pub fn render_all_in<'d>(
    diags: impl IntoIterator<Item = &'d Diagnostic>,
    sources: &[RibSource],
) -> String {
    let mut out = String::new();
    for d in diags {
        let text = sources
            .iter()
            .find(|s| *s.name == *d.loc.file)
            .map(|s| s.text.as_str());
        out.push_str(&d.render(text));
        out.push('\n');
    }
    out
}

/// Renders diagnostics one after another, each with its source line: from
/// the archive it names among `archives`, else from `source`.
pub fn render_with_archives<'d>(
    diags: impl IntoIterator<Item = &'d Diagnostic>,
    source: Option<&str>,
    archives: &[RibSource],
) -> String {
    let mut out = String::new();
    for d in diags {
        let text = archives
            .iter()
            .find(|a| *a.name == *d.loc.file)
            .map(|a| a.text.as_str())
            .or(source);
        out.push_str(&d.render(text));
        out.push('\n');
    }
    out
}

/// Renders diagnostics one after another, newline-separated.
pub fn render_all<'d>(
    diags: impl IntoIterator<Item = &'d Diagnostic>,
    source: Option<&str>,
) -> String {
    let mut out = String::new();
    for d in diags {
        out.push_str(&d.render(source));
        out.push('\n');
    }
    out
}

impl RibSource {
    pub fn new(name: impl Into<String>, text: impl Into<String>) -> RibSource {
        RibSource {
            name: name.into(),
            text: text.into(),
        }
    }
}

/// How to build: the command line's overrides, where shaders come from,
/// and what the viewer needs besides the job.
#[derive(Clone, Debug, Default)]
pub struct BuildOptions {
    pub overrides: Overrides,
    /// Where shaders are found and cached; `None`: relative to the first
    /// input's directory, with the process-wide cache
    /// ([`ShaderEnv::for_file`]).
    pub shaders: Option<ShaderEnv>,
    /// The viewer's strict mode ([`Strict`]): a shader that does not
    /// compile, or a shader or texture file of `strict.required` gone or
    /// unreadable, is the build's located error instead of a warning and a
    /// fallback.
    pub strict: Option<Strict>,
    /// Also keep the scene in world space ([`Built::world`]), so that a
    /// viewer can move the camera.
    pub keep_world: bool,
}

impl BuildOptions {
    /// The defaults with `overrides`.
    pub fn with_overrides(overrides: &Overrides) -> BuildOptions {
        BuildOptions {
            overrides: overrides.clone(),
            ..BuildOptions::default()
        }
    }
}

/// What [`build`] makes.
#[derive(Clone, Debug)]
pub struct Built {
    pub job: RenderJob,
    /// With [`BuildOptions::keep_world`]: the scene in world space with the
    /// RIB's world-to-camera matrix ([`WorldScene::place`]).
    pub world: Option<WorldScene>,
}

/// Parses the RIB inputs in order as one stream ([`rib::parse_sequence`])
/// and builds the job.
pub fn build(sources: &[RibSource], options: &BuildOptions) -> Result<Built, BuildError> {
    let first = sources.first().map_or("", |s| s.name.as_str());
    let shaders = options
        .shaders
        .clone()
        .unwrap_or_else(|| ShaderEnv::for_file(first));
    let mut builder = SceneBuilder::new(options.overrides.clone(), shaders, options.strict.clone());
    if options.keep_world {
        builder.out.world = Some(WorldScene::default());
    }
    let list: Vec<(&str, &str)> = sources
        .iter()
        .map(|s| (s.text.as_str(), s.name.as_str()))
        .collect();
    let result = rib::parse_sequence(&list, &mut builder).and_then(|eof| builder.check_end(&eof));
    if let Err(error) = result {
        let files = builder.take_dependencies();
        let (paths, archives): (Vec<PathBuf>, Vec<RibSource>) =
            std::mem::take(&mut builder.archives).into_iter().unzip();
        return Err(BuildError {
            warnings: std::mem::take(&mut builder.out.warnings),
            error,
            files: [files.read, files.candidates, paths]
                .concat()
                .into_iter()
                .filter(|p| !p.as_os_str().is_empty())
                .collect(),
            archives: archives.into_boxed_slice(),
        });
    }
    let world = builder.out.world.take().map(|mut world| {
        world.world_to_camera = builder.frame.world_to_camera;
        world.options = builder.frame.frozen.clone();
        world
    });
    Ok(Built {
        job: builder.into_job(),
        world,
    })
}

/// The f32 matrix the pipeline takes: columns, `m[c][r]`.
fn matrix_f32(m: &DMat4) -> [[f32; 4]; 4] {
    m.to_cols_array_2d().map(|c| c.map(|x| x as f32))
}
