//! `reyes maketx` and `MakeCubeFaceEnvironment` as a user runs them: six
//! cube faces of one colour each become a lat-long environment whose
//! directions see their face's colour, in the file and through
//! `environment()` in a render; an OpenEXR picture becomes a TIFF texture
//! with its samples; a zfile becomes a shadow map; bad input is an error
//! with a non-zero exit, never a panic.

mod common;

use common::temp_dir;
use reyes::cube_face::latlong_direction;
use reyes::texture_file::{load_texture, write_texture};
use reyes_pipeline::Texture;
use std::path::Path;
use std::process::{Command, Output};

fn reyes_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_reyes"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run reyes")
}

/// The faces px nx py ny pz nz, with their colours.
const FACES: [(&str, [f32; 3]); 6] = [
    ("px.tif", [1.0, 0.0, 0.0]),
    ("nx.tif", [0.0, 1.0, 1.0]),
    ("py.tif", [0.0, 1.0, 0.0]),
    ("ny.tif", [1.0, 0.0, 1.0]),
    ("pz.tif", [0.0, 0.0, 1.0]),
    ("nz.tif", [1.0, 1.0, 0.0]),
];

fn write_faces(dir: &Path, n: u32) {
    for (name, colour) in FACES {
        let texels = (0..n * n).flat_map(|_| colour).collect();
        let face = Texture {
            name: name.into(),
            width: n,
            height: n,
            channels: 3,
            texels,
            shadow: None,
        };
        write_texture(&dir.join(name), &face).unwrap();
    }
}

/// The colour the faces give direction `d`: its dominant axis's face.
fn face_colour(d: glam::DVec3) -> [f32; 3] {
    let a = d.abs();
    let k = if a.x >= a.y && a.x >= a.z {
        usize::from(d.x < 0.0)
    } else if a.y >= a.z {
        2 + usize::from(d.y < 0.0)
    } else {
        4 + usize::from(d.z < 0.0)
    };
    FACES[k].1
}

#[test]
fn cube_faces_become_a_lat_long_environment() {
    let dir = temp_dir("maketx-cube");
    write_faces(&dir, 16);
    let mut args = vec!["maketx", "--envcube"];
    args.extend(FACES.map(|f| f.0));
    args.push("env.tif");
    let o = reyes_in(&dir, &args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let env = load_texture(&dir.join("env.tif"), "env.tif").unwrap();
    assert_eq!((env.width, env.height, env.channels), (64, 32, 3));
    // every texel well inside a face has the face's colour
    let mut checked = 0;
    for j in 0..32 {
        for i in 0..64 {
            let d = latlong_direction((i as f64 + 0.5) / 64.0, (j as f64 + 0.5) / 32.0);
            let mut sorted = d.abs().to_array();
            sorted.sort_by(f64::total_cmp);
            if sorted[2] - sorted[1] < 0.2 {
                continue; // near an edge, where faces blend
            }
            let got = &env.texels[(j * 64 + i) * 3..][..3];
            assert_eq!(got, face_colour(d), "texel {i} {j} ({d})");
            checked += 1;
        }
    }
    assert!(checked > 1000, "{checked}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn make_cube_face_environment_feeds_environment_lookups() {
    let dir = temp_dir("maketx-rib");
    write_faces(&dir, 16);
    std::fs::write(
        dir.join("envlook.sl"),
        "surface envlook(string name = \"\"; vector dir = vector(1, 0, 0);)\n{\n    Ci = environment(name, dir);\n    Oi = 1;\n}\n",
    )
    .unwrap();
    // one 4x1 strip per direction: +x, -y, +z, -z (in world space, which
    // is camera space here)
    let mut strips = String::new();
    for (k, d) in ["1 0 0", "0 -1 0", "0 0 1", "0 0 -1"].iter().enumerate() {
        let x0 = k as f64 * 0.25;
        let x1 = x0 + 0.25;
        strips.push_str(&format!(
            "AttributeBegin\nSurface \"envlook\" \"name\" \"cube.tif\" \"vector dir\" [{d}]\n\
             Patch \"bilinear\" \"P\" [{x0} 0 0  {x1} 0 0  {x0} 1 0  {x1} 1 0]\nAttributeEnd\n"
        ));
    }
    let rib = format!(
        "MakeCubeFaceEnvironment \"px.tif\" \"nx.tif\" \"py.tif\" \"ny.tif\" \"pz.tif\" \"nz.tif\" \"cube.tif\" 90 \"gaussian\" 2 2\n\
         Option \"searchpath\" \"shader\" [\".:@\"]\nDisplay \"out.tif\" \"file\" \"rgb\"\nFormat 16 4 1\n\
         Quantize \"rgba\" 0 0 0 0\nProjection \"orthographic\"\nScreenWindow 0 1 0 0.25\nTranslate 0 0 5\n\
         WorldBegin\n{strips}WorldEnd\n"
    );
    std::fs::write(dir.join("env.rib"), rib).unwrap();
    let o = reyes_in(&dir, &["render", "env.rib"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success() && !err.contains("warning"), "{err}");
    let image = reyes::output::read_image(&dir.join("out.tif")).unwrap();
    for (k, want) in [FACES[0].1, FACES[3].1, FACES[4].1, FACES[5].1]
        .iter()
        .enumerate()
    {
        let x = k * 4 + 2;
        let p = &image.rgba[(2 * 16 + x) * 4..][..3];
        let close = p.iter().zip(want).all(|(a, b)| (a - b).abs() < 0.02);
        assert!(close, "strip {k}: {p:?}, expected {want:?}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_exr_picture_becomes_a_tiff_texture_and_a_zfile_a_shadow_map() {
    let dir = temp_dir("maketx-exr");
    let mut image = reyes_pipeline::Image::new(3, 2);
    for (i, v) in image.rgba.iter_mut().enumerate() {
        *v = i as f32 * 0.125;
    }
    reyes::output::write_image(&dir.join("in.exr"), &image, "rgba", true).unwrap();
    let o = reyes_in(&dir, &["maketx", "in.exr", "tex.tif"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let tex = load_texture(&dir.join("tex.tif"), "tex.tif").unwrap();
    assert_eq!((tex.width, tex.height, tex.channels), (3, 2, 4));
    assert_eq!(tex.texels, image.rgba);
    // a zfile: MakeShadow's conversion
    let map = reyes::shadow_map::DepthMap {
        width: 2,
        height: 2,
        depths: vec![1.0, 2.0, 3.0, f32::INFINITY],
        camera: reyes_pipeline::texture::ShadowProjection {
            world_to_camera: glam::DMat4::IDENTITY,
            world_to_screen: glam::DMat4::IDENTITY,
        },
    };
    reyes::shadow_map::write_zfile(&dir.join("d.z"), &map).unwrap();
    let o = reyes_in(&dir, &["maketx", "--shadow", "d.z", "d.shd"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let shd = load_texture(&dir.join("d.shd"), "d.shd").unwrap();
    assert!(shd.shadow.is_some());
    assert_eq!(shd.texels, map.depths);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let dir = temp_dir("maketx-bad");
    write_faces(&dir, 8);
    std::fs::write(dir.join("junk.tif"), b"not a picture").unwrap();
    for (args, code, says) in [
        (
            vec!["maketx", "--envcube", "px.tif", "out.tif"],
            2,
            "takes 6 pictures",
        ),
        (vec!["maketx", "junk.tif", "out.tif"], 1, "junk.tif"),
        (vec!["maketx", "missing.tif", "out.tif"], 1, "missing.tif"),
        (vec!["maketx", "--shadow", "px.tif", "out.shd"], 1, "px.tif"),
    ] {
        let o = reyes_in(&dir, &args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(code), "{args:?}: {err}");
        assert!(
            err.contains(says) && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
