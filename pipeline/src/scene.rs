//! The scene as the pipeline sees it: everything already in camera space,
//! every patch already a bicubic Bezier patch. The host builds this from RIB;
//! the pipeline knows nothing of RIB, RSL or files.

use crate::shading::{ShaderLibrary, Spaces};

/// How the camera maps camera space to raster space (RISpec 3.2 §4.1).
#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    /// Image size in pixels (`Format`).
    pub resolution: [u32; 2],
    /// `Format`'s pixel aspect ratio.
    pub pixel_aspect: f32,
    /// `ScreenWindow` left, right, bottom, top in screen space.
    pub screen_window: [f32; 4],
    pub projection: Projection,
    /// `Clipping` near and far, camera-space z.
    pub clipping: [f32; 2],
    /// `PixelSamples` x and y.
    pub pixel_samples: [u32; 2],
    pub filter: PixelFilter,
    /// `Hider "hidden" "jitter"`: sample positions jittered within their
    /// cells (the default), or at the cells' centres.
    pub jitter: bool,
}

impl Camera {
    /// Camera → screen (RISpec: perspective divides by z; screen z maps
    /// near to 0 and far to 1), as a projective matrix.
    pub fn to_screen(&self) -> glam::DMat4 {
        use glam::{DMat4, DVec4};
        let [n, f] = self.clipping.map(f64::from);
        match self.projection {
            Projection::Perspective { fov_degrees } => {
                let s = 1.0 / (f64::from(fov_degrees).to_radians() * 0.5).tan();
                let a = f / (f - n);
                DMat4::from_cols(
                    DVec4::new(s, 0.0, 0.0, 0.0),
                    DVec4::new(0.0, s, 0.0, 0.0),
                    DVec4::new(0.0, 0.0, a, 1.0),
                    DVec4::new(0.0, 0.0, -a * n, 0.0),
                )
            }
            Projection::Orthographic => DMat4::from_cols(
                DVec4::X,
                DVec4::Y,
                DVec4::new(0.0, 0.0, 1.0 / (f - n), 0.0),
                DVec4::new(0.0, 0.0, -n / (f - n), 1.0),
            ),
        }
    }

    /// Camera → screen with the screen window mapped to -1..1 in x and y
    /// (what a shadow map stores as its world → screen part).
    pub fn to_unit_screen(&self) -> glam::DMat4 {
        let [l, r, b, t] = self.screen_window.map(f64::from);
        let window = glam::DMat4::from_cols(
            glam::DVec4::new(2.0 / (r - l), 0.0, 0.0, 0.0),
            glam::DVec4::new(0.0, 2.0 / (t - b), 0.0, 0.0),
            glam::DVec4::Z,
            glam::DVec4::new(-(r + l) / (r - l), -(t + b) / (t - b), 0.0, 1.0),
        );
        window * self.to_screen()
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    /// `Projection "perspective" "fov" f`: `f` is the full field of view in
    /// degrees across the shorter screen-window side (screen x = x/z / tan(f/2)).
    Perspective { fov_degrees: f32 },
    /// `Projection "orthographic"`: screen x = camera x.
    Orthographic,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FilterKind {
    Box,
    Gaussian,
    Triangle,
    CatmullRom,
    Sinc,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PixelFilter {
    pub kind: FilterKind,
    /// Total filter width in pixels, x and y.
    pub width: [f32; 2],
}

impl Default for Camera {
    /// The RISpec defaults: 640x480, square pixels, orthographic, the
    /// screen window from the frame aspect ratio, gaussian 2x2, 2x2 samples.
    fn default() -> Self {
        let aspect = 640.0 / 480.0;
        Camera {
            jitter: true,
            resolution: [640, 480],
            pixel_aspect: 1.0,
            screen_window: [-aspect, aspect, -1.0, 1.0],
            projection: Projection::Orthographic,
            clipping: [f32::EPSILON, f32::MAX],
            pixel_samples: [2, 2],
            filter: PixelFilter {
                kind: FilterKind::Gaussian,
                width: [2.0, 2.0],
            },
        }
    }
}

/// A bicubic Bezier patch in camera space.
#[derive(Clone, Debug, PartialEq)]
pub struct BezierPatch {
    /// 16 control points, u varying fastest: `points[v * 4 + u]`.
    pub points: [[f32; 3]; 16],
    /// Index into [`Scene::attributes`].
    pub attributes: u32,
    /// The patch's (u, v) range within its primitive: `[u0, u1, v0, v1]`
    /// (a `PatchMesh` sub-patch covers part of the mesh's 0..1 range).
    pub uv: [f32; 4],
    /// Texture coordinates (s, t) at the patch corners (u0 v0, u1 v0,
    /// u0 v1, u1 v1), from the primitive's "st" (or "s", "t"); `None`: the
    /// RISpec default s = u, t = v.
    pub st: Option<[[f32; 2]; 4]>,
    /// Colour (Cs) at the same corners, from the primitive's varying `Cs`;
    /// `None`: the attributes' `Color`.
    pub cs: Option<[[f32; 3]; 4]>,
    /// Shading normals (N) at the same corners, in camera space, from the
    /// primitive's `N` (a polygon mesh's smooth normals); interpolated
    /// over the patch, not necessarily of unit length. `None`: N is the
    /// surface's geometric normal.
    pub n: Option<[[f32; 3]; 4]>,
    /// Rational patches (a rational `NuPatch`'s spans): the weights of the
    /// 16 control points, all positive; the surface is
    /// `Σ B w P / Σ B w`. `None`: polynomial (all weights 1). A patch has
    /// `weights` or `n`, not both (they share the GPU record's slots).
    pub weights: Option<[f32; 16]>,
}

/// The built-in surface shaders (RSL shaders arrive with the shading issue;
/// the shade stage dispatches on this id so that they can join it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Surface {
    /// RISpec `plastic`.
    Plastic {
        ka: f32,
        kd: f32,
        ks: f32,
        roughness: f32,
        specular_color: [f32; 3],
    },
    /// RISpec `matte`.
    Matte { ka: f32, kd: f32 },
    /// RISpec `constant`.
    Constant,
    /// RISpec `defaultsurface`: `Cs * (0.2 + 0.8 * |N.I|)`-style facing ratio.
    DefaultSurface,
}

impl Surface {
    /// `plastic` with its RISpec defaults.
    pub const PLASTIC: Surface = Surface::Plastic {
        ka: 1.0,
        kd: 0.5,
        ks: 0.5,
        roughness: 0.1,
        specular_color: [1.0, 1.0, 1.0],
    };
}

/// Attributes shared by the primitives that were declared with them.
#[derive(Clone, Debug, PartialEq)]
pub struct Attributes {
    pub surface: Surface,
    /// `Color` (Cs).
    pub color: [f32; 3],
    /// `Opacity` (Os).
    pub opacity: [f32; 3],
    /// `ShadingRate`: target micropolygon area in pixels.
    pub shading_rate: f32,
    /// Indices into [`Scene::lights`] of the lights switched on for these
    /// primitives (the active light list).
    pub lights: Vec<u32>,
    /// The RSL surface shader: an index into [`ShaderLibrary::instances`].
    /// `None`: the built-in `surface` above shades these primitives.
    pub surface_shader: Option<u32>,
    /// The RSL displacement shader instance, if any.
    pub displacement: Option<u32>,
    /// The RSL atmosphere (volume) shader instance, run on the surface's
    /// colour and opacity after it, if any.
    pub atmosphere: Option<u32>,
    /// `Attribute "displacementbound" "sphere"`, converted to a camera-space
    /// distance: how far displacement may move a point.
    pub displacement_bound: f32,
    /// Object space to camera space (column-vector convention, `m * p`).
    pub object_to_camera: [[f32; 4]; 4],
    /// `ShadingInterpolation "constant"`: every micropolygon has the colour
    /// of its first grid point (`false`: "smooth", interpolated from its
    /// four corners).
    pub constant_shading: bool,
    /// The solid leaf these primitives belong to (`SolidBegin`), if any.
    pub solid: Option<crate::solid::SolidLeaf>,
    /// Trim loops (`TrimCurve`) that cut these primitives: an index into
    /// [`Scene::trim_sets`] and whether the inside of the loops is kept
    /// (the default) or the outside. A point's (u, v) is the primitive's
    /// (the patch record's `uv` range).
    pub trim: Option<(u32, bool)>,
    /// `Matte`: the primitives occlude but add no colour or alpha.
    pub matte: bool,
    /// What `attribute()` finds: (the `RSL_MSG_*` type, the name's hash,
    /// the value's words: floats' bits, a string's hash), for the names
    /// the scene's shaders ask for. Points, vectors and normals are in
    /// object space (`space`), moved by `object_to_camera` when uploaded,
    /// so that instances and camera moves move them too.
    pub lookups: Vec<LookupValue>,
}

/// One value `attribute()` or `option()` finds (see [`Attributes::lookups`],
/// [`Scene::option_lookups`]).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct LookupValue {
    pub ty: u32,
    pub name: u32,
    pub words: Vec<u32>,
    /// How a triple follows its space to camera space (`None`: it does not).
    pub space: crate::ParamSpace,
}

impl Default for Attributes {
    fn default() -> Self {
        Attributes {
            surface: Surface::DefaultSurface,
            color: [1.0; 3],
            opacity: [1.0; 3],
            shading_rate: 1.0,
            lights: Vec::new(),
            surface_shader: None,
            displacement: None,
            atmosphere: None,
            displacement_bound: 0.0,
            object_to_camera: crate::shading::IDENTITY,
            constant_shading: false,
            solid: None,
            trim: None,
            matte: false,
            lookups: Vec::new(),
        }
    }
}

/// A light source instance, in camera space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Light {
    /// RISpec `ambientlight`.
    Ambient { intensity: f32, color: [f32; 3] },
    /// RISpec `distantlight`: light travels from `from` towards `to`.
    Distant {
        intensity: f32,
        color: [f32; 3],
        from: [f32; 3],
        to: [f32; 3],
    },
    /// RISpec `pointlight`: intensity falls off with the squared distance.
    Point {
        intensity: f32,
        color: [f32; 3],
        from: [f32; 3],
    },
}

/// Everything one frame needs.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Scene {
    pub camera: Camera,
    pub patches: Vec<BezierPatch>,
    /// Bezier patches of higher degree (NuPatch orders above 4), split and
    /// diced exactly through the table path (see [`crate::bezier_net`]).
    pub bezier_nets: Vec<crate::BezierNet>,
    /// Spheres, cones, cylinders, hyperboloids, paraboloids, disks and
    /// tori, evaluated exactly on the GPU (see [`crate::quadric`]).
    pub quadrics: Vec<crate::Quadric>,
    pub attributes: Vec<Attributes>,
    pub lights: Vec<Light>,
    /// Catmull-Clark subdivision meshes (see [`crate::subdiv_mesh`]).
    pub subdivision_meshes: Vec<crate::subdiv_mesh::SubdivisionMesh>,
    /// The RSL shader instance of each light (parallel to `lights`; `None`
    /// where only the built-in light exists). Used in the RSL shading modes.
    pub light_shaders: Vec<Option<u32>>,
    /// Compiled RSL shaders and their instances.
    pub shaders: ShaderLibrary,
    /// Primitive variables bound to shader parameters (RSL modes).
    pub primvars: Vec<crate::shading::PrimvarBinding>,
    /// Named coordinate systems for `transform()` and friends.
    pub spaces: Spaces,
    /// Textures by name, for `texture()`, `environment()`.
    pub textures: Vec<crate::texture::Texture>,
    /// Constructive solid geometry: the trees the attributes' `solid`
    /// leaves belong to.
    pub solids: Vec<crate::solid::Solid>,
    /// Trim loops as segments (u0, v0, u1, v1) of the surfaces' parameter
    /// space; a point is inside where a ray from it crosses an odd number.
    pub trim_sets: Vec<Vec<[f32; 4]>>,
    /// Retained geometry drawn more than once (`ObjectInstance`): runs of
    /// `patches`, `quadrics`, `bezier_nets` and `subdivision_meshes`,
    /// drawn where they are and again, through
    /// `instances`, elsewhere, with one copy of their records on the GPU.
    pub prototypes: Vec<Prototype>,
    pub instances: Vec<Instance>,
    /// What `option()` finds besides the camera's options: the `Option`
    /// values as `<category>:<name>` (`"shadow:bias"` is also `shadow()`'s
    /// bias where a call gives none).
    pub option_lookups: Vec<LookupValue>,
    /// The bytes textures may take on the GPU (`Option "limits"
    /// "texturememory"`, `--texture-memory`); `None`: a device binding.
    /// Textures past it are paged (`gpu::texture_pages`).
    pub texture_memory: Option<u64>,
}

/// Primitives of the scene that are drawn again by [`Instance`]s: they are
/// drawn where they are (their own instance) and moved by each instance's
/// transform. Ranges are `[first, end)`.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Prototype {
    pub patches: [u32; 2],
    pub quadrics: [u32; 2],
    pub bezier_nets: [u32; 2],
    pub subdivision_meshes: [u32; 2],
    /// The attributes entries the primitives name lie in this range; an
    /// instance has its own entry for each of them.
    pub attributes: [u32; 2],
}

/// One more drawing of a [`Prototype`].
#[derive(Clone, Debug, PartialEq)]
pub struct Instance {
    pub prototype: u32,
    /// From the prototype's camera space to this instance's: affine, with
    /// a positive determinant (a mirrored instance is a prototype of its
    /// own: the primitives' orientation depends on it). Columns, like
    /// [`Attributes::object_to_camera`].
    pub transform: [[f32; 4]; 4],
    /// The instance's attributes entries: `attributes + (a -
    /// prototype.attributes[0])` stands for the prototype's entry `a`.
    pub attributes: u32,
}
