//! What a build makes: the camera-space scene, its world-space copy for
//! the viewer, and the warnings in source order; with the deduplication of
//! attribute entries that every primitive kind shares.

use super::world::WorldScene;
use crate::diag::{Diagnostic, Location};
use crate::shadow_map::DepthMap;
use reyes_pipeline::{Attributes, Scene, Surface};
use std::collections::{HashMap, HashSet};
use std::path::PathBuf;
use std::sync::Arc;

/// The build's product so far; every part writes here.
#[derive(Default)]
pub(super) struct Output {
    pub scene: Scene,
    /// World-space copies of the patches and lights, kept only when the
    /// build asks for them ([`super::BuildOptions::keep_world`]).
    pub world: Option<WorldScene>,
    pub warnings: Vec<Diagnostic>,
    /// Keys of once-only warnings already given.
    warned: HashSet<String>,
    /// [`attributes_key`] of each `Scene::attributes` entry → its index.
    attribute_index: HashMap<Vec<u32>, u32>,
    /// Depth maps read for blobbies' repelling planes, by file.
    pub depth_maps: HashMap<PathBuf, Result<Arc<DepthMap>, String>>,
}

impl Output {
    pub fn warn(&mut self, at: &Location, message: impl Into<String>) {
        self.warnings.push(Diagnostic::warning(at, message));
    }

    /// Warns once per `key` (a request, shader or parameter name).
    pub fn warn_once(&mut self, key: String, at: &Location, message: String) {
        if self.warned.insert(key) {
            self.warnings.push(Diagnostic::warning(at, message));
        }
    }

    /// The index of `a` in `Scene::attributes`, added if no equal entry is
    /// there yet.
    pub fn attributes_index(&mut self, a: Attributes) -> u32 {
        let key = attributes_key(&a);
        if let Some(&i) = self.attribute_index.get(&key) {
            return i;
        }
        let i = self.scene.attributes.len() as u32;
        self.scene.attributes.push(a);
        self.attribute_index.insert(key, i);
        i
    }
}

/// Every field of `a` as words, floats by their bits: equal keys are
/// identical entries (the renderer cannot tell them apart). Every field is
/// named, so that a new one cannot be left out.
pub(super) fn attributes_key(a: &Attributes) -> Vec<u32> {
    let Attributes {
        surface,
        color,
        opacity,
        shading_rate,
        lights,
        surface_shader,
        displacement,
        atmosphere,
        displacement_bound,
        object_to_camera,
        constant_shading,
        solid,
        trim,
        matte,
        lookups,
    } = a;
    let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let mut key = match *surface {
        Surface::Plastic {
            ka,
            kd,
            ks,
            roughness,
            specular_color: c,
        } => [vec![0], bits(&[ka, kd, ks, roughness]), bits(&c)].concat(),
        Surface::Matte { ka, kd } => [vec![1], bits(&[ka, kd])].concat(),
        Surface::Constant => vec![2],
        Surface::DefaultSurface => vec![3],
    };
    key.extend(bits(color));
    key.extend(bits(opacity));
    key.push(shading_rate.to_bits());
    key.push(lights.len() as u32);
    key.extend(lights);
    for shader in [surface_shader, displacement, atmosphere] {
        key.extend(match shader {
            Some(i) => [1, *i],
            None => [0, 0],
        });
    }
    key.push(displacement_bound.to_bits());
    key.extend(object_to_camera.iter().flat_map(|c| bits(c)));
    key.push(u32::from(*constant_shading));
    key.push(reyes_pipeline::solid::material_word(*solid));
    key.push(u32::from(*matte));
    key.extend(match *trim {
        Some((set, keep_inside)) => [1 + u32::from(keep_inside), set],
        None => [0, 0],
    });
    for l in lookups {
        use reyes_pipeline::ParamSpace;
        let space = match l.space {
            ParamSpace::None => 0,
            ParamSpace::Point => 1,
            ParamSpace::Vector => 2,
            ParamSpace::Normal => 3,
            ParamSpace::Matrix => 4,
        };
        key.extend([l.ty, l.name, space, l.words.len() as u32]);
        key.extend(&l.words);
    }
    key
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn attribute_entries_differing_in_any_field_are_kept_apart() {
        let base = Attributes::default();
        let variants = [
            Attributes {
                surface: Surface::PLASTIC,
                ..base.clone()
            },
            Attributes {
                color: [1.0, 1.0, 0.5],
                ..base.clone()
            },
            Attributes {
                lights: vec![0],
                ..base.clone()
            },
            Attributes {
                surface_shader: Some(0),
                ..base.clone()
            },
            Attributes {
                displacement: Some(0),
                ..base.clone()
            },
            Attributes {
                atmosphere: Some(0),
                ..base.clone()
            },
            Attributes {
                constant_shading: true,
                ..base.clone()
            },
            Attributes {
                matte: true,
                ..base.clone()
            },
            Attributes {
                trim: Some((0, true)),
                ..base.clone()
            },
            Attributes {
                trim: Some((0, false)),
                ..base.clone()
            },
            Attributes {
                solid: Some(reyes_pipeline::SolidLeaf {
                    solid: 0,
                    leaf: 0,
                    inward: false,
                }),
                ..base.clone()
            },
            Attributes {
                // -0 == 0 as floats, but not as bits.
                displacement_bound: -0.0,
                ..base.clone()
            },
        ];
        let mut out = Output::default();
        assert_eq!(out.attributes_index(base.clone()), 0);
        for (i, v) in variants.into_iter().enumerate() {
            assert_eq!(out.attributes_index(v.clone()), i as u32 + 1);
            assert_eq!(out.attributes_index(v), i as u32 + 1, "deduplicated");
        }
        assert_eq!(out.attributes_index(base), 0);
    }
}
