//! RISpec options (camera, display, imaging) with their defaults, and the
//! camera they make at `WorldBegin`.

use super::output::Output;
use super::Overrides;
use crate::diag::{Diagnostic, Location, RiResult};
use crate::rib::{ParamList, Values};
use crate::shading::searchpath::{self, PathEntry};
use reyes_pipeline::{Camera, FilterKind, PixelFilter, Projection};
use std::path::{Path, PathBuf};

/// The primary `Display`.
#[derive(Clone, Debug, PartialEq)]
pub struct DisplaySpec {
    pub name: String,
    pub kind: String,
    pub mode: String,
    /// The request's parameters, for the driver.
    pub params: Vec<(String, crate::display::ParamValue)>,
    /// Where the request is, for the driver's warnings.
    pub at: Location,
    /// The plugin driving it (`None`: the built-in file driver), found
    /// on the display searchpath when the frame's options are final.
    pub library: Option<PathBuf>,
}

impl DisplaySpec {
    /// A depth-only output: mode `z`, or a `zfile`/`shadow` display (the
    /// first pass of a shadow-mapped file).
    pub fn is_depth_only(&self) -> bool {
        let kind = self.kind.to_ascii_lowercase();
        self.mode.eq_ignore_ascii_case("z") || kind == "zfile" || kind == "shadow"
    }
}

/// The colour modes of a display (the rest name output variables).
const COLOUR_MODES: [&str; 6] = ["rgb", "rgba", "a", "z", "rgbz", "rgbaz"];

/// The output variable a display mode names (`"N"`, `"varying normal N"`,
/// `"color Ci"`, or an output parameter of `scene`'s surface or
/// displacement shaders, `"varying float myaov"`), if it is one this
/// renderer makes.
pub fn output_variable(
    mode: &str,
    scene: &reyes_pipeline::Scene,
) -> Option<reyes_pipeline::OutputVariable> {
    use reyes_pipeline::{OutputVariable, ParamType, ShaderKind};
    let name = mode.rsplit(' ').next().unwrap_or(mode);
    if let Some(v) = OutputVariable::from_name(name) {
        return Some(v);
    }
    if COLOUR_MODES.contains(&mode.to_ascii_lowercase().as_str()) {
        return None;
    }
    scene
        .shaders
        .shaders
        .iter()
        .filter(|s| matches!(s.kind, ShaderKind::Surface | ShaderKind::Displacement))
        .flat_map(|s| &s.params)
        .find(|p| p.output && p.name == name && p.array_length.is_none())
        .and_then(|p| match p.ty {
            ParamType::Float => Some(1),
            ParamType::Triple => Some(3),
            _ => None,
        })
        .map(|components| OutputVariable::Shader {
            name: reyes_shaderlibs::hash::string_hash(name),
            components,
        })
}

/// A parameter value as a display driver gets it (floats narrowed).
fn driver_value(v: &Values) -> crate::display::ParamValue {
    use crate::display::ParamValue;
    match v {
        Values::Floats(f) => ParamValue::Floats(f.iter().map(|&x| x as f32).collect()),
        Values::Integers(i) => ParamValue::Ints(i.clone()),
        Values::Strings(s) => ParamValue::Strings(s.clone()),
    }
}

/// One `Quantize` request.
#[derive(Clone, Debug, PartialEq)]
pub struct QuantizeSpec {
    pub kind: String,
    pub one: i32,
    pub min: i32,
    pub max: i32,
    pub dither: f64,
}

/// Frame options; `FrameBegin`/`FrameEnd` save and restore them.
#[derive(Clone, Debug)]
pub(super) struct Options {
    pub resolution: [u32; 2],
    pub pixel_aspect: f64,
    /// `None` until `FrameAspectRatio`: then it follows the resolution.
    pub frame_aspect: Option<f64>,
    /// `None` until `ScreenWindow`: then it follows the frame aspect.
    pub screen_window: Option<[f64; 4]>,
    pub projection: Projection,
    pub clipping: [f64; 2],
    pub pixel_samples: [u32; 2],
    pub filter: PixelFilter,
    pub display: Option<DisplaySpec>,
    /// `Display "+name"`: more outputs of the same frame.
    pub extra_displays: Vec<DisplaySpec>,
    pub exposure: [f64; 2],
    /// `Imager` (`background`, `clamptoalpha`).
    pub imager: Option<crate::output::imaging::Imager>,
    pub quantize: Vec<QuantizeSpec>,
    pub user: Vec<(String, ParamList)>,
    /// `Option "searchpath" "shader"`: where shaders are looked for.
    pub shader_path: Vec<PathEntry>,
    /// `Option "searchpath" "texture"`: where textures are looked for.
    pub texture_path: Vec<PathBuf>,
    /// `Option "searchpath" "archive"`: where `ReadArchive` looks after the
    /// including file's directory.
    pub archive_path: Vec<PathBuf>,
    /// `Option "searchpath" "procedural"`: where `RunProgram` looks.
    pub procedural_path: Vec<PathBuf>,
    /// `Option "searchpath" "display"`: where display drivers are found.
    pub display_path: Vec<PathBuf>,
    /// The RIB file's directory, which relative searchpaths start from.
    pub base_dir: PathBuf,
    /// `CropWindow` (xmin xmax ymin ymax of the image, NDC).
    pub crop: Option<[f64; 4]>,
    /// `Hider "hidden" "jitter"`.
    pub jitter: bool,
    /// `Shutter` (kept; motion blur is not rendered yet).
    pub shutter: [f64; 2],
    /// `RelativeDetail`: scales the raster areas `DetailRange` compares.
    pub relative_detail: f64,
    /// `Option "limits" "texturememory"` (KiB, as PRMan's), in bytes: what
    /// textures may take on the GPU before they are paged.
    pub texture_memory: Option<u64>,
}

impl Default for Options {
    fn default() -> Self {
        let camera = Camera::default();
        Options {
            resolution: camera.resolution,
            pixel_aspect: f64::from(camera.pixel_aspect),
            frame_aspect: None,
            screen_window: None,
            projection: Projection::Orthographic,
            clipping: camera.clipping.map(f64::from),
            pixel_samples: camera.pixel_samples,
            filter: camera.filter,
            display: None,
            extra_displays: Vec::new(),
            exposure: [1.0, 1.0],
            imager: None,
            quantize: Vec::new(),
            user: Vec::new(),
            shader_path: searchpath::default_shader_path(Path::new("")),
            texture_path: searchpath::default_texture_path(Path::new("")),
            archive_path: searchpath::default_texture_path(Path::new("")),
            procedural_path: searchpath::default_texture_path(Path::new("")),
            display_path: searchpath::default_texture_path(Path::new("")),
            base_dir: PathBuf::new(),
            crop: None,
            jitter: true,
            shutter: [0.0, 0.0],
            relative_detail: 1.0,
            texture_memory: None,
        }
    }
}

/// The image and screen window of crop window `c` (xmin xmax ymin ymax,
/// y down) of an image of `res` pixels over screen window `w`.
pub fn crop(res: [u32; 2], w: [f64; 4], c: [f64; 4]) -> ([u32; 2], [f64; 4]) {
    let px = |r: u32, f: f64| (f64::from(r) * f).ceil().clamp(0.0, f64::from(r));
    let (x0, x1) = (px(res[0], c[0]), px(res[0], c[1]));
    let (y0, y1) = (px(res[1], c[2]), px(res[1], c[3]));
    let (x1, y1) = (x1.max(x0 + 1.0), y1.max(y0 + 1.0));
    let sx = |p: f64| w[0] + (w[1] - w[0]) * p / f64::from(res[0]);
    let sy = |p: f64| w[3] - (w[3] - w[2]) * p / f64::from(res[1]);
    (
        [(x1 - x0) as u32, (y1 - y0) as u32],
        [sx(x0), sx(x1), sy(y1), sy(y0)],
    )
}

/// RISpec: aspect >= 1 spans [-a, a] x [-1, 1], else [-1, 1] x [-1/a, 1/a].
pub fn default_screen_window(frame_aspect: f64) -> [f64; 4] {
    if frame_aspect >= 1.0 {
        [-frame_aspect, frame_aspect, -1.0, 1.0]
    } else {
        [-1.0, 1.0, -1.0 / frame_aspect, 1.0 / frame_aspect]
    }
}

impl Options {
    /// The defaults for a RIB file in `base_dir`: shaders from there, then
    /// the standard library; textures from there.
    pub fn for_base_dir(base_dir: &Path) -> Options {
        Options {
            shader_path: searchpath::default_shader_path(base_dir),
            texture_path: searchpath::default_texture_path(base_dir),
            archive_path: searchpath::default_texture_path(base_dir),
            procedural_path: searchpath::default_texture_path(base_dir),
            display_path: searchpath::default_texture_path(base_dir),
            base_dir: base_dir.to_path_buf(),
            ..Options::default()
        }
    }

    /// The file `ReadArchive name` at `at` reads: `name` itself if it is
    /// absolute, else the first that exists of the including file's
    /// directory and the archive searchpath's; a located error naming
    /// where it looked otherwise.
    pub fn find_archive(&self, at: &Location, name: &str) -> RiResult<PathBuf> {
        let p = Path::new(name);
        if p.is_absolute() {
            return if p.is_file() {
                Ok(p.to_path_buf())
            } else {
                Err(Diagnostic::error(at, format!("archive {name:?} not found")))
            };
        }
        let including = Path::new(&*at.file).parent().unwrap_or(Path::new(""));
        let mut dirs = vec![including.to_path_buf()];
        dirs.extend(self.archive_path.iter().cloned());
        let mut looked = Vec::new();
        for d in dirs {
            let candidate = searchpath::resolve_dir(name, &d);
            if candidate.is_file() {
                return Ok(candidate);
            }
            let shown = d.display().to_string();
            if !looked.contains(&shown) {
                looked.push(shown);
            }
        }
        let looked: Vec<String> = looked
            .into_iter()
            .map(|d| if d.is_empty() { ".".to_string() } else { d })
            .collect();
        Err(Diagnostic::error(
            at,
            format!(
                "archive {name:?} not found (looked in {}; Option \"searchpath\" \"archive\" adds directories)",
                looked.join(", ")
            ),
        ))
    }

    pub fn camera(&self, overrides: &Overrides) -> Camera {
        let resolution = overrides.resolution.unwrap_or(self.resolution);
        let frame_aspect = self
            .frame_aspect
            .unwrap_or(f64::from(resolution[0]) * self.pixel_aspect / f64::from(resolution[1]));
        let window = self
            .screen_window
            .unwrap_or_else(|| default_screen_window(frame_aspect));
        // CropWindow: the pixels ceil(res * min) .. ceil(res * max) - 1 of
        // the image (RISpec), as an image of their own with the matching
        // part of the screen window
        let (resolution, window) = match self.crop {
            Some(c) => crop(resolution, window, c),
            None => (resolution, window),
        };
        Camera {
            jitter: self.jitter,
            resolution,
            pixel_aspect: self.pixel_aspect as f32,
            screen_window: window.map(|x| x as f32),
            projection: self.projection,
            // RI_INFINITY (1e38 or more) and tiny RI_EPSILONs must stay
            // representable and non-zero in f32.
            clipping: self
                .clipping
                .map(|x| x.clamp(f64::from(f32::MIN_POSITIVE), f64::from(f32::MAX)) as f32),
            pixel_samples: overrides.pixel_samples.unwrap_or(self.pixel_samples),
            filter: self.filter,
        }
    }
}

/// The option requests; the caller has checked that options may change
/// ([`super::frame::Frame::option_allowed`]).
impl Options {
    pub fn display(
        &mut self,
        at: &Location,
        name: &str,
        kind: &str,
        mode: &str,
        params: &ParamList,
        out: &mut Output,
    ) -> RiResult {
        // modes the outputs write: colour, alpha, depth, and output
        // variables: the surface's (`"N"`, `"varying normal N"`) and the
        // output parameters of its shaders, which are known only once the
        // world is built (`resolve_output_variables`)
        let lower = mode.to_ascii_lowercase();
        let colour = COLOUR_MODES.contains(&lower.as_str());
        let mut file = name.trim_start_matches('+').to_string();
        if crate::shadow_map::is_depth_map_type(kind) && Path::new(&file).is_relative() {
            // a depth map goes beside the RIB file, where `MakeShadow` and
            // `shadow()` look for relative names, wherever reyes runs
            file = self.base_dir.join(&file).display().to_string();
        }
        let spec = DisplaySpec {
            name: file,
            kind: kind.to_string(),
            mode: if colour {
                mode.to_string()
            } else {
                // the variable's own name ("varying normal N" is "N")
                mode.rsplit(' ').next().unwrap_or(mode).to_string()
            },
            params: params
                .params
                .iter()
                .map(|p| (p.name.clone(), driver_value(&p.values)))
                .collect(),
            at: at.clone(),
            library: None,
        };
        let _ = out;
        if name.starts_with('+') {
            self.extra_displays.push(spec);
            return Ok(());
        }
        // a new primary display starts the list again (RISpec)
        self.extra_displays.clear();
        self.display = Some(spec);
        Ok(())
    }

    /// Checks every display's mode against what `scene` can output: an
    /// extra display whose mode names no output variable (a built-in one
    /// or an output parameter of its surface or displacement shaders) is
    /// not written, the primary one writes "rgba"; both warn at the
    /// Display.
    pub fn resolve_output_variables(&mut self, out: &mut Output) {
        let scene = &out.scene;
        let known = |d: &DisplaySpec| {
            COLOUR_MODES.contains(&d.mode.to_ascii_lowercase().as_str())
                || output_variable(&d.mode, scene).is_some()
        };
        let primary_known = self.display.as_ref().map(known);
        let extra_known: Vec<bool> = self.extra_displays.iter().map(known).collect();
        let why = |d: &DisplaySpec| {
            format!(
                "display mode {:?} is not an output variable of this scene (P, N, Ng, Ci, Oi, Cs, Os, s, t, u, v, or an output parameter of float, color, point, vector or normal type of a surface or displacement shader)",
                d.mode
            )
        };
        if let (Some(d), Some(false)) = (self.display.as_mut(), primary_known) {
            out.warn(&d.at, format!("{}; \"rgba\" is written", why(d)));
            d.mode = "rgba".into();
        }
        let mut k = extra_known.into_iter();
        self.extra_displays.retain(|d| {
            let known = k.next().unwrap_or(false);
            if !known {
                out.warn(
                    &d.at,
                    format!("{}; the display {:?} is not written", why(d), d.name),
                );
            }
            known
        });
    }

    /// Finds the plugin of every display not built in, warning (at the
    /// Display) for those not found: they are written by the file driver.
    pub fn find_display_drivers(&mut self, out: &mut Output) {
        let search = self.display_path.clone();
        for d in self
            .display
            .iter_mut()
            .chain(self.extra_displays.iter_mut())
        {
            match crate::display::find_driver(&d.kind, &search) {
                Ok(library) => d.library = library,
                Err(why) => out.warn(
                    &d.at,
                    format!("{why}; the image is written as a file instead"),
                ),
            }
        }
    }

    pub fn format(&mut self, at: &Location, x: i32, y: i32, aspect: f64) -> RiResult {
        if x < 1 || y < 1 || x > 65536 || y > 65536 {
            return Err(Diagnostic::error(
                at,
                format!("`Format` resolution must be 1 to 65536 pixels, got {x} x {y}"),
            ));
        }
        // RISpec: a non-positive pixel aspect ratio means "the device's",
        // and a file's pixels are square. The GPU keeps it as an f32.
        if aspect.is_nan() || aspect > 1e6 || (aspect > 0.0 && aspect < 1e-6) {
            return Err(Diagnostic::error(
                at,
                format!(
                    "`Format` pixel aspect ratio must be 1e-6 to 1e6 (or 0 or less: square), got {}",
                    crate::rib::write::number_text(aspect)
                ),
            ));
        }
        self.pixel_aspect = if aspect > 0.0 { aspect } else { 1.0 };
        self.resolution = [x as u32, y as u32];
        Ok(())
    }

    /// `Imager` of a standard imager: `background` (its colour, default
    /// white) and `clamptoalpha` run on the final pixels; `""` or `"null"`
    /// none. (The builder makes RSL imager shaders' programs.)
    pub fn imager(
        &mut self,
        at: &Location,
        name: &str,
        params: &ParamList,
        out: &mut Output,
    ) -> RiResult {
        use crate::output::imaging::Imager;
        let mut colour = [1.0f32; 3];
        for p in &params.params {
            match (name, p.name.as_str()) {
                ("background", "background") => match p.floats() {
                    Some(v) if v.len() == 3 => colour = [v[0], v[1], v[2]].map(|x| x as f32),
                    _ => {
                        return Err(Diagnostic::error(
                            &p.loc,
                            "imager \"background\": \"background\" takes a colour (3 numbers)",
                        ))
                    }
                },
                _ => out.warn(
                    &p.loc,
                    format!("imager {name:?} has no parameter {:?}; ignored", p.name),
                ),
            }
        }
        self.imager = match name {
            "" | "null" => None,
            "background" => Some(Imager::Background(colour)),
            "clamptoalpha" => Some(Imager::ClampToAlpha),
            other => {
                out.warn(
                    at,
                    format!("imager shader {other:?} is not run (the standard background and clamptoalpha are); the pixels are left as rendered"),
                );
                None
            }
        };
        Ok(())
    }

    pub fn frame_aspect_ratio(&mut self, at: &Location, aspect: f64) -> RiResult {
        if aspect <= 0.0 {
            return Err(Diagnostic::error(
                at,
                format!("`FrameAspectRatio` must be positive, got {aspect}"),
            ));
        }
        self.frame_aspect = Some(aspect);
        Ok(())
    }

    pub fn screen_window(&mut self, at: &Location, w: [f64; 4]) -> RiResult {
        if w[0] == w[1] || w[2] == w[3] {
            return Err(Diagnostic::error(
                at,
                "`ScreenWindow` has zero width or height",
            ));
        }
        self.screen_window = Some(w);
        Ok(())
    }

    pub fn projection(
        &mut self,
        at: &Location,
        name: &str,
        params: &ParamList,
        out: &mut Output,
    ) -> RiResult {
        self.projection = match name {
            "perspective" => {
                let mut fov = 90.0;
                if let Some(p) = params.get("fov") {
                    fov = match (&p.values, p.values.len()) {
                        (Values::Floats(v), 1) => v[0],
                        _ => {
                            return Err(Diagnostic::error(
                                &p.loc,
                                "\"fov\" takes one number (degrees)",
                            ));
                        }
                    };
                    if !(fov > 0.0 && fov < 180.0) {
                        return Err(Diagnostic::error(
                            &p.loc,
                            format!("\"fov\" must be between 0 and 180 degrees, got {fov}"),
                        ));
                    }
                }
                Projection::Perspective {
                    fov_degrees: fov as f32,
                }
            }
            "orthographic" | "null" | "" => Projection::Orthographic,
            other => {
                out.warn_once(
                    format!("projection {other}"),
                    at,
                    format!("unknown projection {other:?}: using orthographic (RISpec)"),
                );
                Projection::Orthographic
            }
        };
        Ok(())
    }

    pub fn clipping(&mut self, at: &Location, near: f64, far: f64) -> RiResult {
        // a near plane closer than RI_EPSILON (1e-10) is taken at it, a far
        // one beyond the largest f32 at that (`camera`); far must then be
        // beyond near as the GPU's f32 sees them
        let clamped = near.max(1e-10);
        let f32_far = far.min(f64::from(f32::MAX)) as f32;
        if !(near > 0.0 && f32_far > clamped as f32) {
            return Err(Diagnostic::error(
                at,
                format!(
                    "`Clipping` needs 0 < near < far (near taken at 1e-10 at least, in f32), got {} {}",
                    crate::rib::write::number_text(near),
                    crate::rib::write::number_text(far)
                ),
            ));
        }
        let near = clamped;
        self.clipping = [near, far];
        Ok(())
    }

    pub fn pixel_samples(&mut self, at: &Location, x: f64, y: f64) -> RiResult {
        if x < 1.0 || y < 1.0 || x > 64.0 || y > 64.0 {
            return Err(Diagnostic::error(
                at,
                format!("`PixelSamples` must be 1 to 64 in each direction, got {x} {y}"),
            ));
        }
        // RIB gives floats; the sampler takes whole samples per direction.
        self.pixel_samples = [x.round() as u32, y.round() as u32];
        Ok(())
    }

    pub fn pixel_filter(
        &mut self,
        at: &Location,
        name: &str,
        x: f64,
        y: f64,
        out: &mut Output,
    ) -> RiResult {
        if x <= 0.0 || y <= 0.0 {
            return Err(Diagnostic::error(
                at,
                format!("`PixelFilter` widths must be positive, got {x} {y}"),
            ));
        }
        let kind = match name {
            "box" => FilterKind::Box,
            "gaussian" => FilterKind::Gaussian,
            "triangle" => FilterKind::Triangle,
            "catmull-rom" => FilterKind::CatmullRom,
            "sinc" => FilterKind::Sinc,
            other => {
                out.warn_once(
                    format!("filter {other}"),
                    at,
                    format!(
                        "unknown pixel filter {other:?}: using gaussian (known: box, gaussian, triangle, catmull-rom, sinc)"
                    ),
                );
                FilterKind::Gaussian
            }
        };
        self.filter = PixelFilter {
            kind,
            width: [x as f32, y as f32],
        };
        Ok(())
    }

    pub fn exposure(&mut self, at: &Location, gain: f64, gamma: f64) -> RiResult {
        if gamma <= 0.0 {
            return Err(Diagnostic::error(
                at,
                format!("`Exposure` gamma must be positive, got {gamma}"),
            ));
        }
        self.exposure = [gain, gamma];
        Ok(())
    }

    #[allow(clippy::too_many_arguments)] // Quantize's own arity
    pub fn quantize(
        &mut self,
        at: &Location,
        kind: &str,
        one: i32,
        min: i32,
        max: i32,
        dither: f64,
        out: &mut Output,
    ) -> RiResult {
        if min > max {
            return Err(Diagnostic::error(
                at,
                format!("`Quantize` min {min} is above max {max}"),
            ));
        }
        if one < 0 || !dither.is_finite() || dither < 0.0 {
            return Err(Diagnostic::error(
                at,
                format!(
                    "`Quantize` needs one >= 0 and a dither amplitude >= 0, got {one} and {dither}"
                ),
            ));
        }
        match kind.to_ascii_lowercase().as_str() {
            "rgba" => {}
            "z" => out.warnings.push(Diagnostic::warning(
                at,
                "`Quantize \"z\"` ignored: depth output is not supported yet",
            )),
            _ => out.warnings.push(Diagnostic::warning(
                at,
                format!("`Quantize {kind:?}` ignored: the types are \"rgba\" and \"z\""),
            )),
        }
        self.quantize.push(QuantizeSpec {
            kind: kind.to_string(),
            one,
            min,
            max,
            dither,
        });
        Ok(())
    }

    pub fn option(&mut self, name: &str, params: &ParamList, out: &mut Output) -> RiResult {
        if name == "searchpath" {
            self.searchpath_option(params, out)?;
        }
        if name == "limits" {
            if let Some(p) = params.params.iter().find(|p| p.name == "texturememory") {
                match p.floats().as_deref() {
                    Some(&[kib]) if kib.is_finite() && kib >= 1.0 && kib <= (1u64 << 40) as f64 => {
                        self.texture_memory = Some(kib as u64 * 1024)
                    }
                    _ => {
                        return Err(Diagnostic::error(
                            &p.loc,
                            "\"texturememory\" takes one number of KiB, 1 or more".to_string(),
                        ))
                    }
                }
            }
        }
        self.user.push((name.to_string(), params.clone()));
        Ok(())
    }

    /// `Option "searchpath" "shader" "a:b:&:@" "texture" "maps:&" "archive"
    /// "rib:&"`; other searchpaths (display, ...) are kept in `user` only.
    fn searchpath_option(&mut self, params: &ParamList, out: &mut Output) -> RiResult {
        let base = self.base_dir.clone();
        for p in &params.params {
            if !["shader", "texture", "archive", "procedural", "display"].contains(&p.name.as_str())
            {
                continue;
            }
            let spec = match &p.values {
                Values::Strings(v) if v.len() == 1 => v[0].clone(),
                _ => {
                    return Err(Diagnostic::error(
                        &p.loc,
                        format!(
                            "searchpath {:?} takes one string (directories separated by ':')",
                            p.name
                        ),
                    ))
                }
            };
            if p.name == "shader" {
                let previous = std::mem::take(&mut self.shader_path);
                self.shader_path = searchpath::parse_shader_path(&spec, &previous, &base);
            } else {
                let list = match p.name.as_str() {
                    "texture" => &mut self.texture_path,
                    "archive" => &mut self.archive_path,
                    "display" => &mut self.display_path,
                    _ => &mut self.procedural_path,
                };
                let previous = std::mem::take(list);
                let (path, had_stdlib) = searchpath::parse_texture_path(&spec, &previous, &base);
                *list = path;
                if had_stdlib {
                    out.warnings.push(Diagnostic::warning(
                        &p.loc,
                        format!("`@` (the standard shader library) holds no {0}s; ignored in the {0} searchpath", p.name),
                    ));
                }
            }
        }
        Ok(())
    }
}
