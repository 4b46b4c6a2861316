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
    /// `Atmosphere` (and `Interior`/`Exterior`): run per grid point after
    /// the surface, on its Ci and Oi.
    Volume,
    /// `Imager`: run over the final pixels ([`ImagerProgram`]), never in
    /// a scene's [`ShaderLibrary`].
    Imager,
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
        use reyes_shaderlibs::abi;
        match self {
            ParamType::Float | ParamType::String => abi::SCALAR_WORDS,
            ParamType::Triple => abi::TRIPLE_WORDS,
            ParamType::Matrix => abi::MATRIX_WORDS,
        }
    }
}

/// How a parameter's value follows a change of camera: points by the whole
/// matrix, vectors by its linear part, normals by the inverse transpose,
/// matrices by composition; colours, floats and strings not at all.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum ParamSpace {
    #[default]
    None,
    Point,
    Vector,
    Normal,
    Matrix,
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
    pub space: ParamSpace,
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
    /// Where each of its loops is (`file:line:col`, the manifest's
    /// `loops`), for the warning when one is cut at the loop budget.
    pub loops: Vec<String>,
    /// The other shaders' parameters it reads by message passing: the
    /// kind of shader (`Light` for `lightsource()`, `Volume` for
    /// `atmosphere()`) and the parameter's name.
    pub messages: Vec<(ShaderKind, String)>,
    /// The names it asks `attribute()` for: the host gives primitives
    /// those of their attributes ([`crate::Attributes::lookups`]).
    pub attributes: Vec<String>,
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
    /// Word offsets of the parameters some primitive feeds from its
    /// primitive variables ([`PrimvarBinding`]): inline mode reads them
    /// from the buffer rather than folding the block's value.
    pub primvar_params: Vec<u32>,
}

/// [`PrimvarBinding::instance`] of a binding that feeds a shading global
/// rather than a shader parameter (a standard variable, `Cs`, `Os`, `s`
/// or `t`, of a class the record's own corner values cannot hold); its
/// `offset` is one of the `GLOBAL_*` below.
pub const GLOBAL_BINDING: u32 = u32::MAX;
pub const GLOBAL_CS: u32 = 0;
pub const GLOBAL_OS: u32 = 1;
pub const GLOBAL_S: u32 = 2;
pub const GLOBAL_T: u32 = 3;

/// Which primitive record a [`PrimvarBinding`] belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PrimitiveRef {
    /// `Scene::patches[i]`.
    Patch(u32),
    /// `Scene::quadrics[i]`.
    Quadric(u32),
    /// `Scene::bezier_nets[i]`: 4 corner values, or the net's own
    /// (degree u + 1) x (degree v + 1) Bezier control values (u fastest;
    /// on a rational net divided by the control weights, like `P`).
    Net(u32),
    /// Every face of `Scene::subdivision_meshes[mesh]`: one value per
    /// element of `class` (per vertex, face or face-vertex, as the
    /// mesh's `st`), refined with the mesh (`crate::subdiv_gpu`).
    Mesh {
        mesh: u32,
        class: crate::subdiv_mesh::Interpolation,
    },
}

/// A primitive variable bound to the shader parameter of its name (RISpec:
/// primitive variables override shader parameters): over its primitive,
/// the parameter takes the variable's interpolated value instead of the
/// instance's.
#[derive(Clone, Debug, PartialEq)]
pub struct PrimvarBinding {
    pub primitive: PrimitiveRef,
    /// The shader instance and the parameter's first word in its block.
    pub instance: u32,
    pub offset: u32,
    /// Per component (1 for a float, 3 for a triple, in camera space):
    /// 4 values at the patch's own (u, v) corners 00, 10, 01, 11
    /// (bilinear), or 16 bicubic Bezier control values (u fastest); a net's
    /// and a mesh's as [`PrimitiveRef`] says.
    pub values: Vec<Vec<f32>>,
    /// How the values move with the camera: `Point`, `Vector`, `Normal`
    /// (triples), or `None` (floats and colours).
    pub space: ParamSpace,
}

/// An RSL imager shader with its parameter values, run over a frame's
/// final pixels by [`crate::Renderer::run_imager`].
#[derive(Clone, Debug, PartialEq)]
pub struct ImagerProgram {
    pub code: ShaderCode,
    /// The parameter block (`code.param_words` words).
    pub params: Vec<u32>,
    /// The runtime library WGSL its bundle was compiled with.
    pub runtime: String,
    /// Whether the shader assigns `alpha`, and `Oi`: the pixel's alpha is
    /// the shader's `alpha` where it assigns it, else the mean of its `Oi`
    /// where it assigns that (as Aqsis, 3delight and BMRT take it), else
    /// the rendered one.
    pub writes_alpha: bool,
    pub writes_oi: bool,
}

/// The shader code a scene links and the runtime library it needs.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ShaderLibrary {
    /// The runtime library WGSL (`runtime.wgsl` of the bundles).
    pub runtime: String,
    pub shaders: Vec<ShaderCode>,
    pub instances: Vec<ShaderInstance>,
}

impl ShaderLibrary {
    /// Re-expresses every instance for a camera moved by `relative` (new
    /// camera space from old): parameter values and shader spaces. The
    /// instances in `fixed` (declared before `WorldBegin`) stay.
    pub fn move_camera(&mut self, relative: glam::DMat4, fixed: &[u32]) {
        let normal = relative.inverse().transpose();
        for (k, inst) in self.instances.iter_mut().enumerate() {
            if fixed.contains(&(k as u32)) {
                continue;
            }
            inst.shader_to_camera = apply(relative, inst.shader_to_camera);
            let Some(code) = self.shaders.get(inst.code as usize) else {
                continue;
            };
            for p in &code.params {
                let n = p.ty.words() as usize;
                for e in 0..p.array_length.unwrap_or(1) as usize {
                    let at = p.offset as usize + e * n;
                    let Some(words) = inst.params.get_mut(at..at + n) else {
                        continue;
                    };
                    let f = |i: usize| f32::from_bits(words[i]) as f64;
                    let moved: Option<Vec<f32>> = match p.space {
                        ParamSpace::None => None,
                        ParamSpace::Point => {
                            let v = relative.transform_point3(glam::DVec3::new(f(0), f(1), f(2)));
                            Some(vec![v.x as f32, v.y as f32, v.z as f32])
                        }
                        ParamSpace::Vector | ParamSpace::Normal => {
                            let m = if p.space == ParamSpace::Normal {
                                normal
                            } else {
                                relative
                            };
                            let v = m.transform_vector3(glam::DVec3::new(f(0), f(1), f(2)));
                            Some(vec![v.x as f32, v.y as f32, v.z as f32])
                        }
                        ParamSpace::Matrix => {
                            // RSL row-major words = the columns of the GPU matrix
                            let mut cols = [[0f32; 4]; 4];
                            for (i, c) in cols.as_flattened_mut().iter_mut().enumerate() {
                                *c = f32::from_bits(words[i]);
                            }
                            Some(apply(relative, cols).as_flattened().to_vec())
                        }
                    };
                    if let Some(values) = moved {
                        for (w, v) in words.iter_mut().zip(values) {
                            *w = v.to_bits();
                        }
                    }
                }
            }
        }
    }
}

/// `relative * m` for a column-stored matrix.
pub fn apply(relative: glam::DMat4, m: [[f32; 4]; 4]) -> [[f32; 4]; 4] {
    let m = glam::DMat4::from_cols_array_2d(&m.map(|c| c.map(f64::from)));
    (relative * m)
        .to_cols_array_2d()
        .map(|c| c.map(|x| x as f32))
}

/// Coordinate systems a shader may name, each as a matrix to camera space
/// (column-vector convention: `m * vec4(p, 1)`, projective ones divide).
#[derive(Clone, Debug, PartialEq)]
pub struct Spaces {
    pub world_to_camera: [[f32; 4]; 4],
    /// `CoordinateSystem` names as FNV-1a 32 hashes, with their matrices.
    pub named: Vec<(u32, [[f32; 4]; 4])>,
}

impl Spaces {
    /// Camera → world: the space shadow lookups' points are in, to the
    /// world their maps' cameras are given in.
    pub fn camera_to_world(&self) -> glam::DMat4 {
        let m = self.world_to_camera.map(|c| c.map(f64::from));
        glam::DMat4::from_cols_array_2d(&m).inverse()
    }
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

/// FNV-1a 32 of a string's UTF-8 bytes: how strings reach shaders (the
/// ABI's, from `shaderlibs`).
pub use reyes_shaderlibs::hash::string_hash;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moving_the_camera_moves_points_and_spaces_not_colours() {
        let slot = |name: &str, offset, space| ParamSlot {
            name: name.into(),
            accessor: format!("sh_x__p_{name}"),
            ty: ParamType::Triple,
            array_length: None,
            offset,
            output: false,
            space,
        };
        let mut lib = ShaderLibrary {
            shaders: vec![ShaderCode {
                name: "x".into(),
                kind: ShaderKind::Light,
                entry: "sh_x".into(),
                wgsl: String::new(),
                params: vec![
                    slot("from", 0, ParamSpace::Point),
                    slot("dir", 3, ParamSpace::Vector),
                    slot("colour", 6, ParamSpace::None),
                ],
                param_words: 9,
                globals_read: vec![],
                needs_derivatives: false,
                source_hash: String::new(),
                loops: vec![],
                messages: vec![],
                attributes: vec![],
            }],
            instances: vec![ShaderInstance {
                code: 0,
                params: [1.0f32, 2.0, 3.0, 0.0, 0.0, 1.0, 0.5, 0.5, 0.5]
                    .map(f32::to_bits)
                    .to_vec(),
                shader_to_camera: IDENTITY,
                categories: vec![],
                primvar_params: vec![],
            }],
            ..Default::default()
        };
        let mut fixed = lib.clone();
        let m = glam::DMat4::from_translation(glam::DVec3::new(10.0, 0.0, 0.0))
            * glam::DMat4::from_rotation_y(std::f64::consts::FRAC_PI_2);
        lib.move_camera(m, &[]);
        let v: Vec<f32> = lib.instances[0]
            .params
            .iter()
            .map(|&w| f32::from_bits(w))
            .collect();
        let close = |a: &[f32], b: [f32; 3]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-5);
        // rotate (1, 2, 3) by 90 degrees about y: (3, 2, -1), then translate
        assert!(close(&v[0..3], [13.0, 2.0, -1.0]), "{v:?}");
        assert!(close(&v[3..6], [1.0, 0.0, 0.0]), "{v:?}");
        assert!(close(&v[6..9], [0.5, 0.5, 0.5]), "{v:?}");
        assert_eq!(lib.instances[0].shader_to_camera[3][0], 10.0);
        // fixed instances (lights declared before WorldBegin) stay
        let before = fixed.instances[0].clone();
        fixed.move_camera(m, &[0]);
        assert_eq!(fixed.instances[0], before);
    }

    #[test]
    fn string_hash_matches_the_abi() {
        assert_eq!(string_hash(""), 0x811c9dc5);
        assert_eq!(string_hash("world"), 0x37a3e893);
    }
}
