//! `reyes render` as a user runs it, on the GPU (lavapipe in CI): several
//! RIB files as one stream, RIB on standard input, progress output, no
//! stray "error:" lines, flags that do not apply, and OpenEXR output read
//! back by an independent reader (Python's OpenEXR bindings).

use reyes::output::read_image;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

const OPTIONS: &str =
    "Format 48 32 1\nPixelSamples 2 2\nProjection \"perspective\" \"fov\" 40\nTranslate 0 0 5\n";
const WORLD: &str = "WorldBegin\nLightSource \"distantlight\" 1\nColor [1 0.5 0.25]\nSurface \"matte\"\nPatch \"bilinear\" \"P\" [-1 -1 0  1 -1 0  -1 1 0  1 1 0]\nWorldEnd\n";

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("reyes-cli-render-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

fn reyes_in(dir: &Path, args: &[&str], stdin: Option<&str>) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_reyes"))
        .args(args)
        // `--exec auto` unmeasured whatever the user's cache says
        .env("REYES_EXEC_CHOICES", "")
        .current_dir(dir)
        .stdin(if stdin.is_some() {
            Stdio::piped()
        } else {
            Stdio::null()
        })
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run reyes");
    if let Some(text) = stdin {
        let mut pipe = child.stdin.take().expect("stdin pipe");
        pipe.write_all(text.as_bytes()).expect("write stdin");
    }
    child.wait_with_output().expect("reyes output")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The render succeeded and printed no "error:" line (the one exception a
/// test allows: none).
fn assert_clean_success(o: &Output) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(
        !err.lines().any(|l| l.contains("error:")),
        "a normal render printed an error line:\n{err}"
    );
}

#[test]
fn several_files_render_as_one_stream() {
    let dir = temp_dir("multi");
    std::fs::write(dir.join("opts.rib"), OPTIONS).unwrap();
    std::fs::write(dir.join("world.rib"), WORLD).unwrap();
    let o = reyes_in(
        &dir,
        &["render", "opts.rib", "world.rib", "-o", "two.png"],
        None,
    );
    assert_clean_success(&o);
    let image = read_image(&dir.join("two.png")).expect("the image");
    assert_eq!((image.width, image.height), (48, 32));
    // The centre sees the lit orange patch.
    let i = (16 * 48 + 24) * 4;
    assert!(
        image.rgba[i] > 0.2 && image.rgba[i] > image.rgba[i + 2],
        "{:?}",
        &image.rgba[i..i + 4]
    );
    // Diagnostics name the file they come from.
    std::fs::write(dir.join("bad.rib"), "WorldBegin\nColor 1\nWorldEnd\n").unwrap();
    let o = reyes_in(&dir, &["check", "opts.rib", "bad.rib"], None);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).starts_with("bad.rib:3:1: error:"),
        "{}",
        stderr(&o)
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn standard_input_is_a_rib_stream() {
    let dir = temp_dir("stdin");
    let rib = format!("Display \"piped.tif\" \"file\" \"rgb\"\n{OPTIONS}{WORLD}");
    let o = reyes_in(&dir, &["render", "-"], Some(&rib));
    assert_clean_success(&o);
    let image = read_image(&dir.join("piped.tif")).expect("the Display's file");
    assert_eq!((image.width, image.height), (48, 32));
    // Options from a file, the world from the pipe.
    std::fs::write(dir.join("opts.rib"), OPTIONS).unwrap();
    let o = reyes_in(
        &dir,
        &["render", "opts.rib", "-", "-o", "mixed.png"],
        Some(WORLD),
    );
    assert_clean_success(&o);
    assert!(dir.join("mixed.png").is_file());
    // Errors in piped RIB are located in <stdin>.
    let o = reyes_in(&dir, &["check", "-"], Some("WorldBegin\nBogus [\n"));
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).starts_with("<stdin>:"), "{}", stderr(&o));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn progress_lines_follow_prman() {
    let dir = temp_dir("progress");
    std::fs::write(dir.join("s.rib"), format!("{OPTIONS}{WORLD}")).unwrap();
    let o = reyes_in(
        &dir,
        &["render", "s.rib", "-o", "p.png", "--progress"],
        None,
    );
    assert_clean_success(&o);
    let err = stderr(&o);
    let percents: Vec<u32> = err
        .lines()
        .filter_map(|l| l.strip_prefix("R90000 "))
        .map(|p| {
            p.trim_start()
                .strip_suffix('%')
                .and_then(|n| n.parse().ok())
                .unwrap_or_else(|| panic!("not a progress line: {p:?}"))
        })
        .collect();
    assert!(!percents.is_empty(), "no progress lines:\n{err}");
    assert!(percents.windows(2).all(|w| w[0] < w[1]), "{percents:?}");
    assert_eq!(percents.last(), Some(&100));
    // Every line of stderr is a progress line here (a clean scene).
    assert!(err.lines().all(|l| l.starts_with("R90000 ")), "{err}");
    // Without --progress and with stderr a pipe: quiet.
    let o = reyes_in(&dir, &["render", "s.rib", "-o", "q.png"], None);
    assert_clean_success(&o);
    assert_eq!(stderr(&o), "");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn flags_that_do_not_apply_say_why() {
    let dir = temp_dir("flags");
    let o = reyes_in(&dir, &["render", "a.rib", "--threads", "8"], None);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("renders on the GPU"), "{}", stderr(&o));
    let o = reyes_in(&dir, &["--version"], None);
    assert_eq!(o.status.code(), Some(0));
    assert_eq!(
        String::from_utf8_lossy(&o.stdout).trim(),
        format!("reyes {}", env!("CARGO_PKG_VERSION"))
    );
    let o = reyes_in(&dir, &["render", "--help"], None);
    assert!(String::from_utf8_lossy(&o.stdout).contains("Exit status: 0 done"));
    std::fs::remove_dir_all(&dir).ok();
}

/// Python with the OpenEXR bindings, or why not.
fn python_openexr() -> Result<(), String> {
    let o = Command::new("python3")
        .args(["-c", "import OpenEXR, numpy"])
        .output()
        .map_err(|e| format!("python3: {e}"))?;
    if o.status.success() {
        Ok(())
    } else {
        Err(String::from_utf8_lossy(&o.stderr).trim().to_string())
    }
}

/// Reads `path` with Python's OpenEXR: the channel names, their pixel
/// types and every sample, as the reader saw them.
fn read_with_python(path: &Path) -> (Vec<(String, String)>, Vec<Vec<f32>>) {
    let script = r#"
import sys, OpenEXR, numpy
f = OpenEXR.File(sys.argv[1], separate_channels=True)
part = f.parts[0]
for name in sorted(part.channels):
    ch = part.channels[name]
    px = numpy.asarray(ch.pixels, dtype=numpy.float32).ravel()
    print(name, str(ch.pixels.dtype), " ".join(repr(float(v)) for v in px))
"#;
    let o = Command::new("python3")
        .args(["-c", script, path.to_str().expect("utf-8 path")])
        .output()
        .expect("run python3");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut names = Vec::new();
    let mut data = Vec::new();
    for line in String::from_utf8_lossy(&o.stdout).lines() {
        let mut parts = line.split(' ');
        let name = parts.next().unwrap().to_string();
        let dtype = parts.next().unwrap().to_string();
        names.push((name, dtype));
        data.push(parts.map(|v| v.parse::<f32>().expect("a sample")).collect());
    }
    (names, data)
}

#[test]
fn exr_output_reads_back_in_an_independent_reader() {
    if let Err(why) = python_openexr() {
        // CI installs the bindings (.ci/run); there, a missing reader fails.
        assert!(
            std::env::var_os("CI").is_none(),
            "CI needs Python's OpenEXR for this test: {why}"
        );
        // Straight to the stderr handle: libtest captures `eprintln!`.
        let _ = writeln!(
            std::io::stderr(),
            "SKIP: exr_output_reads_back_in_an_independent_reader: no Python OpenEXR ({why}); `pip install OpenEXR numpy`"
        );
        return;
    }
    let dir = temp_dir("exr");
    std::fs::write(dir.join("s.rib"), format!("{OPTIONS}{WORLD}")).unwrap();
    // The reference: the same frame as float TIFF.
    let o = reyes_in(&dir, &["render", "s.rib", "-o", "ref.tif", "--float"], None);
    assert_clean_success(&o);
    let want = read_image(&dir.join("ref.tif")).unwrap();
    for (file, float, dtype, tolerance) in [
        ("f.exr", true, "float32", 0.0),
        ("h.exr", false, "float16", 1e-3),
    ] {
        let mut args = vec!["render", "s.rib", "-o", file];
        if float {
            args.push("--float");
        }
        let o = reyes_in(&dir, &args, None);
        assert_clean_success(&o);
        let (names, data) = read_with_python(&dir.join(file));
        let got: Vec<&str> = names.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(got, ["A", "B", "G", "R"], "{file}");
        assert!(names.iter().all(|(_, t)| t == dtype), "{file}: {names:?}");
        for (name, samples) in names.iter().zip(&data) {
            let k = match name.0.as_str() {
                "R" => 0,
                "G" => 1,
                "B" => 2,
                _ => 3,
            };
            assert_eq!(samples.len(), 48 * 32);
            for (i, &v) in samples.iter().enumerate() {
                let w = want.rgba[i * 4 + k];
                assert!(
                    (v - w).abs() <= tolerance * w.abs().max(1.0),
                    "{file} {} pixel {i}: {v} against {w}",
                    name.0
                );
            }
        }
        // Our own reader agrees too.
        let back = read_image(&dir.join(file)).unwrap();
        assert_eq!((back.width, back.height), (48, 32));
    }
    // `Display "x.exr" "openexr"` and a Display name without an extension
    // of an EXR driver both make EXR files.
    let rib = format!("Display \"beauty\" \"openexr\" \"rgb\"\n{OPTIONS}{WORLD}");
    let o = reyes_in(&dir, &["render", "-"], Some(&rib));
    assert_clean_success(&o);
    let (names, _) = read_with_python(&dir.join("beauty.exr"));
    let got: Vec<&str> = names.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(got, ["B", "G", "R"]);
    std::fs::remove_dir_all(&dir).ok();
}

/// `Display "+name"` outputs: each written with its own mode; depth (`z`)
/// as a float image of camera-space z (the patch at z = 5), infinity where
/// nothing was hit; an output variable the renderer does not make is
/// warned about and not written.
#[test]
fn additional_displays_and_depth() {
    let dir = temp_dir("displays");
    let rib = format!(
        "Display \"main.png\" \"file\" \"rgba\"\nDisplay \"+depth.tif\" \"file\" \"z\"\n\
         Display \"+alpha.png\" \"file\" \"a\"\nDisplay \"+n.tif\" \"file\" \"varying normal N\"\n\
         Display \"+mine.tif\" \"file\" \"varying color mine\"\n{OPTIONS}{WORLD}"
    );
    std::fs::write(dir.join("d.rib"), rib).unwrap();
    let o = reyes_in(&dir, &["render", "d.rib"], None);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_clean_success(&o);
    assert!(dir.join("main.png").is_file() && dir.join("alpha.png").is_file());
    // the output variable N: the patch faces the camera
    let n = read_image(&dir.join("n.tif")).unwrap().pixel(24, 16);
    let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    assert!(
        len > 0.0 && (n[2].abs() / len - 1.0).abs() < 1e-4,
        "N {n:?}"
    );
    let depth = read_image(&dir.join("depth.tif")).unwrap();
    // grey float TIFF: the depth in the colour channels
    let centre = depth.pixel(24, 16)[0];
    assert!((centre - 5.0).abs() < 1e-4, "centre depth {centre}");
    assert_eq!(depth.pixel(0, 0)[0], f32::INFINITY);
    assert!(
        stderr(&o).contains("display mode \"mine\" is not an output variable of this scene"),
        "{}",
        stderr(&o)
    );
    assert!(!dir.join("mine.tif").exists());
    let alpha = read_image(&dir.join("alpha.png")).unwrap();
    assert_eq!(alpha.pixel(24, 16)[0], 1.0);
}

/// `Imager "background"` fills what the surfaces leave uncovered (alpha
/// 1 after it); `clamptoalpha` keeps colour within alpha; an imager shader
/// not on the searchpath is said to be missing, and the pixels stay.
#[test]
fn the_standard_imagers_run_on_the_final_pixels() {
    let dir = temp_dir("imager");
    let render = |imager: &str| {
        let rib = format!("Display \"i.tif\" \"file\" \"rgba\"\nQuantize \"rgba\" 0 0 0 0\n{imager}\n{OPTIONS}{WORLD}");
        std::fs::write(dir.join("i.rib"), rib).unwrap();
        let o = reyes_in(&dir, &["render", "i.rib"], None);
        assert!(o.status.success(), "{}", stderr(&o));
        (read_image(&dir.join("i.tif")).unwrap(), stderr(&o))
    };
    let (plain, _) = render("");
    let (blue, err) = render("Imager \"background\" \"color background\" [0 0 1]");
    assert!(!err.contains("warning"), "{err}");
    // the corner is empty: all background
    assert_eq!(plain.pixel(0, 0), [0.0; 4]);
    assert_eq!(blue.pixel(0, 0), [0.0, 0.0, 1.0, 1.0]);
    // the patch's centre is covered: unchanged
    assert_eq!(blue.pixel(24, 16), plain.pixel(24, 16));
    // every pixel is the plain one plus (1 - alpha) blue
    for (p, b) in plain.rgba.chunks_exact(4).zip(blue.rgba.chunks_exact(4)) {
        let want = [p[0], p[1], p[2] + (1.0 - p[3]), 1.0];
        assert!(
            (0..4).all(|k| (b[k] - want[k]).abs() < 1e-6),
            "{b:?} vs {want:?}"
        );
    }
    let (clamped, _) = render("Imager \"clamptoalpha\"");
    assert!(clamped
        .rgba
        .chunks_exact(4)
        .all(|p| p[..3].iter().all(|&c| c <= p[3] && c >= 0.0)));
    // an imager shader that is not on the searchpath: said, and the
    // pixels are left as rendered
    let (other, err) = render("Imager \"vignette\" \"float amount\" 1");
    assert!(
        err.contains("shader \"vignette\" not found") && err.contains("left as rendered"),
        "{err}"
    );
    assert_eq!(other.rgba, plain.rgba);
}

/// Every frame renders: each world block to its own Display, options of one
/// frame not leaking into the next; with `-o`, the frames are numbered; a
/// depth pass (a shadow map's) writes its zfile.
#[test]
fn every_frame_of_a_file_renders() {
    let dir = temp_dir("frames");
    let frame = |n: u32, name: &str, size: &str, colour: &str| {
        format!(
            "FrameBegin {n}\nDisplay \"{name}\" \"file\" \"rgba\"\nFormat {size} 1\nProjection \"perspective\" \"fov\" 40\nTranslate 0 0 5\n\
             WorldBegin\nSurface \"constant\"\nColor [{colour}]\nPatch \"bilinear\" \"P\" [-1 -1 0  1 -1 0  -1 1 0  1 1 0]\nWorldEnd\nFrameEnd\n"
        )
    };
    let rib = format!(
        "FrameBegin 1\nDisplay \"shadow.z\" \"zfile\" \"z\"\nWorldBegin\nSphere 1 -1 1 360\nWorldEnd\nFrameEnd\n{}{}",
        frame(2, "red.png", "32 24", "1 0 0"),
        frame(3, "blue.png", "16 16", "0 0 1")
    );
    std::fs::write(dir.join("f.rib"), &rib).unwrap();
    let o = reyes_in(&dir, &["render", "f.rib"], None);
    assert!(o.status.success(), "{}", stderr(&o));
    let red = read_image(&dir.join("red.png")).unwrap();
    let blue = read_image(&dir.join("blue.png")).unwrap();
    assert_eq!(
        (red.width, red.height, blue.width, blue.height),
        (32, 24, 16, 16)
    );
    assert_eq!(red.pixel(16, 12), [1.0, 0.0, 0.0, 1.0]);
    assert_eq!(blue.pixel(8, 8), [0.0, 0.0, 1.0, 1.0]);
    // the depth pass wrote its zfile
    let z = std::fs::read(dir.join("shadow.z")).unwrap();
    assert!(reyes::shadow_map::is_zfile(&z));
    let o = reyes_in(&dir, &["render", "f.rib", "-o", "out.png"], None);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.join("out.0002.png").is_file() && dir.join("out.0003.png").is_file());
}

/// Binary RIB (the RISpec's Appendix C encoding, as `catrib -binary`
/// writes it) and gzip-compressed binary RIB render exactly as the ASCII
/// file they encode: the default scene here, and the thesis's teapot
/// (`uteapot.rib`, with its wood shader) where `../shared` is present.
#[test]
fn binary_and_gzip_rib_render_as_ascii() {
    use std::io::Write as _;
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut scenes = vec![root.join("scenes/default.rib")];
    let teapot = root.join("../shared/scenes/bezier/uteapot.rib");
    if teapot.is_file() {
        scenes.push(teapot);
    } else {
        eprintln!("SKIP (part): uteapot.rib needs ../shared/scenes; the default scene only");
    }
    for scene in scenes {
        let dir = temp_dir(&format!(
            "binary-{}",
            scene.file_stem().unwrap().to_string_lossy()
        ));
        let ascii = std::fs::read_to_string(&scene).unwrap();
        let binary = reyes::rib::binary::encode::from_ascii(&ascii, "scene.rib").unwrap();
        assert!(
            binary.iter().filter(|&&b| b >= 0x80).count() > 100,
            "the encoding is binary"
        );
        let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
        gz.write_all(&binary).unwrap();
        let sources = [
            ("ascii.rib", ascii.into_bytes()),
            ("binary.rib", binary),
            ("binary.rib.gz", gz.finish().unwrap()),
        ];
        let mut images = Vec::new();
        for (name, bytes) in &sources {
            let path = dir.join(name);
            std::fs::write(&path, bytes).unwrap();
            let out = dir.join(format!("{name}.tif"));
            let args = [
                "render",
                path.to_str().unwrap(),
                "-o",
                out.to_str().unwrap(),
                "--res",
                "96",
                "72",
                "--samples",
                "4",
                "--float",
            ];
            // Run from the scene's own directory, for its shaders.
            let o = reyes_in(scene.parent().unwrap(), &args, None);
            assert_clean_success(&o);
            images.push(read_image(&out).unwrap());
        }
        let covered = images[0].rgba.chunks(4).filter(|p| p[3] > 0.5).count();
        assert!(
            covered > 500,
            "{}: {covered} pixels covered",
            scene.display()
        );
        for (i, image) in images.iter().enumerate().skip(1) {
            assert!(
                image.rgba == images[0].rgba,
                "{}: {} renders unlike the ASCII file",
                scene.display(),
                sources[i].0
            );
        }
    }
}

/// `--bucket-size` and `--gpu-memory` render the image `reyes render`
/// makes in one bucket, to the bit (float TIFF), and say how many buckets
/// ran; a budget too small for any bucket is an error that says so.
#[test]
fn buckets_render_the_same_file() {
    let dir = temp_dir("buckets");
    std::fs::write(dir.join("scene.rib"), format!("{OPTIONS}{WORLD}")).unwrap();
    let render = |extra: &[&str], out: &str| {
        let mut args = vec!["render", "scene.rib", "-o", out, "--float", "--stats"];
        args.extend_from_slice(extra);
        reyes_in(&dir, &args, None)
    };
    let one = render(&[], "one.tif");
    assert_clean_success(&one);
    let tiles = render(&["--bucket-size", "10", "7"], "tiles.tif");
    assert_clean_success(&tiles);
    let stats = String::from_utf8_lossy(&tiles.stdout).into_owned() + &stderr(&tiles);
    assert!(
        stats
            .lines()
            .any(|l| l.starts_with("buckets") && l.ends_with(" 25")),
        "5 x 5 buckets of 10 x 7 over 48 x 32:\n{stats}"
    );
    let (a, b) = (
        read_image(&dir.join("one.tif")),
        read_image(&dir.join("tiles.tif")),
    );
    let (a, b) = (a.unwrap(), b.unwrap());
    assert!(a
        .rgba
        .iter()
        .zip(&b.rgba)
        .all(|(x, y)| x.to_bits() == y.to_bits()));
    // 16 x 16 pixels (20 x 20 with the filter's reach) at 4096 samples:
    // 13 MB, more than the 1 MiB budget
    let tiny = render(&["--gpu-memory", "1", "--samples", "4096"], "tiny.tif");
    assert_ne!(tiny.status.code(), Some(0), "{}", stderr(&tiny));
    assert!(
        stderr(&tiny).contains("16x16-pixel bucket"),
        "{}",
        stderr(&tiny)
    );
}

/// Issue 17's first case: a 600 x 600 `PatchMesh` (360,000 patch records,
/// 144 MB, past lavapipe's 128 MiB bindings) failed with "the work queues
/// need ... bytes"; it renders now, its records in batches (a 256 MiB
/// budget makes them on devices with larger bindings too).
#[test]
fn a_600x600_patch_mesh_renders_in_batches() {
    let dir = temp_dir("patchmesh600");
    let n = 600;
    let mut rib = String::from(
        "Format 48 48 1\nProjection \"perspective\" \"fov\" 40\nTranslate 0 0 4\nWorldBegin\n\
         Surface \"constant\"\nPatchMesh \"bilinear\" 600 \"nonperiodic\" 600 \"nonperiodic\" \"P\" [",
    );
    for j in 0..n {
        for i in 0..n {
            let (x, y) = (-1.0 + 2.0 * i as f64 / 599.0, -1.0 + 2.0 * j as f64 / 599.0);
            rib += &format!("{x:.5} {y:.5} {:.3} ", 0.05 * ((i + j) % 3) as f64);
        }
    }
    rib += "]\nWorldEnd\n";
    std::fs::write(dir.join("mesh.rib"), rib).unwrap();
    let out = reyes_in(
        &dir,
        &[
            "render",
            "mesh.rib",
            "-o",
            "mesh.png",
            "--stats",
            "--gpu-memory",
            "256",
        ],
        None,
    );
    assert_clean_success(&out);
    let stats = String::from_utf8_lossy(&out.stdout).into_owned() + &stderr(&out);
    let batches: u32 = stats
        .lines()
        .find_map(|l| l.strip_prefix("batches")?.trim().parse().ok())
        .unwrap_or_else(|| panic!("no batches line:\n{stats}"));
    assert!(batches >= 2, "{batches} batches");
    // the mesh covers the middle 33 x 33 pixels: [-1, 1] at z 4, fov 40
    let image = read_image(&dir.join("mesh.png")).unwrap();
    let covered = image.rgba.chunks(4).filter(|p| p[3] > 0.99).count();
    assert!(
        (800..=33 * 33).contains(&covered),
        "{covered} pixels covered"
    );
    assert_eq!(image.pixel(2, 2)[3], 0.0);
}

/// A texture past `--texture-memory` (or `Option "limits"
/// "texturememory"`) is paged: the render loads the pages its lookups
/// touch, says so in `--stats`, and writes the float TIFF the whole
/// texture gives, to the bit.
#[test]
fn texture_memory_pages_a_texture_to_the_same_file() {
    use tiff::encoder::{colortype::RGB8, TiffEncoder};
    let dir = temp_dir("texturememory");
    // 512 x 512 8-bit RGB: 1.4 MB with its mip levels, past 1 MiB
    let n = 512u32;
    let data: Vec<u8> = (0..n * n * 3)
        .map(|i| {
            let (t, k) = (i / 3, i % 3);
            let (x, y) = (t % n, t / n);
            if x % 8 == 0 || y % 8 == 0 {
                255
            } else {
                ((x * (k + 1) + y * (3 - k)) % 256) as u8
            }
        })
        .collect();
    let file = std::fs::File::create(dir.join("lines.tif")).unwrap();
    TiffEncoder::new(std::io::BufWriter::new(file))
        .unwrap()
        .write_image::<RGB8>(n, n, &data)
        .unwrap();
    // a tenth of the texture across the square: its finest level, paged
    let world = "WorldBegin\nLightSource \"ambientlight\" 1 \"intensity\" [1]\n\
        Surface \"paintedplastic\" \"texturename\" \"lines.tif\" \"Ka\" [1] \"Kd\" [0] \"Ks\" [0]\n\
        Patch \"bilinear\" \"P\" [-1 -1 0  1 -1 0  -1 1 0  1 1 0] \"st\" [0 0  0.1 0  0 0.1  0.1 0.1]\nWorldEnd\n";
    std::fs::write(dir.join("whole.rib"), format!("{OPTIONS}{world}")).unwrap();
    std::fs::write(
        dir.join("option.rib"),
        format!("Option \"limits\" \"texturememory\" [1024]\n{OPTIONS}{world}"),
    )
    .unwrap();
    let render = |rib: &str, extra: &[&str], out: &str| {
        let mut args = vec!["render", rib, "-o", out, "--float", "--stats"];
        args.extend_from_slice(extra);
        let o = reyes_in(&dir, &args, None);
        assert_clean_success(&o);
        String::from_utf8_lossy(&o.stdout).into_owned() + &stderr(&o)
    };
    let whole = render("whole.rib", &[], "whole.tif");
    assert!(!whole.contains("texture pages"), "{whole}");
    let reference = read_image(&dir.join("whole.tif")).unwrap();
    // the texture's lines and ramps show (not one flat colour)
    let mut reds: Vec<u32> = reference
        .rgba
        .chunks(4)
        .map(|p| (p[0] * 255.0) as u32)
        .collect();
    reds.sort_unstable();
    reds.dedup();
    assert!(reds.len() > 20, "{} distinct reds", reds.len());
    for (rib, extra, out) in [
        ("whole.rib", &["--texture-memory", "1"][..], "flag.tif"),
        ("option.rib", &[][..], "option.tif"),
    ] {
        let stats = render(rib, extra, out);
        let loaded: u32 = stats
            .lines()
            .find_map(|l| {
                l.strip_prefix("texture pages")?
                    .split_whitespace()
                    .next()?
                    .parse()
                    .ok()
            })
            .unwrap_or_else(|| panic!("{out}: no texture pages line:\n{stats}"));
        assert!(loaded >= 1, "{out}: {loaded} pages");
        let image = read_image(&dir.join(out)).unwrap();
        assert!(
            image
                .rgba
                .iter()
                .zip(&reference.rgba)
                .all(|(a, b)| a.to_bits() == b.to_bits()),
            "{out} differs from the whole texture's image"
        );
    }
}

/// `--exec auto` with a place to keep choices: the first render measures
/// both executors and says so, the second uses the recorded choice, and
/// both write the same image.
#[test]
fn exec_auto_measures_once_then_uses_the_recorded_choice() {
    let dir = temp_dir("execauto");
    std::fs::write(dir.join("scene.rib"), format!("{OPTIONS}{WORLD}")).unwrap();
    let render = |out: &str| {
        let o = Command::new(env!("CARGO_BIN_EXE_reyes"))
            .args(["render", "scene.rib", "-o", out, "--stats"])
            .env("REYES_EXEC_CHOICES", dir.join("choices.txt"))
            .current_dir(&dir)
            .stdin(Stdio::null())
            .output()
            .expect("run reyes");
        assert_clean_success(&o);
        String::from_utf8_lossy(&o.stdout).into_owned() + &stderr(&o)
    };
    // "execution chosen     measured: megakernel 1.2 ms, multipass 3.4 ms: megakernel"
    let chosen = |out: &str, how: &str| -> String {
        let line = out
            .lines()
            .find_map(|l| l.strip_prefix("execution chosen     "))
            .unwrap_or_else(|| panic!("no choice line:\n{out}"));
        assert!(line.starts_with(&format!("{how}: megakernel ")), "{line}");
        let exec = line.rsplit(": ").next().unwrap().to_string();
        assert!(
            out.contains(&format!("execution            {exec}\n")),
            "the frame ran {exec}:\n{out}"
        );
        exec
    };
    let first = render("a.png");
    let choice = chosen(&first, "measured");
    let choices = std::fs::read_to_string(dir.join("choices.txt")).unwrap();
    assert_eq!(choices.lines().count(), 1, "{choices}");
    assert_eq!(choices.split_whitespace().nth(1), Some(choice.as_str()));
    let second = render("b.png");
    assert_eq!(chosen(&second, "recorded"), choice);
    assert_eq!(
        std::fs::read(dir.join("a.png")).unwrap(),
        std::fs::read(dir.join("b.png")).unwrap()
    );
    let _ = std::fs::remove_dir_all(&dir);
}
