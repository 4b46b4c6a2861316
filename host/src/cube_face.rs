//! Cube-face environments (RISpec `MakeCubeFaceEnvironment`): six pictures
//! of the world seen from one point along +x, -x, +y, -y, +z and -z, each
//! with a field of view `fov` (degrees, 90 for faces that meet), made
//! into the lat-long environment `environment()` reads here
//! (`rsl_tex_latlong` in `pipeline/shaders/texture.wgsl`: s the longitude
//! from +x towards +y, t the colatitude from +z).
//!
//! Each face is what RenderMan's left-handed camera sees looking along its
//! axis (the RISpec's orientation, as Aqsis samples it): looking along +z
//! x is right and y up; along -z, -x right and y up; along +x, -z right;
//! along -x, +z right (y up for both); along +y, x right and -z up; along
//! -y, x right and +z up. The lat-long map has 4N x 2N texels for faces of
//! N (the faces' density at the equator); each texel averages 2x2
//! bilinear samples of the face its direction points into.

use glam::DVec3;
use reyes_pipeline::Texture;

/// (forward, right, up) of each face, in the order px nx py ny pz nz.
const FACES: [(DVec3, DVec3, DVec3); 6] = [
    (DVec3::X, DVec3::NEG_Z, DVec3::Y),
    (DVec3::NEG_X, DVec3::Z, DVec3::Y),
    (DVec3::Y, DVec3::X, DVec3::NEG_Z),
    (DVec3::NEG_Y, DVec3::X, DVec3::Z),
    (DVec3::Z, DVec3::X, DVec3::Y),
    (DVec3::NEG_Z, DVec3::NEG_X, DVec3::Y),
];

/// The face (px nx py ny pz nz index) direction `d` points into and its
/// place on the face, (0, 0) the top-left corner and (1, 1) the
/// bottom-right, for faces of field of view `fov` degrees.
pub fn face_coordinates(d: DVec3, fov: f64) -> (usize, [f64; 2]) {
    let a = d.abs();
    let face = if a.x >= a.y && a.x >= a.z {
        usize::from(d.x < 0.0)
    } else if a.y >= a.z {
        2 + usize::from(d.y < 0.0)
    } else {
        4 + usize::from(d.z < 0.0)
    };
    let (forward, right, up) = FACES[face];
    let cot = 1.0 / (fov.to_radians() / 2.0).tan();
    let along = d.dot(forward);
    let u = 0.5 + 0.5 * cot * d.dot(right) / along;
    let v = 0.5 - 0.5 * cot * d.dot(up) / along;
    (face, [u, v])
}

/// The direction of lat-long texel coordinates (s, t) (0..1 each).
pub fn latlong_direction(s: f64, t: f64) -> DVec3 {
    let (phi, theta) = (2.0 * std::f64::consts::PI * s, std::f64::consts::PI * t);
    DVec3::new(
        theta.sin() * phi.cos(),
        theta.sin() * phi.sin(),
        theta.cos(),
    )
}

/// The lat-long environment named `name` of the cube faces `faces` (px nx
/// py ny pz nz), of field of view `fov` degrees. The faces must be square,
/// of one size and one channel count.
pub fn cube_to_latlong(faces: &[Texture; 6], fov: f64, name: &str) -> Result<Texture, String> {
    const ORDER: [&str; 6] = ["px", "nx", "py", "ny", "pz", "nz"];
    let first = &faces[0];
    for (f, label) in faces.iter().zip(ORDER) {
        if f.width != f.height {
            return Err(format!(
                "cube face {label} ({:?}) is {}x{}: faces must be square",
                f.name, f.width, f.height
            ));
        }
        if (f.width, f.channels) != (first.width, first.channels) {
            return Err(format!(
                "cube face {label} ({:?}) is {}x{} with {} channels, face px {}x{} with {}: the faces must agree",
                f.name, f.width, f.height, f.channels, first.width, first.height, first.channels
            ));
        }
    }
    if !(fov.is_finite() && fov > 0.0 && fov < 180.0) {
        return Err(format!(
            "the cube faces' field of view must be between 0 and 180 degrees, not {fov}"
        ));
    }
    let n = first.width as usize;
    let ch = first.channels as usize;
    let (w, h) = (4 * n, 2 * n);
    let mut texels = vec![0f32; w * h * ch];
    let mut sample = vec![0f64; ch];
    for j in 0..h {
        for i in 0..w {
            let out = &mut texels[(j * w + i) * ch..][..ch];
            sample.iter_mut().for_each(|x| *x = 0.0);
            for (di, dj) in [(0.25, 0.25), (0.75, 0.25), (0.25, 0.75), (0.75, 0.75)] {
                let d = latlong_direction((i as f64 + di) / w as f64, (j as f64 + dj) / h as f64);
                let (face, [u, v]) = face_coordinates(d, fov);
                bilinear(&faces[face], u, v, &mut sample);
            }
            for (o, s) in out.iter_mut().zip(&sample) {
                *o = (s / 4.0) as f32;
            }
        }
    }
    Ok(Texture {
        name: name.to_string(),
        width: w as u32,
        height: h as u32,
        channels: first.channels,
        texels,
        shadow: None,
    })
}

/// Adds the bilinear sample of `tex` at (u, v) (0..1 over the picture,
/// clamped at its edges) to `acc`.
fn bilinear(tex: &Texture, u: f64, v: f64, acc: &mut [f64]) {
    let (w, h, ch) = (
        tex.width as usize,
        tex.height as usize,
        tex.channels as usize,
    );
    let x = (u * w as f64 - 0.5).clamp(0.0, (w - 1) as f64);
    let y = (v * h as f64 - 0.5).clamp(0.0, (h - 1) as f64);
    let (x0, y0) = (x.floor() as usize, y.floor() as usize);
    let (x1, y1) = ((x0 + 1).min(w - 1), (y0 + 1).min(h - 1));
    let (fx, fy) = (x - x0 as f64, y - y0 as f64);
    let at = |x: usize, y: usize, c: usize| f64::from(tex.texels[(y * w + x) * ch + c]);
    for (c, a) in acc.iter_mut().enumerate() {
        let top = at(x0, y0, c) * (1.0 - fx) + at(x1, y0, c) * fx;
        let bottom = at(x0, y1, c) * (1.0 - fx) + at(x1, y1, c) * fx;
        *a += top * (1.0 - fy) + bottom * fy;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A face of `n` texels whose colour is the direction through each
    /// texel centre (normalised, mapped to 0..1).
    fn face(k: usize, n: u32, fov: f64) -> Texture {
        let (forward, right, up) = FACES[k];
        let half = (fov.to_radians() / 2.0).tan();
        let mut texels = Vec::new();
        for y in 0..n {
            for x in 0..n {
                let u = (f64::from(x) + 0.5) / f64::from(n) * 2.0 - 1.0;
                let v = 1.0 - (f64::from(y) + 0.5) / f64::from(n) * 2.0;
                let d = (forward + right * u * half + up * v * half).normalize();
                texels.extend([d.x, d.y, d.z].map(|c| (c * 0.5 + 0.5) as f32));
            }
        }
        Texture {
            name: format!("face{k}"),
            width: n,
            height: n,
            channels: 3,
            texels,
            shadow: None,
        }
    }

    #[test]
    fn each_lat_long_texel_holds_its_own_direction() {
        for fov in [90.0, 95.0] {
            let faces: [Texture; 6] = std::array::from_fn(|k| face(k, 32, fov));
            let env = cube_to_latlong(&faces, fov, "env").unwrap();
            assert_eq!((env.width, env.height, env.channels), (128, 64, 3));
            let mut worst = 0f64;
            for j in 0..64 {
                for i in 0..128 {
                    let d = latlong_direction((i as f64 + 0.5) / 128.0, (j as f64 + 0.5) / 64.0);
                    let t = &env.texels[(j * 128 + i) * 3..][..3];
                    let got = DVec3::new(t[0].into(), t[1].into(), t[2].into()) * 2.0 - DVec3::ONE;
                    worst = worst.max(got.normalize().angle_between(d));
                }
            }
            // averaged samples of a 32-texel face: within about a texel
            // (90 / 32 degrees)
            assert!(
                worst.to_degrees() < 3.0,
                "fov {fov}: {} degrees",
                worst.to_degrees()
            );
        }
    }

    #[test]
    fn the_face_axes_are_the_rispec_cameras() {
        // the centre of each face looks along its axis; a direction up
        // and right of +z lands up (small v) and right (large u) on pz
        let (f, [u, v]) = face_coordinates(DVec3::new(0.2, 0.1, 1.0), 90.0);
        assert_eq!(f, 4);
        assert!(u > 0.5 && v < 0.5, "{u} {v}");
        // looking along -z, +x is on the left
        let (f, [u, _]) = face_coordinates(DVec3::new(0.2, 0.0, -1.0), 90.0);
        assert_eq!(f, 5);
        assert!(u < 0.5);
        // looking along +y, -z is up
        let (f, [_, v]) = face_coordinates(DVec3::new(0.0, 1.0, -0.3), 90.0);
        assert_eq!(f, 2);
        assert!(v < 0.5);
        // looking along -y, +z is up and +x right
        let (f, [u, v]) = face_coordinates(DVec3::new(0.2, -1.0, 0.3), 90.0);
        assert_eq!(f, 3);
        assert!(u > 0.5 && v < 0.5, "{u} {v}");
        // looking along +x, -z is right and +y up; along -x, +z is right
        let (f, [u, v]) = face_coordinates(DVec3::new(1.0, 0.2, -0.3), 90.0);
        assert_eq!(f, 0);
        assert!(u > 0.5 && v < 0.5, "{u} {v}");
        let (f, [u, _]) = face_coordinates(DVec3::new(-1.0, 0.0, 0.3), 90.0);
        assert_eq!(f, 1);
        assert!(u > 0.5, "{u}");
        // exact places: 45 degrees off the axis is the face's edge
        let (_, [u, v]) = face_coordinates(DVec3::new(1.0, 0.0, -1.0), 90.0);
        assert!(
            (u - 1.0).abs() < 1e-12 && (v - 0.5).abs() < 1e-12,
            "{u} {v}"
        );
    }

    #[test]
    fn the_environment_is_written_and_read_back_as_it_is() {
        let faces: [Texture; 6] = std::array::from_fn(|k| face(k, 4, 90.0));
        let env = cube_to_latlong(&faces, 90.0, "env.tif").unwrap();
        let dir = std::env::temp_dir().join(format!("reyes-cube-face-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("env.tif");
        crate::texture_file::write_texture(&path, &env).unwrap();
        let back = crate::texture_file::load_texture(&path, "env.tif").unwrap();
        assert_eq!(back, env);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn faces_that_disagree_are_refused() {
        let mut faces: [Texture; 6] = std::array::from_fn(|k| face(k, 8, 90.0));
        faces[3] = face(3, 4, 90.0);
        let e = cube_to_latlong(&faces, 90.0, "env").unwrap_err();
        assert!(e.contains("ny") && e.contains("must agree"), "{e}");
        let faces: [Texture; 6] = std::array::from_fn(|k| face(k, 8, 90.0));
        assert!(cube_to_latlong(&faces, 180.0, "env").is_err());
    }
}
