//! `reyes maketx`: texture files this renderer reads, made ahead of a
//! render, as prman's `txmake` and Aqsis's `teqser` make theirs. This
//! renderer's textures are TIFF or PNG pictures (mip-mapped when loaded),
//! so a texture is the picture's samples as a 32-bit float TIFF (from a
//! TIFF, PNG or OpenEXR picture, or a zfile); `--envlatl` the same for a
//! lat-long environment; `--envcube` six cube faces (px nx py ny pz nz)
//! resampled into a lat-long environment ([`crate::cube_face`], as
//! `MakeCubeFaceEnvironment` does); `--shadow` a depth pass's zfile as a
//! shadow map ([`crate::shadow_map::make_shadow`], as `MakeShadow` does).

use crate::texture_file::{load_texture, write_texture};
use clap::Args;
use reyes_pipeline::Texture;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Args, Debug)]
pub struct MaketxArgs {
    /// The pictures (one; six with --envcube: px nx py ny pz nz), then the
    /// texture file to write.
    #[arg(required = true, num_args = 2.., value_name = "FILE")]
    pub files: Vec<PathBuf>,
    /// A lat-long environment map (environment()'s: s the longitude from
    /// +x towards +y, t from +z down to -z).
    #[arg(long, conflicts_with_all = ["envcube", "shadow"])]
    pub envlatl: bool,
    /// A cube-face environment from six pictures: px nx py ny pz nz, each
    /// what a camera at the centre sees along that axis.
    #[arg(long, conflicts_with = "shadow")]
    pub envcube: bool,
    /// The cube faces' field of view, in degrees.
    #[arg(long, default_value_t = 90.0, requires = "envcube")]
    pub fov: f64,
    /// A shadow map from a depth pass's zfile.
    #[arg(long)]
    pub shadow: bool,
}

/// Runs `reyes maketx`: 0 done, 1 a file that cannot be read or written,
/// 2 a wrong count of files.
pub fn run(args: &MaketxArgs) -> ExitCode {
    let (inputs, output) = args.files.split_at(args.files.len() - 1);
    let output = &output[0];
    let wanted = if args.envcube { 6 } else { 1 };
    if inputs.len() != wanted {
        eprintln!(
            "reyes maketx: {} takes {wanted} picture{} and the file to write, not {} file{}",
            if args.envcube {
                "--envcube"
            } else {
                "a texture"
            },
            if wanted == 1 { "" } else { "s" },
            args.files.len(),
            if args.files.len() == 1 { "" } else { "s" },
        );
        return ExitCode::from(2);
    }
    match make(args, inputs, output) {
        Ok(note) => {
            if let Some(note) = note {
                eprintln!("reyes maketx: warning: {note}");
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("reyes maketx: {e}");
            ExitCode::from(1)
        }
    }
}

fn make(args: &MaketxArgs, inputs: &[PathBuf], output: &Path) -> Result<Option<String>, String> {
    let name = output.display().to_string();
    if args.shadow {
        crate::shadow_map::make_shadow(&inputs[0], output)?;
        return Ok(None);
    }
    if args.envcube {
        let mut faces = Vec::with_capacity(6);
        for input in inputs {
            faces.push(picture(input)?);
        }
        let faces: [Texture; 6] = faces.try_into().expect("six faces");
        let env = crate::cube_face::cube_to_latlong(&faces, args.fov, &name)?;
        write_texture(output, &env)?;
        return Ok(None);
    }
    let mut texture = picture(&inputs[0])?;
    texture.name = name;
    if texture.shadow.is_some() {
        return Err(format!(
            "{} is a depth map: make a shadow map of it with --shadow",
            inputs[0].display()
        ));
    }
    write_texture(output, &texture)?;
    let note = (args.envlatl && texture.width != 2 * texture.height).then(|| {
        format!(
            "{} is {}x{}: a lat-long environment is usually twice as wide as it is high (it is used as it is)",
            inputs[0].display(),
            texture.width,
            texture.height
        )
    });
    Ok(note)
}

/// A picture's samples: TIFF, PNG or a zfile as textures are read, OpenEXR
/// as images are (RGBA, premultiplied as stored).
fn picture(path: &Path) -> Result<Texture, String> {
    use std::io::Read;
    let mut head = [0u8; 4];
    let read = std::fs::File::open(path).and_then(|mut f| f.read(&mut head));
    read.map_err(|e| format!("{}: {e}", path.display()))?;
    if head == [0x76, 0x2f, 0x31, 0x01] {
        let image = crate::output::read_exr(path)?;
        return Ok(Texture {
            name: path.display().to_string(),
            width: image.width,
            height: image.height,
            channels: 4,
            texels: image.rgba,
            shadow: None,
        });
    }
    load_texture(path, &path.display().to_string())
}
