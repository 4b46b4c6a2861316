//! The speed-versus-accuracy study behind `tradeoff` (issue 7): for each
//! scene a converged reference from the same renderer, then a sweep of the
//! knobs one at a time and in combinations, each point timed and compared
//! with the reference; a CSV and a plot per scene and `docs/tradeoff.md`.
//!
//! - [`metrics`]: RMSE, SSIM and crack pixels;
//! - [`study`]: the knobs, the sweep, timing, the Pareto front, CSV;
//! - [`plot`]: the PNG plots;
//! - [`report`]: the Markdown document.
//!
//! A scene is one entry of [`StudyConfig::scenes`]: the default scene,
//! the Bezier scenes uteapot and dragonhead and the subdivision scenes pawn
//! and cubes_semisharp (their meshes converted to patches once at load).

pub mod metrics;
pub mod plot;
pub mod report;
pub mod study;

use reyes::scene_builder::{build, BuildOptions, Overrides, RibSource};
use reyes_pipeline::{Renderer, Scene};
use std::path::{Path, PathBuf};
use study::{Point, SceneStudy, Timing};

/// A scene of the study.
#[derive(Clone, Debug, PartialEq)]
pub struct StudyScene {
    pub name: String,
    pub rib: PathBuf,
}

#[derive(Clone, Debug)]
pub struct StudyConfig {
    pub scenes: Vec<StudyScene>,
    /// Image width; the height follows the scene's own `Format` aspect.
    pub width: u32,
    pub timing: Timing,
    pub points: Vec<Point>,
    /// Where the CSVs and plots go.
    pub out_dir: PathBuf,
    /// The Markdown report to write, if any.
    pub doc: Option<PathBuf>,
    /// The command that regenerates the output, quoted in the report.
    pub command: String,
    /// Scenes left out and why (quoted in the report).
    pub skipped: Vec<String>,
}

/// The scenes of the study: `scenes/default.rib` under `root`, and
/// uteapot and dragonhead from `shared/scenes/bezier` when that exists
/// (else a `SKIP:` reason in the second list).
pub fn default_scenes(root: &Path, shared: &Path) -> (Vec<StudyScene>, Vec<String>) {
    let mut scenes = vec![StudyScene {
        name: "default".into(),
        rib: root.join("scenes/default.rib"),
    }];
    let mut skipped = Vec::new();
    let bezier = shared.join("scenes/bezier");
    for name in ["uteapot", "dragonhead"] {
        let rib = bezier.join(format!("{name}.rib"));
        if rib.is_file() {
            scenes.push(StudyScene {
                name: name.into(),
                rib,
            });
        } else {
            skipped.push(format!("{name}: {} not found", rib.display()));
        }
    }
    let subdiv = shared.join("scenes/subdiv");
    for name in ["pawn", "cubes_semisharp"] {
        let rib = subdiv.join(format!("{name}.rib"));
        if rib.is_file() {
            scenes.push(StudyScene {
                name: name.into(),
                rib,
            });
        } else {
            skipped.push(format!("{name}: {} not found", rib.display()));
        }
    }
    (scenes, skipped)
}

/// Builds `rib` at `width` pixels across, the height from its own aspect.
pub fn load_scene(rib: &Path, width: u32) -> Result<Scene, String> {
    let src = std::fs::read_to_string(rib).map_err(|e| format!("{}: {e}", rib.display()))?;
    let name = rib.display().to_string();
    let built = |o: &Overrides| {
        build(
            &[RibSource::new(&name, &src)],
            &BuildOptions::with_overrides(o),
        )
        .map(|b| b.job)
        .map_err(|e| e.render(Some(&src)))
    };
    let own = built(&Overrides::default())?.scene.camera.resolution;
    let height = ((width as f64 * own[1] as f64 / own[0].max(1) as f64).round() as u32).max(1);
    let scene = built(&Overrides {
        world: None,
        resolution: Some([width, height]),
        ..Overrides::default()
    })?
    .scene;
    Ok(scene)
}

/// Runs the study: per scene a CSV (`<name>.csv`) and a plot
/// (`<name>.png`) in `out_dir`, then the report. `progress` gets a line per
/// rendered point.
pub fn run(
    renderer: &mut Renderer,
    config: &StudyConfig,
    progress: &mut dyn FnMut(&str),
) -> Result<Vec<SceneStudy>, String> {
    std::fs::create_dir_all(&config.out_dir)
        .map_err(|e| format!("{}: {e}", config.out_dir.display()))?;
    let mut studies = Vec::new();
    for s in &config.scenes {
        let scene = load_scene(&s.rib, config.width)?;
        let study = study::run_scene(
            renderer,
            &s.name,
            &scene,
            &config.points,
            config.timing,
            progress,
        )?;
        let csv = config.out_dir.join(format!("{}.csv", s.name));
        std::fs::write(&csv, study::csv(&study)).map_err(|e| format!("{}: {e}", csv.display()))?;
        plot::plot_scene(&study, &config.out_dir.join(format!("{}.png", s.name)))?;
        progress(&format!("{}: wrote {} and the plot", s.name, csv.display()));
        studies.push(study);
    }
    if let Some(doc) = &config.doc {
        let text = report::markdown(config, &studies, &renderer.adapter());
        std::fs::write(doc, text).map_err(|e| format!("{}: {e}", doc.display()))?;
        progress(&format!("wrote {}", doc.display()));
    }
    Ok(studies)
}
