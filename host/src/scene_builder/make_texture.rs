//! `MakeTexture`, `MakeLatLongEnvironment`, `MakeCubeFaceEnvironment` and
//! `MakeShadow`: the texture
//! files later requests name, made when the request is read (as the RISpec
//! has it).
//! This renderer's texture files are the pictures themselves (TIFF or PNG,
//! mip-mapped when loaded), so making one checks that the picture loads
//! as a texture and writes its bytes under the texture's name (relative
//! names: the picture found on the texture searchpath, the texture written
//! beside the RIB file). The wrap modes, filter and widths are the
//! lookups' own here. `MakeCubeFaceEnvironment` resamples its six faces
//! into a lat-long environment (`crate::cube_face`), written as a float
//! TIFF. `MakeShadow` turns a depth pass's zfile into a
//! shadow map (`crate::shadow_map`), once the passes before it rendered.

use super::options::Options;
use super::output::Output;
use crate::diag::{Diagnostic, Location, RiResult};
use std::path::Path;

pub(super) fn make_texture(
    options: &Options,
    at: &Location,
    picture: &str,
    texture: &str,
) -> RiResult {
    let base = &options.base_dir;
    let Some(source) = crate::texture_file::resolve_texture(picture, &options.texture_path, base)
    else {
        return Err(Diagnostic::error(
            at,
            format!("picture {picture:?} not found (relative names: the texture searchpath, then the RIB file's directory)"),
        ));
    };
    crate::texture_file::load_texture(&source, picture).map_err(|e| Diagnostic::error(at, e))?;
    let target = if Path::new(texture).is_absolute() {
        Path::new(texture).to_path_buf()
    } else {
        base.join(texture)
    };
    if std::fs::canonicalize(&source).ok() == std::fs::canonicalize(&target).ok() {
        return Ok(());
    }
    std::fs::copy(&source, &target).map_err(|e| {
        Diagnostic::error(
            at,
            format!("cannot write the texture {}: {e}", target.display()),
        )
    })?;
    Ok(())
}

/// `MakeCubeFaceEnvironment`: the six face pictures (found as
/// `MakeTexture`'s picture) as the lat-long environment `texture`; a face
/// not there yet (frames before may render it) is a warning.
pub(super) fn make_cube_face_environment(
    options: &Options,
    at: &Location,
    faces: &[String; 6],
    texture: &str,
    fov: f64,
    out: &mut Output,
) -> RiResult {
    let base = &options.base_dir;
    let mut loaded = Vec::with_capacity(6);
    for face in faces {
        let Some(source) = crate::texture_file::resolve_texture(face, &options.texture_path, base)
        else {
            // the frames before this request may render the faces: as
            // MakeShadow's depth map, a face not there yet is a warning
            out.warn(
                at,
                format!("environment {texture:?} not made: its cube face picture {face:?} is not there (relative names: the texture searchpath, then the RIB file's directory; frames before this request may render it); lookups of it give their fill value"),
            );
            return Ok(());
        };
        loaded.push(
            crate::texture_file::load_texture(&source, face)
                .map_err(|e| Diagnostic::error(at, e))?,
        );
    }
    let faces: [reyes_pipeline::Texture; 6] = loaded.try_into().expect("six faces");
    let env = crate::cube_face::cube_to_latlong(&faces, fov, texture)
        .map_err(|e| Diagnostic::error(at, e))?;
    let target = if Path::new(texture).is_absolute() {
        Path::new(texture).to_path_buf()
    } else {
        base.join(texture)
    };
    crate::texture_file::write_texture(&target, &env).map_err(|e| Diagnostic::error(at, e))
}

/// `MakeShadow`: the zfile `picture` (relative names: the RIB file's
/// directory, where a depth pass writes it) as the shadow map `texture`.
/// A picture not there yet is a warning (its lookups are unshadowed): the
/// depth pass that writes it may not have run, as in `reyes view`.
pub(super) fn make_shadow(
    options: &Options,
    at: &Location,
    picture: &str,
    texture: &str,
    out: &mut Output,
) -> RiResult {
    let base = &options.base_dir;
    let place = |name: &str| match Path::new(name).is_absolute() {
        true => Path::new(name).to_path_buf(),
        false => base.join(name),
    };
    let (source, target) = (place(picture), place(texture));
    if !source.is_file() {
        out.warn(
            at,
            format!(
                "shadow map {texture:?} not made: its depth map {} is not there (a depth pass before this request writes it; `reyes render` renders the passes in order); lookups of it are unshadowed",
                source.display()
            ),
        );
        return Ok(());
    }
    crate::shadow_map::make_shadow(&source, &target).map_err(|e| Diagnostic::error(at, e))
}
