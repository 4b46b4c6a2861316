//! Textures as the pipeline samples them: decoded texels (the host reads
//! the files), mip pyramids, the GPU packing and a CPU reference of the
//! filter.

/// One decoded texture image, level 0 only; the pipeline builds the mips.
#[derive(Clone, Debug, PartialEq)]
pub struct Texture {
    /// The name shaders use (`texture("grid.tif")`), as given in the RIB or
    /// shader, before searchpath resolution.
    pub name: String,
    pub width: u32,
    pub height: u32,
    /// 1 to 4.
    pub channels: u32,
    /// Row-major, top row first, channels interleaved, in 0..1 for integer
    /// formats.
    pub texels: Vec<f32>,
}
