//! `Exec::Auto` by measurement: which executor renders a scene faster on
//! this device.
//!
//! Which executor is faster depends on the device and the scene (on the
//! H100 the megakernel's stages are 1.2–2.5x faster but its image comes
//! back slower on some scenes; on lavapipe multipass won on a heavy
//! scene and the megakernel on a light one), so it is measured, not
//! guessed. Where measuring is on ([`crate::Renderer::set_exec_choices`]),
//! the first `Auto` frame of a scene renders with both executors (their
//! images are bit-identical) after both pipelines are built, on a GPU
//! twice each in the order M, P, P, M (the slow frames after a driver
//! compile then fall on both), and the one with the shorter wall time
//! (first submission to image read back) renders that scene from then on.
//! What the key leaves out (the shaders' code, the camera's placement,
//! the exact image size) can change which is faster without a new
//! measurement: two scenes of the same sizes under different shaders
//! share one choice. Choices are kept by [`fingerprint`] in memory, and in a
//! file when the store has one, so the next process renders the scene with
//! its choice at once.
//!
//! Where measuring is off (the default: a one-frame render without a
//! store), `Auto` is [`crate::Renderer::resolve_exec`]'s default for the
//! adapter.

use crate::Exec;
use reyes_shaderlibs::hash::fnv1a64;
use std::path::{Path, PathBuf};

/// At most this many choices are kept in the file (the most recent).
const MAX_STORED: usize = 512;

/// What one measurement found: the faster executor and both wall times.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExecChoice {
    pub exec: Exec,
    pub megakernel_ms: f64,
    pub multipass_ms: f64,
}

impl ExecChoice {
    /// The faster of two measured wall times (the megakernel on a tie).
    pub fn of(megakernel_ms: f64, multipass_ms: f64) -> ExecChoice {
        ExecChoice {
            exec: if multipass_ms < megakernel_ms {
                Exec::Multipass
            } else {
                Exec::Megakernel
            },
            megakernel_ms,
            multipass_ms,
        }
    }

    /// "megakernel 12.3 ms, multipass 20.1 ms: megakernel", for stats.
    pub fn describe(&self) -> String {
        format!(
            "megakernel {:.1} ms, multipass {:.1} ms: {}",
            self.megakernel_ms,
            self.multipass_ms,
            self.exec.executor_name()
        )
    }
}

/// The measured choices by scene fingerprint, with an optional file.
#[derive(Debug, Default)]
pub struct ExecChoices {
    file: Option<PathBuf>,
    /// In the order they were measured or read (the oldest first), one
    /// per key; at most `MAX_STORED`, so a scan finds a key.
    choices: Vec<(u64, ExecChoice)>,
}

impl ExecChoices {
    /// Choices kept in this process only.
    pub fn in_memory() -> ExecChoices {
        ExecChoices::default()
    }

    /// Choices read from `file` (missing or unreadable: none yet; lines
    /// that do not parse are skipped) and written back to it.
    pub fn with_file(file: &Path) -> ExecChoices {
        let mut out = ExecChoices {
            file: Some(file.to_path_buf()),
            ..ExecChoices::default()
        };
        if let Ok(text) = std::fs::read_to_string(file) {
            for (key, choice) in text.lines().filter_map(parse_line) {
                out.insert(key, choice);
            }
        }
        out
    }

    /// The file from the environment: `$REYES_EXEC_CHOICES`, else
    /// `$XDG_CACHE_HOME/reyes/exec-choices.txt`, else none (an empty
    /// `REYES_EXEC_CHOICES` turns it off), as the shader cache finds its
    /// directory.
    pub fn file_from_env() -> Option<PathBuf> {
        let var = |k: &str| std::env::var_os(k);
        match var("REYES_EXEC_CHOICES") {
            Some(f) if f.is_empty() => None,
            Some(f) => Some(PathBuf::from(f)),
            None => var("XDG_CACHE_HOME")
                .filter(|d| !d.is_empty())
                .map(|d| PathBuf::from(d).join("reyes").join("exec-choices.txt")),
        }
    }

    pub fn get(&self, key: u64) -> Option<ExecChoice> {
        self.choices
            .iter()
            .find(|(k, _)| *k == key)
            .map(|(_, c)| *c)
    }

    pub fn len(&self) -> usize {
        self.choices.len()
    }

    pub fn is_empty(&self) -> bool {
        self.choices.is_empty()
    }

    fn insert(&mut self, key: u64, choice: ExecChoice) {
        self.choices.retain(|(k, _)| *k != key);
        self.choices.push((key, choice));
        if self.choices.len() > MAX_STORED {
            self.choices.remove(0);
        }
    }

    /// Records a measurement, and writes the file (a failure to write only
    /// loses the record: the next process measures again).
    pub fn record(&mut self, key: u64, choice: ExecChoice) {
        if let Some(text) = self
            .file
            .as_ref()
            .and_then(|f| std::fs::read_to_string(f).ok())
        {
            // what other processes recorded since this store read the file
            for (k, c) in text.lines().filter_map(parse_line) {
                if self.get(k).is_none() {
                    self.insert(k, c);
                }
            }
        }
        self.insert(key, choice);
        let Some(file) = &self.file else { return };
        let mut text = String::new();
        for (k, c) in &self.choices {
            text.push_str(&format_line(*k, c));
            text.push('\n');
        }
        if let Some(dir) = file.parent() {
            let _ = std::fs::create_dir_all(dir);
        }
        // written beside and renamed: a reader never sees half a file
        static WRITES: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
        let n = WRITES.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let tmp = file.with_extension(format!("tmp{}-{n}", std::process::id()));
        if std::fs::write(&tmp, text).is_ok() && std::fs::rename(&tmp, file).is_err() {
            let _ = std::fs::remove_file(&tmp);
        }
    }
}

fn format_line(key: u64, c: &ExecChoice) -> String {
    format!(
        "{key:016x} {} {:.3} {:.3}",
        c.exec.executor_name(),
        c.megakernel_ms,
        c.multipass_ms
    )
}

fn parse_line(line: &str) -> Option<(u64, ExecChoice)> {
    let mut words = line.split_whitespace();
    let key = u64::from_str_radix(words.next()?, 16).ok()?;
    let exec = match words.next()? {
        "megakernel" => Exec::Megakernel,
        "multipass" => Exec::Multipass,
        _ => return None,
    };
    let mega: f64 = words.next()?.parse().ok()?;
    let multi: f64 = words.next()?.parse().ok()?;
    if words.next().is_some() || !mega.is_finite() || !multi.is_finite() {
        return None;
    }
    Some((
        key,
        ExecChoice {
            exec,
            megakernel_ms: mega,
            multipass_ms: multi,
        },
    ))
}

/// The key of one measurement, from what decides how long a frame takes
/// (the renderer passes the adapter and driver, the pipeline variant, the
/// scene's sizes, the image's size, samples and filter, and the settings
/// with `exec` left out). `Debug` text of each part, so that a settings
/// field added later is in the key without anyone remembering to add it:
/// a key that changes only costs one more measurement.
pub fn fingerprint(parts: &[&dyn std::fmt::Debug]) -> u64 {
    let mut text = String::new();
    for p in parts {
        text.push_str(&format!("{p:?}\u{1f}"));
    }
    fnv1a64(text.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_faster_wall_time_is_chosen() {
        assert_eq!(ExecChoice::of(10.0, 20.0).exec, Exec::Megakernel);
        assert_eq!(ExecChoice::of(20.0, 10.0).exec, Exec::Multipass);
        assert_eq!(ExecChoice::of(10.0, 10.0).exec, Exec::Megakernel);
    }

    #[test]
    fn choices_survive_the_file_and_bad_lines_are_skipped() {
        let dir = std::env::temp_dir().join(format!("reyes-exec-choices-{}", std::process::id()));
        let file = dir.join("sub").join("exec-choices.txt");
        let _ = std::fs::remove_dir_all(&dir);
        let mut a = ExecChoices::with_file(&file);
        assert!(a.is_empty());
        // another process's record, written after `a` read the file, stays
        let mut other = ExecChoices::with_file(&file);
        other.record(3, ExecChoice::of(5.0, 1.0));
        a.record(7, ExecChoice::of(3.0, 2.5));
        a.record(9, ExecChoice::of(1.0, 2.0));
        a.record(7, ExecChoice::of(3.0, 4.0));
        let text = std::fs::read_to_string(&file).unwrap();
        assert_eq!(
            text,
            "0000000000000003 multipass 5.000 1.000\n0000000000000009 megakernel 1.000 2.000\n0000000000000007 megakernel 3.000 4.000\n"
        );
        std::fs::write(
            &file,
            format!("{text}zz megakernel 1 2\n0000000000000005 fast 1 2\n0000000000000006 multipass 1 nan\n0000000000000008 multipass 2 1\n"),
        )
        .unwrap();
        let b = ExecChoices::with_file(&file);
        assert_eq!(b.len(), 4);
        assert_eq!(b.get(7), Some(ExecChoice::of(3.0, 4.0)));
        assert_eq!(b.get(8).map(|c| c.exec), Some(Exec::Multipass));
        assert_eq!(b.get(5), None);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn the_store_keeps_the_most_recent() {
        let mut c = ExecChoices::in_memory();
        for k in 0..(MAX_STORED as u64 + 10) {
            c.record(k, ExecChoice::of(1.0, 2.0));
        }
        assert_eq!(c.len(), MAX_STORED);
        assert_eq!(c.get(9), None);
        assert!(c.get(10).is_some() && c.get(MAX_STORED as u64 + 9).is_some());
    }

    #[test]
    fn the_fingerprint_follows_every_part() {
        let a = fingerprint(&[&"adapter", &(1u32, 2u32)]);
        assert_eq!(a, fingerprint(&[&"adapter", &(1u32, 2u32)]));
        assert_ne!(a, fingerprint(&[&"adapter", &(1u32, 3u32)]));
        assert_ne!(a, fingerprint(&[&"other", &(1u32, 2u32)]));
    }
}
