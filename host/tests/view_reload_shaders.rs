//! `reyes view`'s hot reload of shaders and textures, headless: the
//! reload state machine and an offscreen renderer (no window), driven by
//! the real file watcher, as `view_reload.rs` does for the RIB.
//!
//! In link and in inline mode: a RIB whose surface is a `.sl` in a
//! temporary folder renders red; edit the shader to green and, after the
//! file event, the next frame is green; break it and the frame stays green
//! with rslc's error located at the `.sl`'s line and column; fix it to blue
//! and it recovers; delete it and the last good frame stays (strict mode:
//! a shader that was found is not silently replaced by defaultsurface);
//! write it back and it recovers. And a texture: rewrite the PNG a shader
//! reads with another colour and the next frame shows it.

mod common;

use common::{assert_close, centre, frame, png, temp_dir};
use reyes::scene_builder::{self, BuildOptions, Overrides, RibSource};
use reyes::shading::normalize_path;
use reyes::view::reload::{Reload, SceneState, Watcher};
use reyes::view::session::Session;
use reyes_pipeline::{Renderer, Shading};
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::Duration;

/// A square filling the middle of a 32x24 frame, shaded by `surface`.
fn rib(surface: &str) -> String {
    format!(
        "Format 32 24 1\n\
         PixelSamples 2 2\n\
         Projection \"perspective\" \"fov\" 40\n\
         Translate 0 0 5\n\
         WorldBegin\n\
         \x20 Surface {surface}\n\
         \x20 Patch \"bilinear\" \"P\" [-1 -1 0  1 -1 0  -1 1 0  1 1 0]\n\
         WorldEnd\n"
    )
}

/// A constant-colour surface shader; its `Ci` line is line 3.
fn flat(color: &str) -> String {
    format!("surface flat()\n{{\n  Ci = color({color});\n  Oi = 1;\n}}\n")
}

/// A watcher on the state's files; events come out of the receiver.
fn watch(state: &SceneState) -> (Watcher, mpsc::Receiver<Vec<PathBuf>>) {
    let (tx, events) = mpsc::channel();
    let mut watcher = Watcher::new(Duration::from_millis(20), move |e| {
        let _ = tx.send(e.paths);
    })
    .expect("watcher");
    watcher.set_paths(&state.watched()).expect("watch");
    (watcher, events)
}

/// Runs `change` on the file system and waits for the watcher to report
/// `path`; returns the batch of changed files.
fn changed(
    path: &Path,
    events: &mpsc::Receiver<Vec<PathBuf>>,
    change: impl FnOnce(),
) -> Vec<PathBuf> {
    while events.try_recv().is_ok() {}
    change();
    let want = normalize_path(path);
    let mut all = Vec::new();
    loop {
        let paths = events
            .recv_timeout(Duration::from_secs(10))
            .unwrap_or_else(|_| panic!("the watcher reports {} within 10 s", path.display()));
        let hit = paths.contains(&want);
        all.extend(paths);
        if hit {
            return all;
        }
    }
}

fn write(path: &Path, text: impl AsRef<[u8]>) -> impl FnOnce() {
    let path = path.to_path_buf();
    let text = text.as_ref().to_vec();
    move || std::fs::write(&path, text).expect("write")
}

fn open(rib_path: &Path, shading: Shading) -> Session {
    let state = SceneState::open(
        rib_path,
        Overrides {
            resolution: Some([32, 24]),
            ..Overrides::default()
        },
    );
    assert!(state.error().is_none(), "{:?}", state.error());
    let mut session = Session::new(Renderer::new().expect("a Vulkan adapter"), state);
    session.settings.shading = shading;
    session
}

fn edit_break_fix_and_delete_a_shader(shading: Shading) {
    let dir = temp_dir(&format!("view-shader-{shading:?}"));
    let rib_path = dir.join("scene.rib");
    let sl = dir.join("flat.sl");
    std::fs::write(&rib_path, rib("\"flat\"")).unwrap();
    std::fs::write(&sl, flat("1, 0, 0")).unwrap();

    let mut session = open(&rib_path, shading);
    // The build recorded the shader and the viewer watches it.
    let loaded = session.state.loaded().expect("built");
    assert!(
        loaded.job.dependencies.contains(&normalize_path(&sl)),
        "{:?}",
        loaded.job.dependencies
    );
    assert!(session.state.watched().contains(&normalize_path(&sl)));
    let (_watcher, events) = watch(&session.state);

    // The first frame: red.
    let red = frame(&mut session);
    assert_close(centre(&red), [1.0, 0.0, 0.0, 1.0]);

    // Edit the shader: the next frame is green.
    let files = changed(&sl, &events, write(&sl, flat("0, 1, 0")));
    assert_eq!(session.state.on_files_changed(&files), Reload::Rebuilt);
    let green = frame(&mut session);
    assert_close(centre(&green), [0.0, 1.0, 0.0, 1.0]);

    // Break it: the reload fails with rslc's error located in the .sl; the
    // frame stays the last good one.
    let broken = "surface flat()\n{\n  Ci = color(0, 0, 1)\n  Oi = 1;\n}\n";
    let files = changed(&sl, &events, write(&sl, broken));
    let Reload::Failed(error) = session.state.on_files_changed(&files) else {
        panic!("a shader that does not compile must fail the reload in the viewer");
    };
    let name = sl.display().to_string();
    let headline = error.first_line();
    assert!(
        headline.starts_with(&format!("{name}:")) && headline.contains(": error:"),
        "{headline}\n{}",
        error.text
    );
    let mut parts = headline[name.len() + 1..].split(':');
    let line: u32 = parts.next().unwrap().parse().expect("a line number");
    let col: u32 = parts.next().unwrap().parse().expect("a column number");
    assert!((3..=4).contains(&line) && col >= 1, "{}", error.text);
    // The RIB request that named it is located too.
    let rib_name = rib_path.display().to_string();
    assert!(
        error.text.contains(&format!("{rib_name}:6:")),
        "{}",
        error.text
    );
    assert_eq!(session.error(), Some(&error));
    let kept = frame(&mut session);
    assert_eq!(kept.rgba, green.rgba, "the last good frame stays");

    // Fix it: it recovers without a restart.
    let files = changed(&sl, &events, write(&sl, flat("0, 0, 1")));
    assert_eq!(session.state.on_files_changed(&files), Reload::Rebuilt);
    assert!(session.error().is_none());
    let blue = frame(&mut session);
    assert_close(centre(&blue), [0.0, 0.0, 1.0, 1.0]);

    // Delete it: a shader found before and gone is an error, not a silent
    // defaultsurface; the blue frame stays.
    let files = changed(&sl, &events, || std::fs::remove_file(&sl).unwrap());
    let Reload::Failed(error) = session.state.on_files_changed(&files) else {
        panic!("a shader file that has gone must fail the reload in the viewer");
    };
    assert!(error.text.contains("not found"), "{}", error.text);
    assert_eq!(frame(&mut session).rgba, blue.rgba);

    // Write it back: it recovers.
    let files = changed(&sl, &events, write(&sl, flat("1, 1, 0")));
    assert_eq!(session.state.on_files_changed(&files), Reload::Rebuilt);
    assert!(session.error().is_none());
    assert_close(centre(&frame(&mut session)), [1.0, 1.0, 0.0, 1.0]);

    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn edit_break_fix_and_delete_a_shader_in_link_mode() {
    edit_break_fix_and_delete_a_shader(Shading::Link);
}

#[test]
fn edit_break_fix_and_delete_a_shader_in_inline_mode() {
    edit_break_fix_and_delete_a_shader(Shading::Inline);
}

#[test]
fn a_broken_shader_at_start_recovers_when_fixed() {
    // The viewer opens on a shader that does not compile: nothing to show
    // and the error; the shader is watched all the same, and fixing it
    // brings the scene up.
    let dir = temp_dir("view-shader-start");
    let rib_path = dir.join("scene.rib");
    let sl = dir.join("flat.sl");
    std::fs::write(&rib_path, rib("\"flat\"")).unwrap();
    std::fs::write(&sl, "surface flat() { Ci = ; }\n").unwrap();
    let state = SceneState::open(
        &rib_path,
        Overrides {
            resolution: Some([32, 24]),
            ..Overrides::default()
        },
    );
    let error = state.error().expect("the shader does not compile");
    assert!(
        error
            .first_line()
            .starts_with(&format!("{}:1:", sl.display())),
        "{}",
        error.text
    );
    assert!(state.watched().contains(&normalize_path(&sl)));
    let (_watcher, events) = watch(&state);
    let mut session = Session::new(Renderer::new().expect("a Vulkan adapter"), state);
    assert!(session.frame(true).expect("no render error").is_none());
    let files = changed(&sl, &events, write(&sl, flat("0, 1, 0")));
    assert_eq!(session.state.on_files_changed(&files), Reload::Rebuilt);
    assert_close(centre(&frame(&mut session)), [0.0, 1.0, 0.0, 1.0]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn render_still_falls_back_where_the_viewer_is_strict() {
    // `reyes render`'s build: the same broken shader is a located warning
    // and defaultsurface.
    let dir = temp_dir("view-shader-render");
    let rib_path = dir.join("scene.rib");
    std::fs::write(dir.join("flat.sl"), "surface flat() { Ci = ; }\n").unwrap();
    let src = rib("\"flat\"");
    let job = scene_builder::build(
        &[RibSource::new(rib_path.display().to_string(), &src)],
        &BuildOptions::with_overrides(&Overrides::default()),
    )
    .map(|b| b.job)
    .expect("render builds with a fallback");
    assert!(
        job.warnings
            .iter()
            .any(|w| w.message.contains("does not compile")),
        "{:?}",
        job.warnings
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_shader_found_later_on_the_searchpath_is_watched_where_it_could_shadow() {
    // `plastic` comes from `@`: the RIB's folder was looked in first, so a
    // plastic.sl written there is watched and takes over on the reload.
    let dir = temp_dir("view-shader-shadow");
    let rib_path = dir.join("scene.rib");
    std::fs::write(&rib_path, rib("\"plastic\"")).unwrap();
    let mut session = open(&rib_path, Shading::Link);
    let shadow = dir.join("plastic.sl");
    let loaded = session.state.loaded().unwrap();
    assert!(loaded.job.candidates.contains(&normalize_path(&shadow)));
    assert!(!loaded.job.dependencies.contains(&normalize_path(&shadow)));
    let (_watcher, events) = watch(&session.state);
    let before = frame(&mut session);
    assert!(centre(&before)[3] > 0.5);
    let text = "surface plastic() { Ci = color(1, 0, 1); Oi = 1; }\n";
    let files = changed(&shadow, &events, write(&shadow, text));
    assert_eq!(session.state.on_files_changed(&files), Reload::Rebuilt);
    assert_close(centre(&frame(&mut session)), [1.0, 0.0, 1.0, 1.0]);
    let _ = std::fs::remove_dir_all(&dir);
}

fn rewrite_a_texture(shading: Shading) {
    let dir = temp_dir(&format!("view-texture-{shading:?}"));
    let rib_path = dir.join("scene.rib");
    let tex = dir.join("tex.png");
    std::fs::write(
        dir.join("showtex.sl"),
        "surface showtex(string texturename = \"\")\n\
         {\n  Ci = color texture(texturename, s, t);\n  Oi = 1;\n}\n",
    )
    .unwrap();
    std::fs::write(&tex, png([255, 0, 0])).unwrap();
    std::fs::write(&rib_path, rib("\"showtex\" \"texturename\" \"tex.png\"")).unwrap();
    let mut session = open(&rib_path, shading);
    let loaded = session.state.loaded().unwrap();
    assert_eq!(loaded.job.texture_files.len(), 1);
    assert_eq!(loaded.job.texture_files[0].path, normalize_path(&tex));
    assert!(loaded.job.dependencies.contains(&normalize_path(&tex)));
    let (_watcher, events) = watch(&session.state);
    assert_close(centre(&frame(&mut session)), [1.0, 0.0, 0.0, 1.0]);

    // Rewrite it blue: the next frame is blue.
    let files = changed(&tex, &events, write(&tex, png([0, 0, 255])));
    assert_eq!(session.state.on_files_changed(&files), Reload::Rebuilt);
    let blue = frame(&mut session);
    assert_close(centre(&blue), [0.0, 0.0, 1.0, 1.0]);

    // A half-written file: the reload fails, naming the file; blue stays.
    let files = changed(&tex, &events, write(&tex, &png([0, 255, 0])[..20]));
    let Reload::Failed(error) = session.state.on_files_changed(&files) else {
        panic!("an unreadable texture must fail the reload in the viewer");
    };
    assert!(
        error.first_line().starts_with(&tex.display().to_string()),
        "{}",
        error.text
    );
    assert_eq!(frame(&mut session).rgba, blue.rgba);

    // Written out in full: green.
    let files = changed(&tex, &events, write(&tex, png([0, 255, 0])));
    assert_eq!(session.state.on_files_changed(&files), Reload::Rebuilt);
    assert!(session.error().is_none());
    assert_close(centre(&frame(&mut session)), [0.0, 1.0, 0.0, 1.0]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn rewrite_a_texture_in_link_mode() {
    rewrite_a_texture(Shading::Link);
}

#[test]
fn rewrite_a_texture_in_inline_mode() {
    rewrite_a_texture(Shading::Inline);
}

#[test]
fn a_searchpath_folder_that_does_not_exist_yet_is_no_watch_error() {
    let dir = temp_dir("view-shader-nofolder");
    let rib_path = dir.join("scene.rib");
    std::fs::write(
        &rib_path,
        format!(
            "Option \"searchpath\" \"shader\" [\"nothere:&\"]\n{}",
            rib("\"plastic\"")
        ),
    )
    .unwrap();
    let state = SceneState::open(&rib_path, Overrides::default());
    assert!(state.error().is_none(), "{:?}", state.error());
    let candidate = normalize_path(&dir.join("nothere/plastic.sl"));
    let watched = state.watched();
    assert!(watched.contains(&candidate), "{watched:?}");
    let (mut watcher, _events) = watch(&state);
    assert_eq!(watcher.set_paths(&watched), Ok(()));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_included_file_is_watched_and_its_edit_recompiles() {
    let dir = temp_dir("view-shader-include");
    let rib_path = dir.join("scene.rib");
    let header = dir.join("tint.h");
    std::fs::write(&rib_path, rib("\"tinted\"")).unwrap();
    std::fs::write(&header, "#define TINT color(1, 0, 0)\n").unwrap();
    std::fs::write(
        dir.join("tinted.sl"),
        "#include \"tint.h\"\nsurface tinted()\n{\n  Ci = TINT;\n  Oi = 1;\n}\n",
    )
    .unwrap();
    let mut session = open(&rib_path, Shading::Link);
    let deps = &session.state.loaded().unwrap().job.dependencies;
    assert!(deps.contains(&normalize_path(&header)), "{deps:?}");
    let (_watcher, events) = watch(&session.state);
    assert_close(centre(&frame(&mut session)), [1.0, 0.0, 0.0, 1.0]);
    let files = changed(
        &header,
        &events,
        write(&header, "#define TINT color(0, 1, 1)\n"),
    );
    assert_eq!(session.state.on_files_changed(&files), Reload::Rebuilt);
    assert_close(centre(&frame(&mut session)), [0.0, 1.0, 1.0, 1.0]);
    let _ = std::fs::remove_dir_all(&dir);
}
