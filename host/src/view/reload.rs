//! Hot reload: the file watcher and the reload state machine.
//!
//! [`Watcher`] watches a list of files (today the RIB; later the files that
//! `ReadArchive` and searchpaths reach, the `.sl` sources and textures) by
//! watching their folders, so that an editor's save-by-rename is seen, and
//! reports debounced changes with the time of the first raw event.
//!
//! [`SceneState`] is the state machine, with no window and no GPU: it holds
//! the last scene that built, the camera controller and the current error.
//! A change re-reads and rebuilds; a failure keeps the last good scene and
//! records the located error; the next good build clears it. A camera the
//! user has moved stays; an unmoved one follows the new RIB camera.

use super::camera::{scene_extent, CameraController};
use crate::scene_builder::{self, Overrides, RenderJob, WorldScene};
use notify_debouncer_full::notify::{EventKind, RecommendedWatcher, RecursiveMode};
use notify_debouncer_full::{new_debouncer, DebounceEventResult, Debouncer, RecommendedCache};
use reyes_pipeline::Scene;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// What changed, by file kind: what a change needs redone.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum ChangeKind {
    /// A RIB file (the scene or, later, an archive it reads): re-parse and
    /// rebuild.
    Rib,
    /// An RSL source. Extension point for the shading issue: recompile with
    /// rslc in process and swap the shader bundle. Until then nothing to do.
    Shader,
    /// A texture. Extension point for the shading issue: reload that
    /// texture. Until then nothing to do.
    Texture,
}

impl ChangeKind {
    pub fn of(path: &Path) -> ChangeKind {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("sl" | "h") => ChangeKind::Shader,
            Some("tex" | "tx" | "tif" | "tiff" | "png" | "exr") => ChangeKind::Texture,
            _ => ChangeKind::Rib,
        }
    }
}

/// A debounced batch of changes to watched files.
#[derive(Clone, Debug)]
pub struct FileEvent {
    pub paths: Vec<PathBuf>,
    /// When the first raw file-system event of the batch happened.
    pub first_event: Instant,
    /// When the debouncer delivered the batch.
    pub delivered: Instant,
}

/// Watches files by their folders and calls `sink` with debounced changes.
pub struct Watcher {
    debouncer: Debouncer<RecommendedWatcher, RecommendedCache>,
    watched: std::sync::Arc<std::sync::Mutex<BTreeSet<PathBuf>>>,
    folders: BTreeSet<PathBuf>,
}

/// A file's absolute path with its folder canonicalized (the file itself
/// may be missing for a moment while an editor replaces it).
fn normalize(path: &Path) -> PathBuf {
    let abs = if path.is_absolute() {
        path.to_path_buf()
    } else {
        std::env::current_dir().unwrap_or_default().join(path)
    };
    match (abs.parent(), abs.file_name()) {
        (Some(dir), Some(name)) => dir
            .canonicalize()
            .unwrap_or_else(|_| dir.to_path_buf())
            .join(name),
        _ => abs,
    }
}

impl Watcher {
    pub fn new(
        debounce: Duration,
        sink: impl Fn(FileEvent) + Send + 'static,
    ) -> Result<Watcher, String> {
        let watched = std::sync::Arc::new(std::sync::Mutex::new(BTreeSet::<PathBuf>::new()));
        let filter = watched.clone();
        let handler = move |result: DebounceEventResult| {
            let Ok(events) = result else { return };
            let delivered = Instant::now();
            let watched = filter.lock().map(|w| w.clone()).unwrap_or_default();
            let mut paths = BTreeSet::new();
            let mut first: Option<Instant> = None;
            for e in &events {
                if matches!(e.event.kind, EventKind::Access(_)) {
                    continue;
                }
                let hits: Vec<PathBuf> = e
                    .event
                    .paths
                    .iter()
                    .map(|p| normalize(p))
                    .filter(|p| watched.contains(p))
                    .collect();
                if !hits.is_empty() {
                    first = Some(first.map_or(e.time, |f| f.min(e.time)));
                    paths.extend(hits);
                }
            }
            if let Some(first_event) = first {
                sink(FileEvent {
                    paths: paths.into_iter().collect(),
                    first_event,
                    delivered,
                });
            }
        };
        let debouncer = new_debouncer(debounce, None, handler).map_err(|e| e.to_string())?;
        Ok(Watcher {
            debouncer,
            watched,
            folders: BTreeSet::new(),
        })
    }

    /// Watches exactly `paths` from now on (folders are added as needed and
    /// no longer needed ones dropped).
    pub fn set_paths(&mut self, paths: &[PathBuf]) -> Result<(), String> {
        let files: BTreeSet<PathBuf> = paths.iter().map(|p| normalize(p)).collect();
        let folders: BTreeSet<PathBuf> = files
            .iter()
            .filter_map(|p| p.parent().map(Path::to_path_buf))
            .collect();
        for gone in self.folders.difference(&folders) {
            let _ = self.debouncer.unwatch(gone);
        }
        for new in folders.difference(&self.folders) {
            self.debouncer
                .watch(new, RecursiveMode::NonRecursive)
                .map_err(|e| format!("cannot watch {}: {e}", new.display()))?;
        }
        self.folders = folders;
        if let Ok(mut w) = self.watched.lock() {
            *w = files;
        }
        Ok(())
    }
}

/// A reload that failed: the located diagnostics, as printed.
#[derive(Clone, Debug, PartialEq)]
pub struct ViewError {
    pub text: String,
}

impl ViewError {
    /// The first line (`file:line:col: error: ...`), for the title.
    pub fn first_line(&self) -> &str {
        self.text
            .lines()
            .find(|l| l.contains("error"))
            .or_else(|| self.text.lines().next())
            .unwrap_or("")
    }
}

/// What a change did.
#[derive(Clone, Debug, PartialEq)]
pub enum Reload {
    /// The scene was rebuilt; the next frame shows it.
    Rebuilt,
    /// The build failed; the last good scene stays.
    Failed(ViewError),
    /// Nothing to redo for these files (yet: shaders and textures).
    Ignored,
}

/// The last scene that built.
#[derive(Clone, Debug)]
pub struct Loaded {
    pub job: RenderJob,
    pub world: WorldScene,
}

/// The reload state machine (see the module comment).
pub struct SceneState {
    path: PathBuf,
    overrides: Overrides,
    loaded: Option<Loaded>,
    pub camera: CameraController,
    error: Option<ViewError>,
    /// Bumped on every change that needs a new `prepare`.
    generation: u64,
}

/// Reads and builds `path`; `Err` is the located text.
pub fn load(path: &Path, overrides: &Overrides) -> Result<(Loaded, String), ViewError> {
    let name = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| ViewError {
        text: format!("{name}: error: cannot read the file: {e}\n"),
    })?;
    let src = String::from_utf8(bytes).map_err(|e| {
        let good = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        let good = std::str::from_utf8(good).unwrap_or_default();
        let line = good.matches('\n').count() + 1;
        let col = good.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        ViewError {
            text: format!(
                "{name}:{line}:{col}: error: the file is not UTF-8 text (binary RIB is not supported)\n"
            ),
        }
    })?;
    match scene_builder::build_with_world(&src, &name, overrides) {
        Ok((mut job, mut world)) => {
            let warnings = scene_builder::render_all(&job.warnings, Some(&src));
            world
                .bake_subdivision(&mut job.scene)
                .map_err(|e| ViewError {
                    text: format!("{name}: error: {e}\n"),
                })?;
            Ok((Loaded { job, world }, warnings))
        }
        Err(e) => Err(ViewError {
            text: e.render(Some(&src)),
        }),
    }
}

impl SceneState {
    /// Loads `path`. A scene that does not build still gives a state (with
    /// the error, and nothing to show) so that fixing the file recovers.
    pub fn open(path: &Path, overrides: Overrides) -> SceneState {
        let mut state = SceneState {
            path: path.to_path_buf(),
            overrides,
            loaded: None,
            camera: CameraController::new(glam::DMat4::IDENTITY, 5.0, 10.0),
            error: None,
            generation: 0,
        };
        state.reload();
        state
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The files whose changes matter: the RIB now; archives, shaders and
    /// textures join this list with their issues.
    pub fn watched(&self) -> Vec<PathBuf> {
        vec![self.path.clone()]
    }

    pub fn loaded(&self) -> Option<&Loaded> {
        self.loaded.as_ref()
    }

    pub fn error(&self) -> Option<&ViewError> {
        self.error.as_ref()
    }

    /// Changes on every rebuild, camera move, resize or sample change.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// Marks the scene for a new `prepare` (after the camera moved).
    pub fn touch(&mut self) {
        self.generation += 1;
    }

    pub fn overrides(&self) -> &Overrides {
        &self.overrides
    }

    pub fn set_resolution(&mut self, resolution: [u32; 2]) {
        let r = Some([resolution[0].max(1), resolution[1].max(1)]);
        if self.overrides.resolution != r {
            self.overrides.resolution = r;
            self.touch();
        }
    }

    pub fn set_pixel_samples(&mut self, samples: Option<[u32; 2]>) {
        if self.overrides.pixel_samples != samples {
            self.overrides.pixel_samples = samples;
            self.touch();
        }
    }

    /// The samples per pixel the next frame uses.
    pub fn pixel_samples(&self) -> Option<[u32; 2]> {
        let loaded = self.loaded.as_ref()?;
        loaded
            .world
            .camera(&self.overrides)
            .map(|c| c.pixel_samples)
    }

    /// Handles a batch of changed files.
    pub fn on_files_changed(&mut self, paths: &[PathBuf]) -> Reload {
        let kinds: BTreeSet<ChangeKind> = paths.iter().map(|p| ChangeKind::of(p)).collect();
        if kinds.contains(&ChangeKind::Rib) {
            return self.reload();
        }
        // ChangeKind::Shader / ChangeKind::Texture: the shading issue
        // recompiles the shader (rslc, in process) or reloads the texture
        // here and bumps the generation; its errors go to `self.error` as
        // RIB errors do.
        Reload::Ignored
    }

    /// Re-reads and rebuilds the RIB.
    pub fn reload(&mut self) -> Reload {
        match load(&self.path, &self.overrides) {
            Ok((loaded, warnings)) => {
                if !warnings.is_empty() {
                    eprint!("{warnings}");
                }
                let (distance, size) = scene_extent(&loaded.job.scene);
                let w = loaded.world.world_to_camera;
                if self.loaded.is_none() {
                    self.camera = CameraController::new(w, distance, size);
                } else {
                    self.camera.rebase(w, distance, size);
                }
                self.loaded = Some(loaded);
                self.error = None;
                self.touch();
                Reload::Rebuilt
            }
            Err(e) => {
                self.error = Some(e.clone());
                Reload::Failed(e)
            }
        }
    }

    /// The scene to render: the last good build at the current resolution
    /// and samples, seen from the controller's camera.
    pub fn scene(&self) -> Option<Result<Scene, String>> {
        let loaded = self.loaded.as_ref()?;
        let mut scene = loaded.job.scene.clone();
        if let Some(camera) = loaded.world.camera(&self.overrides) {
            scene.camera = camera;
        }
        let w = self.camera.world_to_camera();
        if w != loaded.world.world_to_camera {
            if let Err(e) = loaded.world.place(w, &mut scene) {
                return Some(Err(e));
            }
        }
        Some(Ok(scene))
    }
}
