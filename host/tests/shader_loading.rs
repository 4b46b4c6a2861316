//! Data-driven shader loading tests: every `tests/shading/cases/*.rib` is
//! built with RSL shaders on and its warnings plus a dump of the scene's
//! shading data (shaders, instances with decoded parameter blocks,
//! attributes, lights, spaces, textures) compared with `*.expect`.
//! `UPDATE_EXPECT=1 cargo test -p reyes --test shader_loading` rewrites
//! them. The cases' shaders are in `tests/shading/{shaders,alt}`.

use reyes::scene_builder::{render_all, BuildOptions, Overrides, RenderJob, RibSource};
use reyes::shading::{ShaderCache, ShaderEnv};
use reyes_pipeline::{ParamType, Scene};
use std::fmt::Write;
use std::fs;
use std::path::{Path, PathBuf};
use std::sync::Arc;

fn shading_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/shading")
}

/// Builds `cases/<name>` with its directory as the base and a fresh
/// in-process cache (no disk level).
fn build_case(src: &str, name: &str) -> Result<RenderJob, String> {
    let env = ShaderEnv {
        enabled: true,
        base_dir: shading_dir().join("cases"),
        cache: Arc::new(ShaderCache::new(None)),
    };
    reyes::scene_builder::build(
        &[RibSource::new(name, src)],
        &BuildOptions {
            shaders: Some(env.clone()),
            ..BuildOptions::with_overrides(&Overrides::default())
        },
    )
    .map(|b| b.job)
    .map_err(|e| e.render(Some(src)))
}

fn nums(v: &[f32]) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x}")).collect();
    parts.join(" ")
}

fn matrix(m: &[[f32; 4]; 4]) -> String {
    let cols: Vec<String> = m.iter().map(|c| format!("[{}]", nums(c))).collect();
    cols.join(" ")
}

/// The scene's shading data as text, parameter blocks decoded by type.
fn dump(scene: &Scene) -> String {
    let mut out = String::new();
    let lib = &scene.shaders;
    for (i, s) in lib.shaders.iter().enumerate() {
        let _ = writeln!(
            out,
            "shader {i}: {} {:?} {} words{}",
            s.name,
            s.kind,
            s.param_words,
            if s.needs_derivatives {
                ", derivatives"
            } else {
                ""
            }
        );
    }
    for (i, inst) in lib.instances.iter().enumerate() {
        let code = &lib.shaders[inst.code as usize];
        let _ = writeln!(out, "instance {i}: {}", code.name);
        let _ = writeln!(out, "  shader_to_camera {}", matrix(&inst.shader_to_camera));
        if !inst.categories.is_empty() {
            let c: Vec<String> = inst
                .categories
                .iter()
                .map(|h| format!("#{h:08x}"))
                .collect();
            let _ = writeln!(out, "  categories {}", c.join(" "));
        }
        for p in &code.params {
            let n = (p.ty.words() * p.array_length.unwrap_or(1)) as usize;
            let words = &inst.params[p.offset as usize..p.offset as usize + n];
            let value = match p.ty {
                ParamType::String => {
                    let h: Vec<String> = words.iter().map(|w| format!("#{w:08x}")).collect();
                    h.join(" ")
                }
                _ => nums(&words.iter().map(|w| f32::from_bits(*w)).collect::<Vec<_>>()),
            };
            let _ = writeln!(out, "  {} = {value}", p.name);
        }
    }
    for (i, a) in scene.attributes.iter().enumerate() {
        let _ = writeln!(
            out,
            "attributes {i}: {:?} surface {:?} displacement {:?} bound {} lights {:?}",
            a.surface, a.surface_shader, a.displacement, a.displacement_bound, a.lights
        );
        let _ = writeln!(out, "  object_to_camera {}", matrix(&a.object_to_camera));
    }
    for (i, (l, s)) in scene.lights.iter().zip(&scene.light_shaders).enumerate() {
        let _ = writeln!(out, "light {i}: {l:?} shader {s:?}");
    }
    let _ = writeln!(
        out,
        "world_to_camera {}",
        matrix(&scene.spaces.world_to_camera)
    );
    for (h, m) in &scene.spaces.named {
        let _ = writeln!(out, "space #{h:08x} {}", matrix(m));
    }
    for t in &scene.textures {
        let _ = writeln!(out, "texture {} {}x{}", t.name, t.width, t.height);
    }
    out
}

/// What a case produces: its warnings and dump, or its error.
fn produce(src: &str, name: &str) -> String {
    let text = match build_case(src, name) {
        Ok(job) => format!(
            "{}{}",
            render_all(&job.warnings, Some(src)),
            dump(&job.scene)
        ),
        Err(e) => format!("error:\n{e}"),
    };
    // Paths in messages are absolute: make them portable.
    text.replace(&shading_dir().display().to_string(), "<shading>")
}

#[test]
fn cases() {
    let update = std::env::var("UPDATE_EXPECT").is_ok_and(|v| v == "1");
    let dir = shading_dir().join("cases");
    let mut ribs: Vec<PathBuf> = fs::read_dir(&dir)
        .expect("cases dir")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "rib"))
        .collect();
    ribs.sort();
    assert!(ribs.len() >= 8, "{} cases", ribs.len());
    let mut failures = Vec::new();
    for rib in &ribs {
        let src = fs::read_to_string(rib).expect("read");
        let name = format!("cases/{}", rib.file_name().expect("name").to_string_lossy());
        let actual = produce(&src, &name);
        let expect = rib.with_extension("expect");
        if update {
            fs::write(&expect, &actual).expect("write");
            continue;
        }
        match fs::read_to_string(&expect) {
            Ok(e) if e == actual => {}
            Ok(e) => failures.push(format!(
                "{name}: differs\n--- expected\n{e}\n--- actual\n{actual}"
            )),
            Err(_) => failures.push(format!(
                "{name}: no {} (UPDATE_EXPECT=1)\n{actual}",
                expect.display()
            )),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
