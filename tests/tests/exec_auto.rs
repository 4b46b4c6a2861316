//! `Exec::Auto` measured (`gpu::exec_choice`): the first frame of a scene
//! renders with both executors and keeps the faster; later frames of the
//! same scene use the recorded choice; another scene (here: 4x the
//! samples) is measured again.
//! The image is the one either executor renders (they are bit-identical).

use reyes_pipeline::gpu::exec_choice::ExecChoices;
use reyes_pipeline::{Exec, RenderSettings};
use reyes_tests::{default_scene_path, load_scene, overrides, renderer};

#[test]
fn auto_measures_a_scene_once_and_keeps_the_faster() {
    let path = default_scene_path();
    let scene = load_scene(&path, &overrides(Some([48, 32]), Some(1)));
    let other = load_scene(&path, &overrides(Some([96, 64]), Some(1)));
    let mut r = renderer();
    let dir = std::env::temp_dir().join(format!("reyes-exec-auto-{}", std::process::id()));
    let file = dir.join("exec-choices.txt");
    let _ = std::fs::remove_dir_all(&dir);
    r.set_exec_choices(Some(ExecChoices::with_file(&file)));
    let auto = RenderSettings {
        exec: Exec::Auto,
        ..Default::default()
    };
    let prepared = r.prepare(&scene).unwrap();
    let first = r.render_prepared(&prepared, &auto).unwrap();
    let choice = r
        .exec_choice(&prepared, &auto)
        .expect("the first Auto frame measured both executors");
    println!("{}", first.stats.exec_choice);
    assert!(first.stats.exec_choice.starts_with("measured: "));
    assert!(choice.megakernel_ms > 0.0 && choice.multipass_ms > 0.0);
    let faster = if choice.multipass_ms < choice.megakernel_ms {
        "multipass"
    } else {
        "megakernel"
    };
    assert_eq!(first.stats.exec, faster);
    let second = r.render_prepared(&prepared, &auto).unwrap();
    assert!(second.stats.exec_choice.starts_with("recorded: "));
    assert_eq!(second.stats.exec, faster);
    for exec in [Exec::Megakernel, Exec::Multipass] {
        let s = RenderSettings {
            exec,
            ..Default::default()
        };
        let f = r.render_prepared(&prepared, &s).unwrap();
        assert!(f.stats.exec_choice.is_empty(), "only Auto chooses");
        assert_eq!(f.image, first.image, "{exec:?}");
    }
    // a new store from the file knows the scene; another scene is measured
    r.set_exec_choices(Some(ExecChoices::with_file(&file)));
    let again = r.render_prepared(&prepared, &auto).unwrap();
    assert!(again.stats.exec_choice.starts_with("recorded: "));
    // a viewer's window a little larger keeps the choice (the key holds
    // the samples to within a factor of two)
    let wider = load_scene(&path, &overrides(Some([56, 32]), Some(1)));
    let wider = r.prepare(&wider).unwrap();
    let kept = r.render_prepared(&wider, &auto).unwrap();
    assert!(kept.stats.exec_choice.starts_with("recorded: "));
    let other = r.prepare(&other).unwrap();
    let measured = r.render_prepared(&other, &auto).unwrap();
    assert!(measured.stats.exec_choice.starts_with("measured: "));
    assert_eq!(ExecChoices::with_file(&file).len(), 2);
    // without a store Auto is the adapter's default, unmeasured
    r.set_exec_choices(None);
    let plain = r.render_prepared(&other, &auto).unwrap();
    assert!(plain.stats.exec_choice.is_empty());
    let _ = std::fs::remove_dir_all(&dir);
}
