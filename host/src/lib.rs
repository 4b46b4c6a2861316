//! The reyes host: reads RIB, builds the pipeline's scene, renders it with
//! the GPU pipeline and writes images. The binary is a thin `cli` wrapper.

pub mod cli;
pub mod cube_face;
pub mod display;
pub mod maketx;
pub mod output;
pub mod progress;
pub mod quality;
pub mod ri_api;
pub mod scene_builder;
pub mod shading;
pub mod shadow_map;
pub mod texture_file;
pub mod view;

// The RIB reader is its own crate (`host/rib`); these keep the host's paths.
pub use reyes_rib as rib;
pub use reyes_rib::{basis, diag};
