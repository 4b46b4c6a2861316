//! RSL shader instances for `Surface`, `Displacement` and `LightSource`:
//! the shader is found and compiled (`crate::shading`), its code added to
//! the scene's library once, its parameter block filled in camera space,
//! and the textures it names loaded. A shader that cannot be had is a
//! located warning and a fallback (the caller's), never a failed build —
//! except in the viewer's strict mode ([`Strict`]), where a shader being
//! edited that does not compile fails the build like a RIB error.
//!
//! Every file read (and every candidate looked for) is recorded, for
//! [`crate::scene_builder::RenderJob::dependencies`].

use crate::diag::{Diagnostic, Location, RiResult};
use crate::rib::ParamList;
use crate::scene_builder::output::Output;
use crate::scene_builder::{matrix_f32, TextureSource};
use crate::shading::params::{fill, Filled, Frames};
use crate::shading::{
    convert, load_shader, normalize_path, stdlib, LoadError, PathEntry, Resolved, ShaderEnv, Strict,
};
use glam::DMat4;
use reyes_pipeline::{string_hash, ShaderInstance, ShaderKind};
use rslc::{compiler_version, ShaderEntry};
use std::collections::{BTreeSet, HashMap};
use std::path::{Path, PathBuf};

/// The builder's RSL state for one build (present when shaders are on).
pub(super) struct Shading {
    pub env: ShaderEnv,
    /// Lookups of this build: (name, searchpath) → bundle or error, so that
    /// a hundred `Surface "plastic"` read the searchpath once.
    resolved: HashMap<(String, Vec<PathEntry>), Result<Resolved, LoadError>>,
    /// (source hash and compiler, shader name) → index into the library.
    codes: HashMap<(String, String), u32>,
    /// [`instance_key`] of an instance → its index (identical requests
    /// share).
    instances: HashMap<Vec<u32>, u32>,
    /// The `defaultsurface` instance, made on first use.
    default_surface: Option<Option<u32>>,
    /// Texture names → index into `Scene::textures`, `None` if not loaded.
    textures: HashMap<String, Option<u32>>,
    /// Textures only `textureinfo()` probes asked for and that were
    /// missing (not said): a later lookup of one loads it again and says.
    quiet_misses: BTreeSet<String>,
    /// The viewer's strict mode, if on.
    strict: Option<Strict>,
    /// Building a depth pass: textures it does not find (the shadow maps
    /// it is to make, say) go unmentioned, as its image holds no shading.
    pub depth_pass: bool,
    /// The files read, and those looked for and missing (normalized).
    dependencies: BTreeSet<PathBuf>,
    candidates: BTreeSet<PathBuf>,
    texture_files: Vec<TextureSource>,
}

impl Shading {
    pub fn new(env: ShaderEnv) -> Shading {
        Shading {
            env,
            resolved: HashMap::new(),
            codes: HashMap::new(),
            instances: HashMap::new(),
            default_surface: None,
            textures: HashMap::new(),
            quiet_misses: BTreeSet::new(),
            strict: None,
            depth_pass: false,
            dependencies: BTreeSet::new(),
            candidates: BTreeSet::new(),
            texture_files: Vec::new(),
        }
    }

    /// Records the files looking `name` up on `path` read or tried: the
    /// `name.sl` of every directory up to where it was found (all of them
    /// when it was not), then the source and includes rslc read, or the
    /// prebuilt bundle's manifest.
    fn record_shader_files(
        &mut self,
        name: &str,
        path: &[PathEntry],
        r: &Result<Resolved, LoadError>,
    ) {
        let origin: Option<&str> = match r {
            Ok(r) => Some(&r.origin),
            Err(LoadError::Compile { file, .. }) => Some(file),
            Err(_) => None,
        };
        for entry in path {
            match entry {
                PathEntry::Stdlib => {
                    if origin.is_some_and(|o| o.starts_with(stdlib::PREFIX)) {
                        break;
                    }
                }
                PathEntry::Dir(d) => {
                    self.record(&d.join(format!("{name}.sl")));
                    if origin.is_some_and(|o| Path::new(o).parent() == Some(d.as_path())) {
                        break;
                    }
                }
            }
        }
        let Ok(r) = r else { return };
        if r.origin.starts_with(stdlib::PREFIX) {
            return;
        }
        if r.origin.ends_with(".sl") {
            for s in &r.bundle.manifest.sources {
                if !s.path.starts_with('<') && !s.path.starts_with(stdlib::PREFIX) {
                    self.dependencies.insert(normalize_path(Path::new(&s.path)));
                }
            }
        } else {
            self.dependencies
                .insert(normalize_path(&Path::new(&r.origin).join("manifest.json")));
        }
    }

    /// `path` as a dependency if it is a file, else as a candidate (the
    /// lookups take the first candidate that is a file, so the ones before
    /// it are missing).
    pub(super) fn record(&mut self, path: &Path) {
        let p = normalize_path(path);
        if p.is_file() {
            self.candidates.remove(&p);
            self.dependencies.insert(p);
        } else if !self.dependencies.contains(&p) {
            self.candidates.insert(p);
        }
    }

    /// In strict mode, whether this lookup failure fails the build.
    fn strict_failure(
        &self,
        name: &str,
        path: &[PathEntry],
        r: &Result<Resolved, LoadError>,
    ) -> bool {
        let Some(strict) = &self.strict else {
            return false;
        };
        match r {
            Ok(_) => false,
            Err(LoadError::Compile { .. }) => true,
            // A bad name is the RIB's business (a warning, as in render);
            // an unusable file is one being edited.
            Err(LoadError::Unusable { .. }) => !name.contains(['/', '\\']),
            Err(LoadError::NotFound { .. }) => path.iter().any(|e| match e {
                PathEntry::Dir(d) => strict
                    .required
                    .contains(&normalize_path(&d.join(format!("{name}.sl")))),
                PathEntry::Stdlib => false,
            }),
        }
    }
}

/// What [`SceneBuilder::take_dependencies`] gives.
#[derive(Default)]
pub(in crate::scene_builder) struct Dependencies {
    pub read: Vec<PathBuf>,
    pub candidates: Vec<PathBuf>,
    pub textures: Vec<TextureSource>,
}

/// What the viewer does instead of a fallback in strict mode.
const STRICT_THEN: &str = "the viewer keeps the last good scene until it is fixed";

impl Shading {
    /// Turns the viewer's strict mode on.
    pub fn set_strict(&mut self, strict: Strict) {
        self.strict = Some(strict);
    }

    /// The files recorded so far: read, looked for and missing, and the
    /// textures loaded from files.
    pub fn take_dependencies(&mut self) -> Dependencies {
        Dependencies {
            read: std::mem::take(&mut self.dependencies).into_iter().collect(),
            candidates: std::mem::take(&mut self.candidates).into_iter().collect(),
            textures: std::mem::take(&mut self.texture_files),
        }
    }
}

/// A resolved shader's code: its index in the scene's library, or (an
/// imager, never linked into the scene) the code itself.
enum Code {
    Index(u32),
    Unlinked(Box<reyes_pipeline::ShaderCode>),
}

/// A new instance and what the caller may still need of it.
pub(super) struct Made {
    pub index: u32,
    pub entry: ShaderEntry,
    pub filled: Filled,
}

fn kind_word(kind: ShaderKind) -> &'static str {
    match kind {
        ShaderKind::Surface => "surface",
        ShaderKind::Displacement => "displacement",
        ShaderKind::Light => "light",
        ShaderKind::Volume => "volume",
        ShaderKind::Imager => "imager",
    }
}

/// Where a shader is looked up and its parameters placed: the frame's
/// searchpaths and spaces at the request.
pub(in crate::scene_builder) struct Lookup<'a> {
    pub shader_path: &'a [PathEntry],
    pub texture_path: &'a [PathBuf],
    /// The current transform: its space to camera space ("shader" space).
    pub current: DMat4,
    pub world_to_camera: DMat4,
    /// `CoordinateSystem` names → their space to camera.
    pub named: &'a HashMap<String, DMat4>,
}

/// The shader a request asks for.
pub(in crate::scene_builder) struct Wanted<'a> {
    /// The request's name, for messages (`Surface`, `LightSource`, ...).
    pub request: &'a str,
    pub name: &'a str,
    pub params: &'a ParamList,
    pub kind: ShaderKind,
    /// What happens instead when it cannot be had, for the warning.
    pub fallback: &'a str,
}

impl Shading {
    /// An instance of shader `name` for the request `request` at `at`.
    /// `Ok(None)`: shaders are off, or it could not be had (warned, with
    /// `fallback` saying what happens instead).
    pub fn instance(
        &mut self,
        at: &Location,
        lookup: &Lookup,
        wanted: &Wanted,
        out: &mut Output,
    ) -> RiResult<Option<Made>> {
        let Some((resolved, entry, code)) = self.resolve(at, lookup, wanted, out)? else {
            return Ok(None);
        };
        let Wanted {
            name, params, kind, ..
        } = *wanted;
        let shading = self;
        let code = match code {
            Code::Index(i) => i,
            Code::Unlinked(_) => unreachable!("resolve links every kind but imagers"),
        };
        let current = lookup.current;
        let frames = Frames {
            current,
            world_to_camera: lookup.world_to_camera,
            named: lookup.named,
        };
        let filled = fill(name, &entry, params, &frames, at)?;
        for (key, w) in filled.warnings.clone() {
            match key {
                Some(k) => out.warn_once(k, &w.loc, w.message),
                None => out.warnings.push(w),
            }
        }
        let categories = if kind == ShaderKind::Light {
            let text = match filled.strings.get("__category") {
                Some(v) => v.join(","),
                None => entry.light_categories.join(","),
            };
            text.split(',')
                .map(str::trim)
                .filter(|c| !c.is_empty())
                .map(string_hash)
                .collect()
        } else {
            Vec::new()
        };
        shading.shader_textures(at, lookup, name, (&entry, &filled, &resolved), out)?;
        let instance = ShaderInstance {
            code,
            params: filled.words.clone(),
            shader_to_camera: matrix_f32(&current),
            categories,
            primvar_params: Vec::new(),
        };
        let index = shading.add_instance(instance, out);
        Ok(Some(Made {
            index,
            entry,
            filled,
        }))
    }

    /// `Imager`: the program of the RSL imager shader `name`, run over the
    /// final pixels (`Ok(None)`: shaders are off, or it could not be had,
    /// warned); its textures are loaded into the scene's.
    pub fn imager(
        &mut self,
        at: &Location,
        lookup: &Lookup,
        wanted: &Wanted,
        out: &mut Output,
    ) -> RiResult<Option<reyes_pipeline::ImagerProgram>> {
        let Some((resolved, entry, code)) = self.resolve(at, lookup, wanted, out)? else {
            return Ok(None);
        };
        let Code::Unlinked(code) = code else {
            unreachable!("resolve links no imager");
        };
        let frames = Frames {
            current: lookup.current,
            world_to_camera: lookup.world_to_camera,
            named: lookup.named,
        };
        let filled = fill(wanted.name, &entry, wanted.params, &frames, at)?;
        for (key, w) in filled.warnings.clone() {
            match key {
                Some(k) => out.warn_once(k, &w.loc, w.message),
                None => out.warnings.push(w),
            }
        }
        // its textures go with the scene's (the pass packs them again)
        self.shader_textures(at, lookup, wanted.name, (&entry, &filled, &resolved), out)?;
        let writes = |g: &str| entry.globals_written.iter().any(|w| w == g);
        Ok(Some(reyes_pipeline::ImagerProgram {
            code: *code,
            params: filled.words,
            runtime: reyes_shaderlibs::runtime::library(),
            writes_alpha: writes("alpha"),
            writes_oi: writes("Oi"),
        }))
    }

    /// The bundle entry of the shader `wanted` asks for, checked (kind,
    /// compiler), its compiler warnings given, and its code: linked into
    /// the scene's library, or (an imager) not. `Ok(None)`: it could not
    /// be had (warned).
    fn resolve(
        &mut self,
        at: &Location,
        lookup: &Lookup,
        wanted: &Wanted,
        out: &mut Output,
    ) -> RiResult<Option<(Resolved, ShaderEntry, Code)>> {
        let Wanted {
            request,
            name,
            kind,
            fallback,
            ..
        } = *wanted;
        let shading = self;
        let key = (name.to_string(), lookup.shader_path.to_vec());
        let resolved = match shading.resolved.get(&key) {
            Some(r) => r.clone(),
            None => {
                let r = load_shader(name, &key.1, &shading.env.cache);
                shading.record_shader_files(name, &key.1, &r);
                shading.resolved.insert(key.clone(), r.clone());
                r
            }
        };
        if shading.strict_failure(name, &key.1, &resolved) {
            if let Err(e) = &resolved {
                return Err(Diagnostic::error(at, e.describe(name, STRICT_THEN)));
            }
        }
        let found = resolved.map_err(|e| e.describe(name, fallback)).and_then(|r| {
            let entry = r.bundle.shader(name).cloned().ok_or_else(|| {
                format!("shader {name:?} is not in {}; {fallback}", r.origin)
            })?;
            if entry.kind != kind_word(kind) {
                return Err(format!(
                    "{request}: shader {name:?} ({}) is a {} shader, not a {} shader; {fallback}",
                    r.origin,
                    entry.kind,
                    kind_word(kind)
                ));
            }
            if r.bundle.manifest.compiler != compiler_version() {
                return Err(format!(
                    "shader {name:?} ({}) was compiled by {:?}, but a scene's shaders share one runtime library and this renderer's is {:?}'s: recompile it; {fallback}",
                    r.origin,
                    r.bundle.manifest.compiler,
                    compiler_version()
                ));
            }
            Ok((r, entry))
        });
        let (resolved, entry) = match found {
            Ok(f) => f,
            Err(message) => {
                out.warn_once(format!("shader {request} {name}"), at, message);
                return Ok(None);
            }
        };
        // the compiler's warnings (fallbacks, compatibility rules), once
        // per compiled file
        let warnings = resolved.bundle.warnings.trim_end();
        if !warnings.is_empty() {
            out.warn_once(
                format!("shader warnings {}", resolved.origin),
                at,
                format!(
                    "shader {name:?} ({}) compiled with warnings:\n{warnings}",
                    resolved.origin
                ),
            );
        }
        let code = if kind == ShaderKind::Imager {
            convert::shader_code(&resolved.bundle, &entry).map(|c| Code::Unlinked(Box::new(c)))
        } else {
            shading
                .shader_code_index(&resolved, &entry, out)
                .map(Code::Index)
        };
        match code {
            Ok(c) => Ok(Some((resolved, entry, c))),
            Err(e) => {
                let message = format!("shader {name:?} ({}): {e}; {fallback}", resolved.origin);
                out.warn_once(format!("shader {request} {name}"), at, message);
                Ok(None)
            }
        }
    }

    /// The library index of a shader's code, added on first use.
    fn shader_code_index(
        &mut self,
        r: &Resolved,
        entry: &ShaderEntry,
        out: &mut Output,
    ) -> Result<u32, String> {
        let code = convert::shader_code(&r.bundle, entry)?;
        let key = (code.source_hash.clone(), code.name.clone());
        if let Some(&i) = self.codes.get(&key) {
            return Ok(i);
        }
        let library = &mut out.scene.shaders;
        if library.runtime.is_empty() {
            // Every accepted bundle comes from this compiler version, so
            // its runtime library is the one all of them were validated with.
            library.runtime = reyes_shaderlibs::runtime::library();
        }
        let i = library.shaders.len() as u32;
        library.shaders.push(code);
        self.codes.insert(key, i);
        Ok(i)
    }

    fn add_instance(&mut self, instance: ShaderInstance, out: &mut Output) -> u32 {
        let key = instance_key(&instance);
        if let Some(&i) = self.instances.get(&key) {
            return i;
        }
        let instances = &mut out.scene.shaders.instances;
        let i = instances.len() as u32;
        instances.push(instance);
        self.instances.insert(key, i);
        i
    }

    /// The standard library's `defaultsurface`, whatever the searchpath:
    /// what primitives without a `Surface` (or with one that failed) get.
    pub fn default_surface(
        &mut self,
        at: &Location,
        lookup: &Lookup,
        out: &mut Output,
    ) -> RiResult<Option<u32>> {
        if let Some(made) = self.default_surface {
            return Ok(made);
        }
        // Made in camera space: defaultsurface has no spatial parameters.
        let camera = Lookup {
            shader_path: &[PathEntry::Stdlib],
            current: DMat4::IDENTITY,
            world_to_camera: DMat4::IDENTITY,
            ..*lookup
        };
        let wanted = Wanted {
            request: "Surface",
            name: "defaultsurface",
            params: &ParamList::default(),
            kind: ShaderKind::Surface,
            fallback: "these primitives have no RSL surface shader",
        };
        let index = self.instance(at, &camera, &wanted, out)?.map(|m| m.index);
        self.default_surface = Some(index);
        Ok(index)
    }

    /// Loads the textures an instance names (the manifest's constant names
    /// and the values of its texture-name parameters) through the texture
    /// searchpath, each name once per scene. Missing ones warn here, at the
    /// request; the GPU lookup then returns black (or the fill value).
    fn shader_textures(
        &mut self,
        at: &Location,
        lookup: &Lookup,
        shader: &str,
        (entry, filled, _): (&ShaderEntry, &Filled, &Resolved),
        out: &mut Output,
    ) -> RiResult {
        // (name, whether a missing file is said): textures only
        // textureinfo() asks about are probes, whose missing file is news
        // for the shader, not a fault
        let mut names: Vec<(String, bool)> = entry
            .textures
            .iter()
            .map(|t| (t.name.clone(), t.kind != "textureinfo"))
            .collect();
        let strings = |p: &String| filled.strings.get(p).into_iter().flatten().cloned();
        for p in &entry.texture_parameters {
            names.extend(strings(p).map(|n| (n, true)));
        }
        for p in &entry.probed_parameters {
            names.extend(strings(p).map(|n| (n, false)));
        }
        // a name also looked up is said
        names.sort_by(|a, b| a.0.cmp(&b.0).then(b.1.cmp(&a.1)));
        names.dedup_by(|a, b| a.0 == b.0);
        for (name, said) in names {
            self.load_texture_named(at, lookup.texture_path, shader, &name, said, out)?;
        }
        // shadow() of a picture (not a depth map) is unshadowed: say so
        let constant = entry.textures.iter().filter(|t| t.kind == "shadow");
        let given = entry
            .shadow_parameters
            .iter()
            .flat_map(|p| filled.strings.get(p).into_iter().flatten());
        for name in constant.map(|t| &t.name).chain(given) {
            let loaded = self.textures.get(name).copied().flatten();
            let picture = loaded.and_then(|i| out.scene.textures.get(i as usize));
            if picture.is_some_and(|tex| tex.shadow.is_none()) {
                out.warn_once(
                    format!("not a shadow map {name}"),
                    at,
                    format!(
                        "shader {shader:?} calls shadow() on {name:?}, which is an image, not a shadow map (a zfile or a shadow TIFF); its lookups are unshadowed"
                    ),
                );
            }
        }
        Ok(())
    }

    fn load_texture_named(
        &mut self,
        at: &Location,
        dirs: &[PathBuf],
        shader: &str,
        name: &str,
        said: bool,
        out: &mut Output,
    ) -> RiResult {
        let shading = self;
        if said && shading.quiet_misses.remove(name) {
            shading.textures.remove(name);
        }
        if name.is_empty() || shading.textures.contains_key(name) {
            return Ok(());
        }
        let base = shading.env.base_dir.clone();
        let found = crate::texture_file::resolve_texture(name, dirs, &base);
        // The candidates in `resolve_texture`'s order, up to the one found.
        let candidates: Vec<PathBuf> = if Path::new(name).is_absolute() {
            vec![PathBuf::from(name)]
        } else {
            dirs.iter()
                .map(|d| d.join(name))
                .chain(std::iter::once(base.join(name)))
                .collect()
        };
        let mut required = false;
        for c in &candidates {
            required |= shading
                .strict
                .as_ref()
                .is_some_and(|s| s.required.contains(&normalize_path(c)));
            if found.as_ref() == Some(c) {
                break;
            }
            shading.record(c);
        }
        let loaded = match &found {
            None => Err(format!(
                "texture {name:?} (shader {shader:?}) not found on the texture searchpath {:?}; its lookups return black (or their \"fill\" value)",
                dirs.iter()
                    .map(|d| d.display().to_string())
                    .collect::<Vec<_>>()
                    .join(":")
            )),
            Some(path) => crate::texture_file::load_texture(path, name).map_err(|e| {
                format!(
                    "texture {name:?} (shader {shader:?}, {}) cannot be read: {e}; its lookups return black (or their \"fill\" value)",
                    path.display()
                )
            }),
        };
        let index = match loaded {
            Ok(mut texture) => {
                // a picture's NaN or infinite texels (a shadow map's
                // infinities are its empty background) read as 0, said once
                let bad = texture.texels.iter().filter(|v| !v.is_finite()).count();
                if bad > 0 && texture.shadow.is_none() {
                    out.warn(
                        at,
                        format!("texture {name:?} (shader {shader:?}) has {bad} NaN or infinite samples; they read as 0"),
                    );
                    for v in texture.texels.iter_mut().filter(|v| !v.is_finite()) {
                        *v = 0.0;
                    }
                }
                let i = out.scene.textures.len() as u32;
                out.scene.textures.push(texture);
                if let Some(path) = &found {
                    shading.dependencies.insert(normalize_path(path));
                    shading.texture_files.push(TextureSource {
                        path: normalize_path(path),
                        name: name.to_string(),
                        index: i,
                    });
                }
                Some(i)
            }
            Err(message) if required => {
                // Strict: a texture the last good scene had is being
                // replaced (or has gone); keep that scene.
                let message = match message.rsplit_once("; its lookups") {
                    Some((head, _)) => format!("{head}; {STRICT_THEN}"),
                    None => message,
                };
                return Err(Diagnostic::error(at, message));
            }
            Err(message) => {
                // Watched, not required: it did not load this time either.
                if let Some(path) = &found {
                    shading.candidates.insert(normalize_path(path));
                }
                if !shading.depth_pass && (said || found.is_some()) {
                    out.warn(at, message);
                } else if !said {
                    shading.quiet_misses.insert(name.to_string());
                }
                None
            }
        };
        shading.textures.insert(name.to_string(), index);
        Ok(())
    }
}

/// Every field of an instance as words, floats by their bits: equal keys
/// are identical instances.
fn instance_key(i: &ShaderInstance) -> Vec<u32> {
    let mut key = vec![i.code, i.params.len() as u32];
    key.extend(&i.params);
    key.extend(i.shader_to_camera.iter().flatten().map(|x| x.to_bits()));
    key.extend(&i.categories);
    key
}
