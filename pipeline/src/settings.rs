//! Render settings that are not part of the scene: how the frame is executed
//! and the speed/accuracy knobs a user trades knowingly.

/// How the Reyes stages are scheduled on the GPU.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Exec {
    /// The faster executor for the scene on this device, measured where
    /// the renderer keeps choices ([`crate::gpu::exec_choice`],
    /// [`crate::Renderer::set_exec_choices`]). Where it does not: the
    /// megakernel on a GPU, multipass on a CPU adapter (Mesa
    /// lavapipe/llvmpipe). llvmpipe does not branch around the untaken side
    /// of an `if`: it runs both under a lane mask, so every step of the
    /// megakernel pays for every stage's code (split, dice, shading,
    /// sampling) while a multipass dispatch holds one stage. Measured 1.9x
    /// (builtin) and 2.0x (link) faster there on a 21,600-patch scene at
    /// ShadingRate 0.25 (BENCHMARKS.md). [`crate::Renderer::resolve_exec`]
    /// tells which one a renderer runs unmeasured, and
    /// [`crate::Renderer::exec_choice`] the measured choice. The CLI's default; the library's
    /// default stays the megakernel, so that tests exercise it on lavapipe
    /// (the only driver that enforces the back-edge limit it budgets for).
    Auto,
    /// One persistent megakernel whose workgroups loop over the stage queues,
    /// run in bounded slices.
    #[default]
    Megakernel,
    /// One dispatch per stage and split level (indirect), the cross-check and
    /// the baseline for the megakernel.
    Multipass,
}

impl Exec {
    /// The executor's name in stats and the choices file: "multipass", or
    /// "megakernel" (which `Auto` is once resolved on a GPU).
    pub fn executor_name(self) -> &'static str {
        match self {
            Exec::Multipass => "multipass",
            Exec::Megakernel | Exec::Auto => "megakernel",
        }
    }
}

/// The screen-space test that decides between split and dice.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum BoundFormula {
    /// The thesis's: the raster bounding box of the control points against
    /// the dice size.
    BoundingBox,
    /// Ours: the longest raster-space control-polygon edge run in u and in v
    /// against the dice size, splitting the direction that needs it.
    #[default]
    EdgeLength,
}

/// Which subdivision patch kinds a frame uses (the thesis's Table 7.3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SubdivKinds {
    /// Regular faces start as Bezier patches, and after every split the
    /// children that are regular become Bezier patches too ("All").
    #[default]
    All,
    /// Regular faces start as Bezier patches; a table patch's children stay
    /// table patches ("Init All").
    InitAll,
    /// Every face is a table patch, split and diced by the tables only
    /// ("Only Border").
    OnlyBorder,
}

/// What the image shows: the shaded image or a debug view.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[repr(u32)]
pub enum Aov {
    #[default]
    Shaded = 0,
    /// Each grid coloured by its dice size: 16x16 green, 8x8 yellow, 4x4 red.
    DiceSize = 1,
    /// Each micropolygon by its raster area: blue under 1/4 pixel, green at
    /// 1 pixel, red from 4 pixels.
    MicropolygonSize = 2,
    /// Each grid by the kind of patch it came from (the thesis's Figure
    /// 7.4): Bezier input blue, regular subdivision faces as Bezier green;
    /// table patches: regular teal, at an extraordinary interior vertex
    /// red, at boundaries, creases and corners orange.
    PatchKind = 3,
}

/// How surfaces are shaded.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Shading {
    /// The scene's RSL shaders, dispatched by shader id with parameters
    /// from buffers (fast reload).
    #[default]
    Link,
    /// The scene's RSL shaders specialised into the megakernel: only its
    /// instances, parameters folded to constants.
    Inline,
    /// The built-in plastic/matte/constant/defaultsurface and lights, no RSL
    /// (the "no shader" baseline).
    Builtin,
}

/// A surface variable written to an image of its own (an arbitrary output
/// variable: `Display "+n.tif" "file" "N"`): camera-space values of the
/// visible surface per sample, filtered like the colour (premultiplied by
/// coverage). Scalars fill the first channel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum OutputVariable {
    /// Position (after displacement).
    P,
    /// The shading normal the shader left.
    N,
    /// The geometric normal, dPdu x dPdv.
    Ng,
    /// The colour the surface shader computed.
    Ci,
    /// The opacity the surface shader computed.
    Oi,
    /// The surface colour (the primitive's or the attributes').
    Cs,
    /// The surface opacity of the attributes.
    Os,
    /// Texture coordinates.
    S,
    T,
    /// Surface parameters.
    U,
    V,
    /// An output parameter of the surface (or displacement) shader: the
    /// hash of its name (`reyes_shaderlibs::hash::string_hash`) and its
    /// components (1: float; 3: color, point, vector, normal, these in
    /// camera space).
    Shader {
        name: u32,
        components: u8,
    },
}

impl OutputVariable {
    /// The variable a `Display` mode names (`"N"`, `"Ci"`, ...).
    pub fn from_name(name: &str) -> Option<OutputVariable> {
        use OutputVariable::*;
        Some(match name {
            "P" => P,
            "N" => N,
            "Ng" => Ng,
            "Ci" => Ci,
            "Oi" => Oi,
            "Cs" => Cs,
            "Os" => Os,
            "s" => S,
            "t" => T,
            "u" => U,
            "v" => V,
            _ => return None,
        })
    }

    /// Values per sample: 3 for points, normals and colours, else 1.
    pub fn components(self) -> usize {
        use OutputVariable::*;
        match self {
            S | T | U | V => 1,
            Shader { components, .. } => components as usize,
            _ => 3,
        }
    }

    /// The variable pass's `VAR_*` (common.wgsl).
    pub fn code(self) -> u32 {
        use OutputVariable::*;
        match self {
            P => 1,
            N => 2,
            Ng => 3,
            Ci => 4,
            Oi => 5,
            Cs => 6,
            Os => 7,
            S => 8,
            T => 9,
            U => 10,
            V => 11,
            Shader { .. } => 12,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct RenderSettings {
    /// RSL shaders in link or inline mode, or the built-in shaders.
    pub shading: Shading,
    /// The shaded image or a debug view.
    pub aov: Aov,
    pub exec: Exec,
    pub bound: BoundFormula,
    /// Subdivision patch kinds (All / Init All / Only Border).
    pub subdiv_kinds: SubdivKinds,
    /// Micropolygon enlargement factor that closes cracks (thesis §6.1).
    pub hole_factor: f32,
    /// How often a patch crossing the eye plane may be split before it is
    /// dropped with a counted warning (prman's eyesplits).
    pub eye_splits: u32,
    /// Use only the 16x16 dice size instead of 16x16, 8x8 and 4x4.
    pub single_dice_size: bool,
    /// Initial capacity of each work queue in items; `None` sizes it from
    /// the scene. Overflow re-runs the frame with larger queues.
    pub queue_capacity: Option<u32>,
    /// Initial capacity of the patch-record and ring-point pools that
    /// table-patch splits fill; `None` sizes them from the scene and the
    /// last frames. Overflow re-runs the frame with larger pools.
    pub pool_capacity: Option<[u32; 2]>,
    /// Solid fragments the frame's pool holds at first (`None`: what the
    /// last frame needed, at least 64k); overflow re-runs with more.
    pub solid_capacity: Option<u32>,
    /// Rasterize without 64-bit atomics even where the adapter has them
    /// (tests the fallback path).
    pub force_depth_fallback: bool,
    /// Megakernel workgroups; `None` picks one for the adapter.
    pub workgroups: Option<u32>,
    /// Record up to this many diced grid points into `Frame::grid_points`
    /// (accuracy tests; costs one atomic per point); 0 records none.
    pub capture_grid_points: u32,
    /// Copy the image back to `Frame::image`; a viewer that presents
    /// `Renderer::image_buffer()` directly turns this off (the frame's image
    /// is then empty).
    pub read_back_image: bool,
    /// Also read back each pixel's depth (the nearest sample's camera-space
    /// z; `f32::INFINITY` where nothing was hit): `Frame::depth`.
    pub read_back_depth: bool,
    /// Surface variables to write to images of their own
    /// (`Frame::variables`), each by a pass of its own after the frame.
    pub output_variables: Vec<OutputVariable>,
    /// Buckets: the image is rendered in tiles of this many pixels, each
    /// with sample buffers of its own (`gpu::buckets`); `None`: the whole
    /// image where its samples fit the device's bindings and
    /// `gpu_memory`, else the largest tiles that do.
    pub bucket_size: Option<[u32; 2]>,
    /// The GPU memory budget of a frame's buffers (`--gpu-memory`), a
    /// quarter each: a bucket's sample and pixel buffers, the four work
    /// queues together, the patch pool (a batch's records and its
    /// splits' children, half each), the point pool; `None`: only the
    /// device's binding limit. (The scene's own buffers are not in it.)
    pub gpu_memory: Option<u64>,
    /// Render the scene's patch records in batches of this many
    /// (`gpu::batches`; tests); `None`: batches only where the records do
    /// not fit one binding or `gpu_memory`.
    pub batch_records: Option<u32>,
}

impl Default for RenderSettings {
    fn default() -> Self {
        RenderSettings {
            shading: Shading::Link,
            aov: Aov::Shaded,
            exec: Exec::Megakernel,
            bound: BoundFormula::EdgeLength,
            subdiv_kinds: SubdivKinds::All,
            hole_factor: 0.1,
            eye_splits: 10,
            single_dice_size: false,
            queue_capacity: None,
            pool_capacity: None,
            solid_capacity: None,
            force_depth_fallback: false,
            workgroups: None,
            capture_grid_points: 0,
            read_back_image: true,
            read_back_depth: false,
            output_variables: Vec::new(),
            bucket_size: None,
            gpu_memory: None,
            batch_records: None,
        }
    }
}
