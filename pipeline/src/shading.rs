//! Compiled shader code and shader instances as the pipeline links them.
//!
//! The host turns rslc bundles (WGSL text plus a manifest) into these
//! structs; the pipeline splices the WGSL into its megakernel (see
//! `gpu/link.rs`) and knows nothing of RSL syntax or files. Every value here
//! is already in camera space.
//!
//! Matrices (`[[f32; 4]; 4]`) are stored as **columns**, `m[c][r]`, as
//! glam's `to_cols_array_2d` gives them, and transform column vectors:
//! `p' = M * (p, 1)`, so `m[3]` holds the translation.

/// What a shader is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ShaderKind {
    Surface,
    Displacement,
    Light,
}

/// The type of one parameter word group (an array repeats it).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ParamType {
    /// `float`: one `f32` word.
    Float,
    /// `color`, `point`, `vector`, `normal`: three `f32` words.
    Triple,
    /// `matrix`: sixteen `f32` words, RSL row-major.
    Matrix,
    /// `string`: one word, the FNV-1a 32 hash.
    String,
}

impl ParamType {
    pub fn words(self) -> u32 {
        match self {
            ParamType::Float | ParamType::String => 1,
            ParamType::Triple => 3,
            ParamType::Matrix => 16,
        }
    }
}

/// One parameter of a shader's block: where it lives and the WGSL function
/// that reads it (inline mode replaces that function by a constant).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct ParamSlot {
    pub name: String,
    pub accessor: String,
    pub ty: ParamType,
    /// `Some(n)` for arrays: the accessor takes an element index.
    pub array_length: Option<u32>,
    /// Word offset in the block.
    pub offset: u32,
    /// Output parameters are locals: inline mode still folds their initial
    /// value.
    pub output: bool,
}

/// One compiled shader (one `sh_<name>.wgsl` of a bundle).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct ShaderCode {
    pub name: String,
    pub kind: ShaderKind,
    /// The WGSL entry function, `sh_<name>`.
    pub entry: String,
    /// The shader file: its accessors and its entry function.
    pub wgsl: String,
    pub params: Vec<ParamSlot>,
    pub param_words: u32,
    /// The RSL globals the shader reads (`P`, `N`, `dPdu`, `s`, ...).
    pub globals_read: Vec<String>,
    pub needs_derivatives: bool,
    /// "fnv1a64:..." of the source and the compiler that made the code: the
    /// pipeline cache key of the shader.
    pub source_hash: String,
}

/// A shader with its parameter values: one `Surface`, `Displacement` or
/// `LightSource` request.
#[derive(Clone, Debug, PartialEq)]
pub struct ShaderInstance {
    /// Index into [`ShaderLibrary::shaders`].
    pub code: u32,
    /// The parameter block: `param_words` words, values in camera space.
    pub params: Vec<u32>,
    /// "shader" space to camera space (the transform when the shader was
    /// declared), RSL convention: column-vector matrix, `m * p`.
    pub shader_to_camera: [[f32; 4]; 4],
    /// Light categories (`__category`, split at commas) as FNV-1a 32 hashes.
    pub categories: Vec<u32>,
}

/// The shader code a scene links and the runtime library it needs.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ShaderLibrary {
    /// The runtime library WGSL (`runtime.wgsl` of the bundles).
    pub runtime: String,
    pub shaders: Vec<ShaderCode>,
    pub instances: Vec<ShaderInstance>,
}

/// Coordinate systems a shader may name, each as a matrix to camera space
/// (column-vector convention: `m * vec4(p, 1)`, projective ones divide).
#[derive(Clone, Debug, PartialEq)]
pub struct Spaces {
    pub world_to_camera: [[f32; 4]; 4],
    /// `CoordinateSystem` names as FNV-1a 32 hashes, with their matrices.
    pub named: Vec<(u32, [[f32; 4]; 4])>,
}

impl Default for Spaces {
    fn default() -> Self {
        Spaces {
            world_to_camera: IDENTITY,
            named: Vec::new(),
        }
    }
}

pub const IDENTITY: [[f32; 4]; 4] = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
];

/// FNV-1a 32 of a string's UTF-8 bytes: how strings reach shaders.
pub fn string_hash(s: &str) -> u32 {
    let mut h: u32 = 0x811c_9dc5;
    for b in s.bytes() {
        h ^= b as u32;
        h = h.wrapping_mul(0x0100_0193);
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn string_hash_matches_the_abi() {
        assert_eq!(string_hash(""), 0x811c9dc5);
        assert_eq!(string_hash("world"), 0x37a3e893);
    }
}
