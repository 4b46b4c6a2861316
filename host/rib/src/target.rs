//! The interface the parser drives: one method per RIB request, each given
//! the request's location and its arguments already typed.

use super::params::{Decl, ParamList};
use crate::basis::Matrix4;
use crate::diag::{Diagnostic, Location, RiResult};
use std::fmt;

/// A `Basis` argument: a RISpec name (already resolved) or a matrix.
#[derive(Clone, Debug, PartialEq)]
pub struct BasisArg {
    /// `None` for an explicit 16-float matrix.
    pub name: Option<String>,
    pub matrix: Matrix4,
}

/// A `LightSource` handle: RISpec 3.2 sequence numbers or later string names.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum LightHandle {
    Number(i64),
    Name(String),
}

impl fmt::Display for LightHandle {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LightHandle::Number(n) => write!(f, "{n}"),
            LightHandle::Name(s) => write!(f, "{s:?}"),
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PatchType {
    Bilinear,
    Bicubic,
}

/// The fixed arguments of `Blobby nleaf [code] [floats] [strings]`.
#[derive(Clone, Debug, PartialEq)]
pub struct BlobbyArgs {
    pub nleaf: i32,
    pub nleaf_at: Location,
    pub code: ArrayArg<i32>,
    pub floats: ArrayArg<f64>,
    pub strings: ArrayArg<String>,
}

/// `Curves` type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CurveType {
    Linear,
    Cubic,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Wrap {
    Periodic,
    Nonperiodic,
}

/// `ShadingInterpolation`: how colours go between the shaded points of a
/// micropolygon.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShadingInterpolation {
    /// One colour for the whole micropolygon ("flat" or faceted).
    Constant,
    /// Interpolated from its corners (Gouraud).
    Smooth,
}

/// The arguments of the seven quadric requests (RISpec 3.2 §5.3), angles
/// in degrees as written.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Quadric {
    /// `Sphere radius zmin zmax thetamax`
    Sphere {
        radius: f64,
        zmin: f64,
        zmax: f64,
        thetamax: f64,
    },
    /// `Cone height radius thetamax`
    Cone {
        height: f64,
        radius: f64,
        thetamax: f64,
    },
    /// `Cylinder radius zmin zmax thetamax`
    Cylinder {
        radius: f64,
        zmin: f64,
        zmax: f64,
        thetamax: f64,
    },
    /// `Hyperboloid x1 y1 z1 x2 y2 z2 thetamax`
    Hyperboloid {
        point1: [f64; 3],
        point2: [f64; 3],
        thetamax: f64,
    },
    /// `Paraboloid rmax zmin zmax thetamax`
    Paraboloid {
        rmax: f64,
        zmin: f64,
        zmax: f64,
        thetamax: f64,
    },
    /// `Disk height radius thetamax`
    Disk {
        height: f64,
        radius: f64,
        thetamax: f64,
    },
    /// `Torus majorradius minorradius phimin phimax thetamax`
    Torus {
        major_radius: f64,
        minor_radius: f64,
        phimin: f64,
        phimax: f64,
        thetamax: f64,
    },
}

impl Quadric {
    /// The request's name.
    pub fn request(&self) -> &'static str {
        match self {
            Quadric::Sphere { .. } => "Sphere",
            Quadric::Cone { .. } => "Cone",
            Quadric::Cylinder { .. } => "Cylinder",
            Quadric::Hyperboloid { .. } => "Hyperboloid",
            Quadric::Paraboloid { .. } => "Paraboloid",
            Quadric::Disk { .. } => "Disk",
            Quadric::Torus { .. } => "Torus",
        }
    }

    /// The numbers as the request writes them.
    pub fn numbers(&self) -> Vec<f64> {
        match *self {
            Quadric::Sphere {
                radius,
                zmin,
                zmax,
                thetamax,
            } => vec![radius, zmin, zmax, thetamax],
            Quadric::Cone {
                height,
                radius,
                thetamax,
            } => vec![height, radius, thetamax],
            Quadric::Cylinder {
                radius,
                zmin,
                zmax,
                thetamax,
            } => vec![radius, zmin, zmax, thetamax],
            Quadric::Hyperboloid {
                point1,
                point2,
                thetamax,
            } => [&point1[..], &point2[..], &[thetamax]].concat(),
            Quadric::Paraboloid {
                rmax,
                zmin,
                zmax,
                thetamax,
            } => vec![rmax, zmin, zmax, thetamax],
            Quadric::Disk {
                height,
                radius,
                thetamax,
            } => vec![height, radius, thetamax],
            Quadric::Torus {
                major_radius,
                minor_radius,
                phimin,
                phimax,
                thetamax,
            } => vec![major_radius, minor_radius, phimin, phimax, thetamax],
        }
    }
}

/// The operation of a `SolidBegin` block (RISpec constructive solid
/// geometry): a leaf holding geometry, or a set operation over the solids
/// nested in it (`Difference` subtracts the later ones from the first).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SolidOp {
    Primitive,
    Union,
    Intersection,
    Difference,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Orientation {
    Outside,
    Inside,
    LeftHanded,
    RightHanded,
}

/// An array argument: its values, where its `[` is and where each value is.
#[derive(Clone, Debug, PartialEq)]
pub struct ArrayArg<T> {
    pub values: Vec<T>,
    pub at: Location,
    pub items: Vec<Location>,
}

impl<T> ArrayArg<T> {
    /// Where value `i` is (the `[` if there is no such value).
    pub fn item_at(&self, i: usize) -> &Location {
        self.items.get(i).unwrap_or(&self.at)
    }
}

/// The fixed arguments of `SubdivisionMesh scheme nvertices vertices tags
/// nargs intargs floatargs [stringargs]`.
#[derive(Clone, Debug, PartialEq)]
pub struct SubdivArgs {
    pub scheme: String,
    pub scheme_at: Location,
    pub nvertices: ArrayArg<i32>,
    pub vertices: ArrayArg<i32>,
    pub tags: ArrayArg<String>,
    /// Two numbers per tag (integer and float argument counts), or three
    /// (and string argument counts) when `stringargs` is given.
    pub nargs: ArrayArg<i32>,
    pub intargs: ArrayArg<i32>,
    /// `inf` and `infinity` are accepted here (as sharpness).
    pub floatargs: ArrayArg<f64>,
    /// The later RenderMan form's string arguments, if given.
    pub stringargs: Option<ArrayArg<String>>,
}

/// `TrimCurve [ncurves] [order] [knot] [min] [max] [n] [u] [v] [w]`: the
/// trim loops (one `ncurves` entry each) of the NuPatches that follow,
/// every curve a rational B-spline in the surface's (u, v) parameter
/// space, its arrays concatenated over all curves.
#[derive(Clone, Debug, PartialEq)]
pub struct TrimCurveArgs {
    pub ncurves: ArrayArg<i32>,
    pub order: ArrayArg<i32>,
    pub knot: ArrayArg<f64>,
    pub min: ArrayArg<f64>,
    pub max: ArrayArg<f64>,
    pub n: ArrayArg<i32>,
    pub u: ArrayArg<f64>,
    pub v: ArrayArg<f64>,
    pub w: ArrayArg<f64>,
}

/// One parametric direction of a `NuPatch`: `n order [knots] min max`.
#[derive(Clone, Debug, PartialEq)]
pub struct NuDirection {
    /// Control points in this direction.
    pub n: i32,
    pub n_at: Location,
    pub order: i32,
    pub order_at: Location,
    /// `n + order` non-decreasing values.
    pub knots: ArrayArg<f64>,
    /// The parameter range drawn.
    pub min: f64,
    pub max: f64,
    pub range_at: Location,
}

/// Receives the requests of a RIB stream in order. An `Err` stops parsing.
/// The target is also the warning sink, so that the parser's warnings and
/// its own come out in source order.
pub trait RiTarget {
    /// Receives a warning (the parser's or one produced while parsing).
    fn warn(&mut self, warning: Diagnostic);

    fn version(&mut self, at: &Location, version: f64) -> RiResult;
    fn declare(&mut self, at: &Location, name: &str, decl: &Decl) -> RiResult;

    fn display(
        &mut self,
        at: &Location,
        name: &str,
        kind: &str,
        mode: &str,
        params: &ParamList,
    ) -> RiResult;
    fn format(&mut self, at: &Location, xres: i32, yres: i32, pixel_aspect: f64) -> RiResult;
    fn frame_aspect_ratio(&mut self, at: &Location, aspect: f64) -> RiResult;
    /// Left, right, bottom, top.
    fn screen_window(&mut self, at: &Location, window: [f64; 4]) -> RiResult;
    fn projection(&mut self, at: &Location, name: &str, params: &ParamList) -> RiResult;
    fn clipping(&mut self, at: &Location, near: f64, far: f64) -> RiResult;
    fn pixel_samples(&mut self, at: &Location, x: f64, y: f64) -> RiResult;
    fn pixel_filter(&mut self, at: &Location, name: &str, xwidth: f64, ywidth: f64) -> RiResult;
    fn exposure(&mut self, at: &Location, gain: f64, gamma: f64) -> RiResult;
    fn quantize(
        &mut self,
        at: &Location,
        kind: &str,
        one: i32,
        min: i32,
        max: i32,
        dither: f64,
    ) -> RiResult;
    fn option(&mut self, at: &Location, name: &str, params: &ParamList) -> RiResult;

    fn frame_begin(&mut self, at: &Location, frame: i32) -> RiResult;
    fn frame_end(&mut self, at: &Location) -> RiResult;
    fn world_begin(&mut self, at: &Location) -> RiResult;
    fn world_end(&mut self, at: &Location) -> RiResult;
    fn attribute_begin(&mut self, at: &Location) -> RiResult;
    fn attribute_end(&mut self, at: &Location) -> RiResult;
    fn transform_begin(&mut self, at: &Location) -> RiResult;
    fn transform_end(&mut self, at: &Location) -> RiResult;
    fn solid_begin(&mut self, at: &Location, op: SolidOp) -> RiResult;
    fn solid_end(&mut self, at: &Location) -> RiResult;

    fn identity(&mut self, at: &Location) -> RiResult;
    fn translate(&mut self, at: &Location, d: [f64; 3]) -> RiResult;
    fn rotate(&mut self, at: &Location, degrees: f64, axis: [f64; 3]) -> RiResult;
    fn scale(&mut self, at: &Location, s: [f64; 3]) -> RiResult;
    /// A row-vector matrix in RIB order (translation in elements 12..15).
    fn concat_transform(&mut self, at: &Location, m: &[f64; 16]) -> RiResult;
    fn transform(&mut self, at: &Location, m: &[f64; 16]) -> RiResult;

    fn color(&mut self, at: &Location, c: [f64; 3]) -> RiResult;
    fn opacity(&mut self, at: &Location, o: [f64; 3]) -> RiResult;
    fn shading_rate(&mut self, at: &Location, rate: f64) -> RiResult;
    fn surface(&mut self, at: &Location, name: &str, params: &ParamList) -> RiResult;
    fn light_source(
        &mut self,
        at: &Location,
        name: &str,
        handle: &LightHandle,
        params: &ParamList,
    ) -> RiResult;
    /// `AreaLightSource name handle params` (its geometry follows in the
    /// attribute block).
    fn area_light_source(
        &mut self,
        at: &Location,
        name: &str,
        handle: &LightHandle,
        params: &ParamList,
    ) -> RiResult;
    fn illuminate(&mut self, at: &Location, handle: &LightHandle, on: bool) -> RiResult;
    fn displacement(&mut self, at: &Location, name: &str, params: &ParamList) -> RiResult;
    /// `Imager name params`: the shader run on the final pixels (an
    /// option of the frame).
    fn imager(&mut self, at: &Location, name: &str, params: &ParamList) -> RiResult;
    /// `Atmosphere name params`: the volume shader between the eye and the
    /// surfaces drawn after it.
    fn atmosphere(&mut self, at: &Location, name: &str, params: &ParamList) -> RiResult;
    /// `CoordinateSystem name`: names the current transform.
    fn coordinate_system(&mut self, at: &Location, name: &str) -> RiResult;
    fn attribute(&mut self, at: &Location, name: &str, params: &ParamList) -> RiResult;
    fn geometric_approximation(&mut self, at: &Location, kind: &str, value: f64) -> RiResult;
    fn sides(&mut self, at: &Location, sides: i32) -> RiResult;
    fn orientation(&mut self, at: &Location, orientation: Orientation) -> RiResult;
    fn reverse_orientation(&mut self, at: &Location) -> RiResult;
    fn shading_interpolation(&mut self, at: &Location, kind: ShadingInterpolation) -> RiResult;
    fn basis(
        &mut self,
        at: &Location,
        u: &BasisArg,
        ustep: i32,
        v: &BasisArg,
        vstep: i32,
    ) -> RiResult;

    fn patch(&mut self, at: &Location, kind: PatchType, params: &ParamList) -> RiResult;
    #[allow(clippy::too_many_arguments)] // the request's own arity
    fn patch_mesh(
        &mut self,
        at: &Location,
        kind: PatchType,
        nu: i32,
        uwrap: Wrap,
        nv: i32,
        vwrap: Wrap,
        params: &ParamList,
    ) -> RiResult;
    fn subdivision_mesh(
        &mut self,
        at: &Location,
        mesh: &SubdivArgs,
        params: &ParamList,
    ) -> RiResult;
    /// `Hider "type" params`.
    fn hider(&mut self, at: &Location, kind: &str, params: &ParamList) -> RiResult;
    /// `CropWindow xmin xmax ymin ymax` (NDC fractions of the image).
    fn crop_window(&mut self, at: &Location, window: [f64; 4]) -> RiResult;
    /// `Shutter open close`.
    fn shutter(&mut self, at: &Location, open: f64, close: f64) -> RiResult;
    /// `DepthOfField fstop focallength focaldistance` (`None`: the bare
    /// request, a pinhole camera).
    fn depth_of_field(&mut self, at: &Location, lens: Option<[f64; 3]>) -> RiResult;
    /// `PixelVariance variance`.
    fn pixel_variance(&mut self, at: &Location, variance: f64) -> RiResult;
    /// `RelativeDetail scale`.
    fn relative_detail(&mut self, at: &Location, scale: f64) -> RiResult;
    /// `MakeTexture` / `MakeLatLongEnvironment`: the texture file to make
    /// from the picture (names as written).
    fn make_texture(&mut self, at: &Location, picture: &str, texture: &str) -> RiResult {
        let _ = (at, picture, texture);
        Ok(())
    }
    /// `MakeCubeFaceEnvironment px nx py ny pz nz texture fov ...`: the
    /// environment to make from six face pictures (names as written) of
    /// field of view `fov` degrees.
    fn make_cube_face_environment(
        &mut self,
        at: &Location,
        faces: &[String; 6],
        texture: &str,
        fov: f64,
    ) -> RiResult {
        let _ = (at, faces, texture, fov);
        Ok(())
    }
    /// `MakeShadow "picture" "texture"`: the shadow map to make from a
    /// depth pass's zfile (names as written).
    fn make_shadow(&mut self, at: &Location, picture: &str, texture: &str) -> RiResult {
        let _ = (at, picture, texture);
        Ok(())
    }
    /// `ErrorHandler "name"`.
    fn error_handler(&mut self, at: &Location, name: &str) -> RiResult;
    /// `GeometricRepresentation "type"`.
    fn geometric_representation(&mut self, at: &Location, kind: &str) -> RiResult;
    /// `Matte onoff`.
    fn matte(&mut self, at: &Location, on: bool) -> RiResult;
    /// `TextureCoordinates s1 t1 s2 t2 s3 t3 s4 t4`.
    fn texture_coordinates(&mut self, at: &Location, st: [f64; 8]) -> RiResult;
    /// `CoordSysTransform "name"`.
    fn coord_sys_transform(&mut self, at: &Location, name: &str) -> RiResult;
    /// `Detail [xmin xmax ymin ymax zmin zmax]` (object space).
    fn detail(&mut self, at: &Location, bound: [f64; 6]) -> RiResult;
    /// `DetailRange minvisible lowertransition uppertransition maxvisible`.
    fn detail_range(&mut self, at: &Location, range: [f64; 4]) -> RiResult;
    /// `Procedural "name" [args] [bound]` (the bound in object space):
    /// the RIB text the procedural makes, which the parser reads in place
    /// inside an attribute block (`Some((shown name, text))`), or `None`
    /// when it makes nothing (off screen, or unknown: the target warns).
    fn procedural(
        &mut self,
        at: &Location,
        name: &str,
        args: &ArrayArg<String>,
        bound: [f64; 6],
    ) -> RiResult<Option<(String, String)>>;
    /// `ObjectInstance` of definition `definition` (a number unique to
    /// it), whose requests all allow instancing (`instanceable`, see
    /// [`crate::parser::INSTANCEABLE`]): `Ok(true)` where the target drew it
    /// without the definition being read (an instance of an earlier
    /// drawing); otherwise the parser reads the definition in place, in an
    /// attribute block, then calls [`Self::object_instance_end`].
    fn object_instance(
        &mut self,
        at: &Location,
        definition: u64,
        instanceable: bool,
    ) -> RiResult<bool> {
        let _ = (at, definition, instanceable);
        Ok(false)
    }
    /// The end of an `ObjectInstance` whose definition was read in place.
    fn object_instance_end(&mut self, at: &Location, definition: u64) -> RiResult {
        let _ = (at, definition);
        Ok(())
    }
    /// `ReadArchive "name"` of a file: the target finds and reads it (on
    /// its `"archive"` searchpath, relative to the file of `at`) and
    /// returns the name messages give it and its text, which the parser
    /// then reads in place.
    fn read_archive(&mut self, at: &Location, name: &str) -> RiResult<(String, String)>;
    /// `TrimCurve`: sets the current trim loops (an attribute).
    fn trim_curve(&mut self, at: &Location, args: &TrimCurveArgs) -> RiResult;
    /// `NuPatch nu uorder [uknot] umin umax nv vorder [vknot] vmin vmax`.
    fn nu_patch(
        &mut self,
        at: &Location,
        u: &NuDirection,
        v: &NuDirection,
        params: &ParamList,
    ) -> RiResult;
    /// `Polygon`: one convex polygon, as many vertices as `P` has points.
    fn polygon(&mut self, at: &Location, params: &ParamList) -> RiResult;
    /// `GeneralPolygon [nvertices]`: the first loop is the outline, the
    /// others are holes.
    fn general_polygon(
        &mut self,
        at: &Location,
        nvertices: &ArrayArg<i32>,
        params: &ParamList,
    ) -> RiResult;
    /// `PointsPolygons [nvertices] [vertices]`: convex polygons sharing
    /// vertices.
    fn points_polygons(
        &mut self,
        at: &Location,
        nvertices: &ArrayArg<i32>,
        vertices: &ArrayArg<i32>,
        params: &ParamList,
    ) -> RiResult;
    /// `Sphere`, `Cone`, `Cylinder`, `Hyperboloid`, `Paraboloid`, `Disk`,
    /// `Torus`: the seven quadric requests, told apart by `quadric`'s
    /// variant (their handling differs only by shape).
    fn quadric(&mut self, at: &Location, quadric: &Quadric, params: &ParamList) -> RiResult;
    /// `Curves type [nvertices] wrap`: linear or cubic (the v `Basis`
    /// and step) curves drawn as ribbons `width` across.
    fn curves(
        &mut self,
        at: &Location,
        kind: CurveType,
        nvertices: &ArrayArg<i32>,
        wrap: Wrap,
        params: &ParamList,
    ) -> RiResult;
    /// `Blobby`: an implicit surface, its field given as a program over
    /// primitive fields (RISpec 3.2 §5.6).
    fn blobby(&mut self, at: &Location, blobby: &BlobbyArgs, params: &ParamList) -> RiResult;
    /// `Geometry name`: a renderer's built-in geometry (`"teapot"`, the
    /// Newell teapot, in PRMan and Aqsis); `name_at` locates the name.
    fn geometry(
        &mut self,
        at: &Location,
        name: &str,
        name_at: &Location,
        params: &ParamList,
    ) -> RiResult;
    /// `Points`: as many points as `P` has, drawn as discs `width` (or
    /// `constantwidth`) across.
    fn points(&mut self, at: &Location, params: &ParamList) -> RiResult;
    /// `PointsGeneralPolygons [nloops] [nvertices] [vertices]`: general
    /// polygons (outline and holes) sharing vertices.
    fn points_general_polygons(
        &mut self,
        at: &Location,
        nloops: &ArrayArg<i32>,
        nvertices: &ArrayArg<i32>,
        vertices: &ArrayArg<i32>,
        params: &ParamList,
    ) -> RiResult;
}
