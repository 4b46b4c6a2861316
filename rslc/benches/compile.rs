//! Compile-time benchmark: the whole standard library (`shaderlibs/rsl`)
//! and each shader, front end to validated WGSL, as `rslc -o` does it
//! (without writing files). `cargo bench -p rslc`; target: the whole
//! library in under 200 ms.

use rslc::{compile, FsLoader, Options};
use std::time::{Duration, Instant};

fn best_of(runs: usize, f: &mut dyn FnMut()) -> Duration {
    (0..runs)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed()
        })
        .min()
        .unwrap_or_default()
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

fn main() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../shaderlibs/rsl");
    let mut files: Vec<String> = std::fs::read_dir(dir)
        .expect("shaderlibs/rsl")
        .filter_map(|e| e.ok().map(|e| e.path().display().to_string()))
        .filter(|p| p.ends_with(".sl"))
        .collect();
    files.sort();
    let opts = Options::default();
    // Warm-up (the runtime library's validation prelude is built once).
    let c = compile(&files, &opts, &FsLoader);
    assert!(!c.failed, "{}", c.diagnostics);
    let runs = 10;
    let whole = best_of(runs, &mut || {
        let c = compile(&files, &opts, &FsLoader);
        assert!(!c.failed);
    });
    println!(
        "rslc compile, best of {runs}: whole standard library ({} files) {:.1} ms (target < 200 ms)",
        files.len(),
        ms(whole)
    );
    let mut sum = Duration::ZERO;
    for f in &files {
        let one = std::slice::from_ref(f);
        let d = best_of(runs, &mut || {
            compile(one, &opts, &FsLoader);
        });
        sum += d;
        let name = std::path::Path::new(f)
            .file_stem()
            .unwrap_or_default()
            .to_string_lossy();
        println!("  {name:<18} {:7.2} ms", ms(d));
    }
    println!("  {:<18} {:7.2} ms", "(sum)", ms(sum));
}
