//! The wgpu side: device setup, buffers, the megakernel and multipass drivers.

use crate::{Image, RenderSettings, RenderStats, Scene};
use std::fmt;

/// One rendered frame.
#[derive(Clone, Debug)]
pub struct Frame {
    pub image: Image,
    pub stats: RenderStats,
}

#[derive(Debug)]
pub enum RenderError {
    /// No usable GPU adapter; the message says how to get one.
    NoAdapter(String),
    /// The device refused a request (out of memory, lost device, ...).
    Device(String),
    /// The scene cannot be rendered as given.
    Scene(String),
}

impl fmt::Display for RenderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RenderError::NoAdapter(m) | RenderError::Device(m) | RenderError::Scene(m) => {
                f.write_str(m)
            }
        }
    }
}

impl std::error::Error for RenderError {}

/// Owns the GPU device and the compiled pipelines; renders frames.
pub struct Renderer {
    _private: (),
}

impl Renderer {
    pub fn new() -> Result<Renderer, RenderError> {
        Err(RenderError::NoAdapter("GPU pipeline under construction".into()))
    }

    pub fn render(
        &mut self,
        _scene: &Scene,
        _settings: &RenderSettings,
    ) -> Result<Frame, RenderError> {
        Err(RenderError::Device("GPU pipeline under construction".into()))
    }
}
