//! `reyes view --bench-reload N`: reload latency from the file event to
//! the new frame being presented, over N edits per row: of the RIB, of a
//! shader it uses and of a texture it reads, in link and in inline mode.
//!
//! The scene is copied into a temporary folder with the files its build
//! read from the scene's folder (shader sources, includes, textures), and
//! the viewer watches the copy. A shader the scene takes from the embedded
//! standard library (`@`) is written out next to the copy, where it shadows
//! `@` (the default searchpath is the RIB's folder, then `@`), so that
//! every scene has a shader to edit; a surface shader is preferred.
//!
//! - A RIB edit appends a comment line: every reload re-reads, re-parses,
//!   rebuilds, re-prepares and renders the whole scene (shaders from the
//!   compile cache, pipelines kept).
//! - A shader edit inserts `float reyes_bench_edit = <n>;` before the
//!   file's last `}` (the end of the shader's body): the source, so the
//!   compile, and the generated WGSL change every time, as a real edit's
//!   would, so the megakernel's pipelines are rebuilt (in link mode only
//!   because the shader code changed; inline rebuilds on any change).
//! - A texture edit rewrites the file (same bytes): the texture is read
//!   and uploaded again.
//!
//! The next edit waits until two frames after the reloaded one. Per edit
//! it records the time of the file write, of the first raw file-system
//! event (notify), of the debounced delivery, the rebuild, the frame (its
//! pipeline build apart), and the moment `present` returned (after the GPU
//! finished the blit).

use super::reload::FileEvent;
use crate::scene_builder::{self, BuildOptions, RibSource};
use crate::shading::{normalize_path, stdlib};
use reyes_pipeline::Shading;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

#[derive(Clone, Copy, Debug, Default)]
pub struct Sample {
    /// From the first raw file event to the frame presented (the issue's
    /// measure).
    pub event_to_present_ms: f64,
    /// From before the write to the frame presented.
    pub write_to_present_ms: f64,
    /// Debounce: from the first raw event to its delivery.
    pub debounce_ms: f64,
    /// From delivery to the reload handler starting (a frame in flight).
    pub wait_ms: f64,
    /// Read, parse and build (rslc included), or the texture reload.
    pub build_ms: f64,
    /// Prepare (upload) of the new scene.
    pub prepare_ms: f64,
    /// Pipeline build of the new frame (0 when the pipelines were cached).
    pub pipelines_ms: f64,
    /// The render of the new frame, its pipeline build apart.
    pub render_ms: f64,
    /// Blit and present.
    pub present_ms: f64,
}

/// What a row of the benchmark edits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EditKind {
    Rib,
    Shader,
    Texture,
}

impl EditKind {
    fn name(self) -> &'static str {
        match self {
            EditKind::Rib => "rib",
            EditKind::Shader => "shader",
            EditKind::Texture => "texture",
        }
    }
}

/// One row: a mode, a file and its samples.
#[derive(Clone, Debug)]
pub struct Row {
    pub shading: Shading,
    pub edit: EditKind,
    pub file: PathBuf,
    pub samples: Vec<Sample>,
}

#[derive(Default, Debug)]
struct Pending {
    written: Option<Instant>,
    event: Option<FileEvent>,
    handled: Option<Instant>,
    build_ms: f64,
    generation: Option<u64>,
}

pub struct ReloadBench {
    /// The copy of the scene the viewer opens.
    pub file: PathBuf,
    dir: PathBuf,
    rib_text: String,
    shader_text: String,
    total: u32,
    edits: u32,
    rows: Vec<Row>,
    current: usize,
    frames_since: u32,
    pending: Option<Pending>,
    /// How the copy was made (printed before the table).
    pub notes: Vec<String>,
    /// A reload of an edit failed (the edit should always build).
    failed: Option<String>,
}

/// The `.sl` of `candidates` (as a build records them) in `dir` that names
/// a standard library shader, surfaces first.
fn stdlib_candidate(candidates: &[PathBuf], dir: &Path) -> Option<(String, &'static str)> {
    let mut found: Vec<(bool, String, &'static str)> = candidates
        .iter()
        .filter(|c| c.parent() == Some(dir) && c.extension().is_some_and(|e| e == "sl"))
        .filter_map(|c| {
            let name = c.file_stem()?.to_str()?.to_string();
            let text = stdlib::source(&name)?;
            let surface = text.lines().any(|l| l.trim_start().starts_with("surface"));
            Some((!surface, name, text))
        })
        .collect();
    found.sort();
    found.into_iter().next().map(|(_, n, t)| (n, t))
}

/// `text` with `float reyes_bench_edit = n;` before its last `}`.
fn shader_edit(text: &str, n: u32) -> String {
    match text.rfind('}') {
        Some(i) => format!(
            "{}  float reyes_bench_edit = {n};\n{}",
            &text[..i],
            &text[i..]
        ),
        None => format!("{text}\n// reyes bench edit {n}\n"),
    }
}

impl ReloadBench {
    /// Copies `scene` and what its build read from its folder into a fresh
    /// temporary folder, and plans `edits` edits per row for each of
    /// `modes`.
    pub fn new(scene: &Path, edits: u32, modes: &[Shading]) -> Result<ReloadBench, String> {
        let rib_text = std::fs::read_to_string(scene)
            .map_err(|e| format!("cannot read {}: {e}", scene.display()))?;
        let dir = std::env::temp_dir().join(format!("reyes-bench-reload-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        let dir = dir.canonicalize().unwrap_or(dir);
        let file = dir.join(scene.file_name().unwrap_or("scene.rib".as_ref()));
        std::fs::write(&file, &rib_text).map_err(|e| format!("{}: {e}", file.display()))?;
        let mut notes = Vec::new();

        // What the original scene reads from its folder goes along.
        let src_dir = normalize_path(scene)
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default();
        let name = scene.display().to_string();
        let job = scene_builder::build(
            &[RibSource::new(name, rib_text.as_str())],
            &BuildOptions::default(),
        )
        .map(|b| b.job)
        .map_err(|e| format!("the scene does not build:\n{}", e.render(Some(&rib_text))))?;
        let mut shader: Option<PathBuf> = None;
        let mut texture: Option<PathBuf> = None;
        for dep in &job.dependencies {
            let Ok(rel) = dep.strip_prefix(&src_dir) else {
                notes.push(format!("left in place: {}", dep.display()));
                continue;
            };
            let to = dir.join(rel);
            if let Some(parent) = to.parent() {
                std::fs::create_dir_all(parent)
                    .map_err(|e| format!("{}: {e}", parent.display()))?;
            }
            std::fs::copy(dep, &to).map_err(|e| format!("{}: {e}", dep.display()))?;
            if shader.is_none() && to.extension().is_some_and(|e| e == "sl") {
                shader = Some(to.clone());
            }
            if texture.is_none() && job.texture_files.iter().any(|t| &t.path == dep) {
                texture = Some(to.clone());
            }
        }
        if shader.is_none() {
            if let Some((name, text)) = stdlib_candidate(&job.candidates, &src_dir) {
                let to = dir.join(format!("{name}.sl"));
                std::fs::write(&to, text).map_err(|e| format!("{}: {e}", to.display()))?;
                notes.push(format!(
                    "shader rows edit a copy of the standard library's {name}.sl next to the scene"
                ));
                shader = Some(to);
            }
        }
        let shader_text = match &shader {
            Some(s) => std::fs::read_to_string(s).map_err(|e| format!("{}: {e}", s.display()))?,
            None => String::new(),
        };
        let mut rows = Vec::new();
        for &shading in modes {
            let mut add = |edit, file: &PathBuf| {
                rows.push(Row {
                    shading,
                    edit,
                    file: file.clone(),
                    samples: Vec::new(),
                })
            };
            add(EditKind::Rib, &file);
            if let Some(s) = &shader {
                add(EditKind::Shader, s);
            }
            if let Some(t) = &texture {
                add(EditKind::Texture, t);
            }
        }
        if shader.is_none() {
            notes.push("the scene uses no RSL shader: no shader rows".into());
        }
        if texture.is_none() {
            notes.push("the scene reads no texture file: no texture rows".into());
        }
        Ok(ReloadBench {
            file,
            dir,
            rib_text,
            shader_text,
            total: edits.max(1),
            edits: 0,
            rows,
            current: 0,
            frames_since: 0,
            pending: None,
            notes,
            failed: None,
        })
    }

    pub fn done(&self) -> bool {
        self.current >= self.rows.len()
    }

    /// The shading mode the current row measures.
    pub fn shading(&self) -> Option<Shading> {
        self.rows.get(self.current).map(|r| r.shading)
    }

    pub fn rows(&self) -> &[Row] {
        &self.rows
    }

    /// Writes the next edit when the viewer is ready for one. Errors when a
    /// write went unnoticed for 10 s.
    pub fn tick(&mut self) -> Result<(), String> {
        if let Some(p) = &self.pending {
            if p.event.is_none()
                && p.written
                    .is_some_and(|w| w.elapsed() > Duration::from_secs(10))
            {
                return Err("no file event arrived 10 s after an edit".into());
            }
            return Ok(());
        }
        let Some(row) = self.rows.get(self.current) else {
            return Ok(());
        };
        if self.frames_since < 2 {
            return Ok(());
        }
        self.edits += 1;
        let n = self.edits;
        let bytes = match row.edit {
            EditKind::Rib => {
                self.rib_text.push_str(&format!("# reyes bench edit {n}\n"));
                self.rib_text.clone().into_bytes()
            }
            EditKind::Shader => shader_edit(&self.shader_text, n).into_bytes(),
            EditKind::Texture => {
                std::fs::read(&row.file).map_err(|e| format!("{}: {e}", row.file.display()))?
            }
        };
        let written = Instant::now();
        std::fs::write(&row.file, bytes).map_err(|e| format!("{}: {e}", row.file.display()))?;
        self.pending = Some(Pending {
            written: Some(written),
            ..Pending::default()
        });
        Ok(())
    }

    /// The watcher delivered `event`; the reload handler starts now.
    pub fn on_event(&mut self, event: &FileEvent) {
        if let Some(p) = &mut self.pending {
            if p.event.is_none() {
                p.event = Some(event.clone());
                p.handled = Some(Instant::now());
            }
        }
    }

    /// The reload of an edit failed with `text`.
    pub fn on_failed(&mut self, text: &str) {
        if self.pending.is_some() && self.failed.is_none() {
            self.failed = Some(format!("an edit did not build:\n{text}"));
        }
    }

    /// Why the benchmark cannot go on, if it cannot.
    pub fn failure(&self) -> Option<String> {
        self.failed.clone()
    }

    /// The reload built generation `generation` in `build_ms`.
    pub fn on_rebuilt(&mut self, generation: u64, build_ms: f64) {
        if let Some(p) = &mut self.pending {
            if p.event.is_some() && p.generation.is_none() {
                p.generation = Some(generation);
                p.build_ms = build_ms;
            }
        }
    }

    /// A frame of `generation` was presented at `at`. `render_ms` includes
    /// `pipelines_ms`.
    pub fn on_presented(
        &mut self,
        generation: u64,
        prepare_ms: f64,
        pipelines_ms: f64,
        render_ms: f64,
        present_ms: f64,
        at: Instant,
    ) {
        self.frames_since += 1;
        let Some(p) = &self.pending else { return };
        let (Some(target), Some(event), Some(written), Some(handled)) =
            (p.generation, &p.event, p.written, p.handled)
        else {
            return;
        };
        if generation < target {
            return;
        }
        let ms = |a: Instant, b: Instant| b.saturating_duration_since(a).as_secs_f64() * 1e3;
        let sample = Sample {
            event_to_present_ms: ms(event.first_event, at),
            write_to_present_ms: ms(written, at),
            debounce_ms: ms(event.first_event, event.delivered),
            wait_ms: ms(event.delivered, handled),
            build_ms: p.build_ms,
            prepare_ms,
            pipelines_ms,
            render_ms: (render_ms - pipelines_ms).max(0.0),
            present_ms,
        };
        self.pending = None;
        self.frames_since = 0;
        let total = self.total as usize;
        if let Some(row) = self.rows.get_mut(self.current) {
            row.samples.push(sample);
            if row.samples.len() >= total {
                self.current += 1;
            }
        }
    }

    /// The table: per row p50 and p95 of file event → presented, and the
    /// p50 of every part.
    pub fn report(
        &self,
        adapter: &str,
        resolution: [u32; 2],
        exec: &str,
        debounce_ms: u64,
    ) -> String {
        type Column = (&'static str, fn(&Sample) -> f64);
        let parts: [Column; 8] = [
            ("write>pres", |s| s.write_to_present_ms),
            ("debounce", |s| s.debounce_ms),
            ("wait", |s| s.wait_ms),
            ("build", |s| s.build_ms),
            ("prepare", |s| s.prepare_ms),
            ("pipelines", |s| s.pipelines_ms),
            ("render", |s| s.render_ms),
            ("present", |s| s.present_ms),
        ];
        let mut out = String::new();
        for n in &self.notes {
            out.push_str(&format!("note: {n}\n"));
        }
        out.push_str(&format!(
            "reload latency, ms, file event -> new frame presented (p50, p95; the parts are p50s), {} edits per row: {adapter}, {}x{}, {exec}, debounce {debounce_ms} ms\n",
            self.total, resolution[0], resolution[1]
        ));
        out.push_str(&format!(
            "{:<8} {:<7} {:<18} {:>9} {:>9}",
            "edit", "mode", "file", "p50", "p95"
        ));
        for (name, _) in parts {
            out.push_str(&format!(" {name:>10}"));
        }
        out.push('\n');
        for row in &self.rows {
            let file = row
                .file
                .file_name()
                .map(|f| f.to_string_lossy().into_owned())
                .unwrap_or_default();
            let mode = match row.shading {
                Shading::Link => "link",
                Shading::Inline => "inline",
                Shading::Builtin => "builtin",
            };
            let total: Vec<f64> = row.samples.iter().map(|s| s.event_to_present_ms).collect();
            out.push_str(&format!(
                "{:<8} {mode:<7} {file:<18} {:>9.1} {:>9.1}",
                row.edit.name(),
                percentile(&total, 50.0),
                percentile(&total, 95.0)
            ));
            for (_, f) in parts {
                let v: Vec<f64> = row.samples.iter().map(f).collect();
                out.push_str(&format!(" {:>10.1}", percentile(&v, 50.0)));
            }
            out.push('\n');
        }
        out
    }
}

impl Drop for ReloadBench {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

/// Nearest-rank percentile (`NaN` for no values).
pub fn percentile(values: &[f64], p: f64) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let rank = ((p / 100.0) * v.len() as f64).ceil() as usize;
    v[rank.clamp(1, v.len()) - 1]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_rank_percentiles() {
        let v: Vec<f64> = (1..=20).map(f64::from).collect();
        assert_eq!(percentile(&v, 50.0), 10.0);
        assert_eq!(percentile(&v, 95.0), 19.0);
        assert_eq!(percentile(&[3.0], 95.0), 3.0);
        assert!(percentile(&[], 50.0).is_nan());
    }

    #[test]
    fn shader_edits_go_inside_the_body() {
        let text = "surface s()\n{\n  Ci = Cs;\n}\n";
        assert_eq!(
            shader_edit(text, 7),
            "surface s()\n{\n  Ci = Cs;\n  float reyes_bench_edit = 7;\n}\n"
        );
    }
}
