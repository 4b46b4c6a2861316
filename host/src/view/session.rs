//! One viewer session without a window: the reload state machine, the
//! renderer and the prepared scene. The window (`app.rs`) presents what
//! this renders; the headless tests drive it directly.
//!
//! The prepared scene is replaced only by one that uploaded: a scene the
//! GPU refuses (`RenderError::Scene`) is reported like a RIB error and the
//! last good frame stays.

use super::reload::{SceneState, ViewError};
use reyes_pipeline::{
    Exec, Frame, PreparedScene, RenderError, RenderSettings, RenderStats, Renderer,
};
use std::time::Instant;

/// What one frame did, for the title and the benchmark.
#[derive(Clone, Debug, Default)]
pub struct FrameInfo {
    pub stats: RenderStats,
    /// Wall time of `prepare` (0 when the scene did not change) and of the
    /// render.
    pub prepare_ms: f64,
    pub render_ms: f64,
    /// The generation of the state this frame shows.
    pub generation: u64,
}

pub struct Session {
    pub renderer: Renderer,
    pub state: SceneState,
    pub settings: RenderSettings,
    prepared: Option<(u64, PreparedScene, [u32; 2])>,
    /// The camera-placement or upload error of the current generation.
    prepare_error: Option<(u64, ViewError)>,
}

impl Session {
    pub fn new(renderer: Renderer, state: SceneState) -> Session {
        Session {
            renderer,
            state,
            settings: RenderSettings {
                read_back_image: false,
                ..RenderSettings::default()
            },
            prepared: None,
            prepare_error: None,
        }
    }

    /// The error to show: the build's, else the upload's.
    pub fn error(&self) -> Option<&ViewError> {
        self.state.error().or(self
            .prepare_error
            .as_ref()
            .filter(|(g, _)| *g == self.state.generation())
            .map(|(_, e)| e))
    }

    /// The resolution of the prepared scene (what `image_buffer` holds
    /// after a frame); `None` before the first good scene.
    pub fn resolution(&self) -> Option<[u32; 2]> {
        self.prepared.as_ref().map(|p| p.2)
    }

    /// Shaded → dice size → micropolygon size → patch kind → shaded.
    pub fn cycle_aov(&mut self) {
        use reyes_pipeline::Aov;
        self.settings.aov = match self.settings.aov {
            Aov::Shaded => Aov::DiceSize,
            Aov::DiceSize => Aov::MicropolygonSize,
            Aov::MicropolygonSize => Aov::PatchKind,
            Aov::PatchKind => Aov::Shaded,
        };
    }

    /// Link ↔ inline (builtin goes to link). The pipelines of each mode
    /// are built on first use and kept, so toggling back is immediate.
    pub fn toggle_shading(&mut self) {
        use reyes_pipeline::Shading;
        self.settings.shading = match self.settings.shading {
            Shading::Link => Shading::Inline,
            Shading::Inline | Shading::Builtin => Shading::Link,
        };
    }

    pub fn toggle_exec(&mut self) {
        // From `Auto`, to the executor it does not run for this scene (the
        // measured choice, else the adapter's default).
        let measured = match (&self.prepared, self.settings.exec) {
            (Some((_, scene, _)), Exec::Auto) => self.renderer.exec_choice(scene, &self.settings),
            _ => None,
        };
        let running = measured.map_or_else(
            || self.renderer.resolve_exec(self.settings.exec),
            |c| c.exec,
        );
        self.settings.exec = match running {
            Exec::Multipass => Exec::Megakernel,
            Exec::Megakernel | Exec::Auto => Exec::Multipass,
        };
    }

    /// Uploads the state's scene if it changed since the last upload.
    /// Returns the wall time spent.
    fn sync(&mut self) -> f64 {
        let generation = self.state.generation();
        let current = self.prepared.as_ref().map(|p| p.0);
        let failed = self.prepare_error.as_ref().map(|e| e.0);
        if current == Some(generation) || failed == Some(generation) {
            return 0.0;
        }
        let t = Instant::now();
        let result = match self.state.scene() {
            None => return 0.0,
            Some(Err(e)) => Err(e),
            Some(Ok(scene)) => {
                let res = scene.camera.resolution;
                self.renderer
                    .prepare(&scene)
                    .map(|p| (p, res))
                    .map_err(|e| e.to_string())
            }
        };
        match result {
            Ok((p, res)) => {
                self.prepared = Some((generation, p, res));
                self.prepare_error = None;
            }
            Err(e) => {
                let text = format!("{}: error: {e}\n", self.state.path().display());
                eprint!("{text}");
                self.prepare_error = Some((generation, ViewError { text }));
            }
        }
        t.elapsed().as_secs_f64() * 1e3
    }

    /// Renders a frame of the latest good scene into the renderer's image
    /// buffer (and reads it back when `read_back` is set). `Ok(None)` when
    /// no scene has built yet.
    pub fn frame(&mut self, read_back: bool) -> Result<Option<(FrameInfo, Frame)>, RenderError> {
        let prepare_ms = self.sync();
        let Some((generation, prepared, _)) = &self.prepared else {
            return Ok(None);
        };
        let settings = RenderSettings {
            read_back_image: read_back,
            ..self.settings.clone()
        };
        let t = Instant::now();
        let frame = self.renderer.render_prepared(prepared, &settings)?;
        let info = FrameInfo {
            stats: frame.stats.clone(),
            prepare_ms,
            render_ms: t.elapsed().as_secs_f64() * 1e3,
            generation: *generation,
        };
        Ok(Some((info, frame)))
    }
}
