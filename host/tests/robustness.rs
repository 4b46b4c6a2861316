//! No input may panic the reader or builder: every test RIB (and the shared
//! scenes, when present) is mutated many times with a fixed-seed generator,
//! and each result must build or fail with a diagnostic that renders.

use reyes::scene_builder::{build, BuildOptions, Overrides, RibSource};
use std::io::Write;
use std::path::{Path, PathBuf};

/// xorshift64*: deterministic, so a failure reproduces.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// Fragments that stress the tokenizer and parser where inserted.
const PIECES: &[&str] = &[
    "[",
    "]",
    "\"",
    "\\",
    "#",
    "\n",
    " ",
    "-",
    ".",
    "e",
    "1e999",
    "nan",
    "0",
    "-1",
    "2147483648",
    "AttributeEnd",
    "WorldBegin",
    "WorldEnd",
    "TransformEnd",
    "FrameEnd",
    "\"P\"",
    "\"Pw\"",
    "\"uniform color Cs\"",
    "\"vertex\"",
    "é",
    "\u{1}",
    "Basis \"b-spline\" 1 \"power\" 4",
    "PatchMesh \"bicubic\" 4 \"periodic\" 4 \"periodic\"",
    "Scale 1e300 1e300 1e300",
];

fn mutate(src: &str, rng: &mut Rng) -> String {
    let mut chars: Vec<char> = src.chars().collect();
    for _ in 0..1 + rng.below(4) {
        let at = rng.below(chars.len() + 1);
        match rng.below(3) {
            0 => {
                let end = (at + rng.below(40)).min(chars.len());
                chars.drain(at..end);
            }
            1 => {
                let piece = PIECES[rng.below(PIECES.len())];
                chars.splice(at..at, piece.chars());
            }
            _ => {
                let end = (at + rng.below(60)).min(chars.len());
                let copy: Vec<char> = chars[at..end].to_vec();
                let to = rng.below(chars.len() + 1);
                chars.splice(to..to, copy);
            }
        }
    }
    chars.into_iter().collect()
}

fn inputs() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/rib");
    let mut files = Vec::new();
    for kind in ["tokens", "requests", "errors", "warnings"] {
        for e in std::fs::read_dir(root.join(kind)).expect("test dir") {
            let p = e.expect("entry").path();
            if p.extension().is_some_and(|x| x == "rib") {
                files.push(p);
            }
        }
    }
    let shared =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/scenes/bezier/uteapot.rib");
    if shared.exists() {
        files.push(shared);
    } else {
        // Straight to stderr: libtest captures `println!` of passing tests.
        let _ = writeln!(
            std::io::stderr(),
            "SKIP: ../shared not found (uteapot.rib not mutated)"
        );
    }
    files.sort();
    files
}

#[test]
fn mutated_inputs_never_panic() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let mut outcomes = [0usize; 2];
    for path in inputs() {
        let src = std::fs::read_to_string(&path).unwrap_or_default();
        for round in 0..60 {
            let text = mutate(&src, &mut rng);
            let name = format!("{}#{round}", path.display());
            let result = std::panic::catch_unwind(|| {
                match build(
                    &[RibSource::new(&name, &text)],
                    &BuildOptions::with_overrides(&Overrides::default()),
                )
                .map(|b| b.job)
                {
                    Ok(job) => {
                        for w in &job.warnings {
                            w.render(Some(&text));
                        }
                        0
                    }
                    Err(e) => {
                        assert!(!e.render(Some(&text)).is_empty());
                        1
                    }
                }
            });
            match result {
                Ok(k) => outcomes[k] += 1,
                Err(_) => panic!("panic on mutated {name}:\n{text}"),
            }
        }
    }
    // The generator must reach both outcomes to test anything.
    assert!(outcomes[0] > 0 && outcomes[1] > 0, "{outcomes:?}");
}
