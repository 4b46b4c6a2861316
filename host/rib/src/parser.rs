//! The RIB parser (after pbrt-v4's): reads one request at a time, types its
//! arguments and parameter lists, and calls the matching [`RiTarget`] method.
//!
//! Fixed arguments may be given bare or as one array (`Color 1 .5 .3` and
//! `Color [1 .5 .3]`), as RIB writers do both. Unknown requests are skipped
//! up to the next request name with one warning per name.

use super::lexer::{Lexer, Token, TokenKind};
use super::params::{self, Class, DeclSource, Declarations, Param, ParamList, Type, Values};
use super::target::{
    ArrayArg, BasisArg, BlobbyArgs, CurveType, LightHandle, NuDirection, Orientation, PatchType,
    Quadric, RiTarget, ShadingInterpolation, SolidOp, SubdivArgs, TrimCurveArgs, Wrap,
};
use crate::basis;
use crate::diag::{Diagnostic, Location, RiResult};
use std::collections::{HashMap, HashSet, VecDeque};
use std::sync::Arc;

/// Parses a whole RIB stream into `target`. Returns the end-of-file
/// location, where the target can report blocks left open.
pub fn parse<T: RiTarget + ?Sized>(src: &str, file: &str, target: &mut T) -> RiResult<Location> {
    parse_sequence(&[(src, file)], target)
}

/// Parses several RIB files, each `(text, name)`, as one stream in order
/// (as `prman a.rib b.rib` does): declarations made in one file hold in
/// the next, and unknown requests warn once over all of them. Returns the
/// end-of-file location of the last file.
pub fn parse_sequence<T: RiTarget + ?Sized>(
    sources: &[(&str, &str)],
    target: &mut T,
) -> RiResult<Location> {
    let mut decls = Declarations::default();
    let mut warned = HashSet::new();
    let mut inline = HashMap::new();
    let mut objects = HashMap::new();
    let mut end = Location::new(&Arc::from(""), 1, 1);
    for &(src, name) in sources {
        let file: Arc<str> = name.into();
        let mut parser = Parser {
            lex: Lexer::new(src, &file),
            ahead: VecDeque::new(),
            decls: std::mem::take(&mut decls),
            warned: std::mem::take(&mut warned),
            inline: std::mem::take(&mut inline),
            objects: std::mem::take(&mut objects),
            depth: 0,
            motion: None,
            request: String::new(),
            at: Location::new(&file, 1, 1),
            target: &mut *target,
        };
        parser.run()?;
        decls = parser.decls;
        warned = parser.warned;
        inline = parser.inline;
        objects = parser.objects;
        end = end_location(src, &file);
    }
    Ok(end)
}

/// Just after the last non-blank character, so that an end-of-file error
/// still shows a source line.
fn end_location(src: &str, file: &Arc<str>) -> Location {
    let text = src.trim_end();
    let line = text.matches('\n').count() + 1;
    let col = text.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    Location::new(file, line as u32, col as u32)
}

/// RISpec 3.2 requests read and skipped with a warning of why (the README
/// lists them): everything else the RISpec has is done.
pub const NOT_SUPPORTED: &[(&str, &str)] = &[
    (
        "Interior",
        "interior volumes need ray tracing; only Atmosphere is run",
    ),
    (
        "Exterior",
        "exterior volumes need ray tracing; only Atmosphere is run",
    ),
    (
        "Deformation",
        "deformation shaders (RISpec 3.1) are not run",
    ),
    ("ClippingPlane", "user clipping planes are not applied yet"),
    ("ColorSamples", "colours have three (RGB) samples here"),
    (
        "Perspective",
        "the current transformation stays affine: use Projection",
    ),
    ("MakeBump", "bump maps are not made (use displacement)"),
];

/// Archives read inside archives at most (an archive that reads itself
/// stops here with an error).
const MAX_ARCHIVE_DEPTH: u32 = 64;

/// An inline archive (`ArchiveBegin` … `ArchiveEnd`): its text and where
/// that text starts.
struct InlineArchive {
    text: String,
    at: Location,
}

/// An `ObjectBegin` definition: its text, a number no other definition
/// has (handles can be defined again), and whether every request in it is
/// one that [`INSTANCEABLE`] lists (the target may then draw instances
/// without reading it again).
struct ObjectDefinition {
    body: InlineArchive,
    id: u64,
    instanceable: bool,
}

/// The requests an object definition may hold for its instances to be
/// drawn as copies of one drawing moved by their transforms (GPU
/// instancing): relative transforms, attributes, and the primitives whose
/// drawing does not depend on where the camera is. Others (absolute
/// transforms, shaders, lights, points and curves that face the camera,
/// blobbies (polygonised for the screen), procedurals, archives, solids,
/// motion) make each
/// instance read its definition again.
pub const INSTANCEABLE: &[&str] = &[
    "AttributeBegin",
    "AttributeEnd",
    "TransformBegin",
    "TransformEnd",
    "ConcatTransform",
    "Translate",
    "Rotate",
    "Scale",
    "Skew",
    "Color",
    "Opacity",
    "ShadingRate",
    "ShadingInterpolation",
    "Basis",
    "Orientation",
    "ReverseOrientation",
    "Sides",
    "TextureCoordinates",
    "Matte",
    "GeometricApproximation",
    "Attribute",
    "Illuminate",
    "TrimCurve",
    "Patch",
    "PatchMesh",
    "Polygon",
    "GeneralPolygon",
    "PointsPolygons",
    "PointsGeneralPolygons",
    "NuPatch",
    "SubdivisionMesh",
    "Sphere",
    "Cone",
    "Cylinder",
    "Hyperboloid",
    "Paraboloid",
    "Disk",
    "Torus",
    "Geometry",
];

/// Numbers for [`ObjectDefinition::id`], unique in the process.
static NEXT_OBJECT_ID: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

struct Parser<'a, 't, T: RiTarget + ?Sized> {
    lex: Lexer<'a>,
    ahead: VecDeque<Token<'a>>,
    decls: Declarations,
    /// Unknown request names already warned about.
    warned: HashSet<String>,
    /// Inline archives by name.
    inline: HashMap<String, InlineArchive>,
    /// Object definitions (`ObjectBegin`) by handle.
    objects: HashMap<String, ObjectDefinition>,
    /// Archives being read around this text.
    depth: u32,
    /// Inside `MotionBegin`: the time samples and the requests seen (only
    /// the first of each group of that many is run).
    motion: Option<(usize, usize)>,
    /// The request being parsed and where it starts.
    request: String,
    at: Location,
    target: &'t mut T,
}

/// Array contents: RIB arrays hold numbers or strings, never both.
enum Array {
    Numbers(Vec<f64>),
    Strings(Vec<String>),
}

impl<'a, T: RiTarget + ?Sized> Parser<'a, '_, T> {
    fn peek(&mut self, n: usize) -> RiResult<Option<&Token<'a>>> {
        while self.ahead.len() <= n {
            match self.lex.next_token()? {
                Some(t) => self.ahead.push_back(t),
                None => return Ok(None),
            }
        }
        Ok(self.ahead.get(n))
    }

    fn next(&mut self) -> RiResult<Option<Token<'a>>> {
        match self.ahead.pop_front() {
            Some(t) => Ok(Some(t)),
            None => self.lex.next_token(),
        }
    }

    /// "`Req` expects WHAT, found X", at X (or at the request at end of file).
    fn expected(&self, what: &str, found: Option<&Token<'_>>) -> Diagnostic {
        let req = &self.request;
        let Some(tok) = found else {
            return Diagnostic::error(
                &self.at,
                format!("`{req}` expects {what}, found end of file"),
            );
        };
        let msg = match &tok.kind {
            TokenKind::BadNumber { text, why } => format!("bad number `{text}`: {why}"),
            TokenKind::Word(_) => format!("`{req}` expects {what}, found request {}", tok.kind),
            other => format!("`{req}` expects {what}, found {other}"),
        };
        Diagnostic::error(&self.lex.loc(tok), msg)
    }

    fn run(&mut self) -> RiResult {
        while let Some(tok) = self.next()? {
            let at = self.lex.loc(&tok);
            let TokenKind::Word(name) = tok.kind else {
                let mut msg = format!("expected a request name, found {}", tok.kind);
                if !self.request.is_empty() {
                    msg.push_str(&format!(" (too many arguments for `{}`?)", self.request));
                }
                return Err(Diagnostic::error(&at, msg));
            };
            self.request = name.to_string();
            self.at = at;
            // Motion blocks: a request per time sample; until motion blur
            // exists the first sample of each is run, the others skipped.
            if let Some((times, seen)) = self.motion.as_mut() {
                if !matches!(name, "MotionEnd" | "MotionBegin") {
                    *seen += 1;
                    if (*seen - 1) % *times != 0 {
                        self.skip_arguments()?;
                        continue;
                    }
                }
            }
            self.request_body(name)?;
        }
        Ok(())
    }

    fn request_body(&mut self, name: &str) -> RiResult {
        let at = self.at.clone();
        match name {
            "version" => {
                let v = self.number("a version number")?;
                self.target.version(&at, v)
            }
            "Declare" => {
                let pname = self.string("a parameter name")?;
                let decl_at = self.peek_loc()?;
                let text = self.string("a declaration")?;
                let decl =
                    params::Decl::parse(&text).map_err(|m| Diagnostic::error(&decl_at, m))?;
                self.decls.declare(&pname, decl);
                self.target.declare(&at, &pname, &decl)
            }
            "Display" => {
                let dname = self.string("a display name")?;
                let kind = self.string("a display type")?;
                let mode = self.string("a display mode")?;
                let params = self.params()?;
                self.target.display(&at, &dname, &kind, &mode, &params)
            }
            "Format" => {
                let x = self.int("an x resolution")?;
                let y = self.int("a y resolution")?;
                let aspect = self.number("a pixel aspect ratio")?;
                self.target.format(&at, x, y, aspect)
            }
            "FrameAspectRatio" => {
                let a = self.number("an aspect ratio")?;
                self.target.frame_aspect_ratio(&at, a)
            }
            "ScreenWindow" => {
                let w = self.fixed::<4>("4 numbers (left right bottom top)")?;
                self.target.screen_window(&at, w)
            }
            "Projection" => {
                let pname = self.string("a projection name")?;
                let params = self.params()?;
                self.target.projection(&at, &pname, &params)
            }
            "Clipping" => {
                let [near, far] = self.fixed::<2>("2 numbers (near far)")?;
                self.target.clipping(&at, near, far)
            }
            "PixelSamples" => {
                let [x, y] = self.fixed::<2>("2 numbers (xsamples ysamples)")?;
                self.target.pixel_samples(&at, x, y)
            }
            "PixelFilter" => {
                let fname = self.string("a filter name")?;
                let [x, y] = self.fixed::<2>("2 filter widths")?;
                self.target.pixel_filter(&at, &fname, x, y)
            }
            "Exposure" => {
                let [gain, gamma] = self.fixed::<2>("2 numbers (gain gamma)")?;
                self.target.exposure(&at, gain, gamma)
            }
            "Quantize" => {
                let kind = self.string("a quantize type (\"rgba\" or \"z\")")?;
                let one = self.int("an integer (one)")?;
                let min = self.int("an integer (min)")?;
                let max = self.int("an integer (max)")?;
                let dither = self.number("a dither amplitude")?;
                self.target.quantize(&at, &kind, one, min, max, dither)
            }
            "Option" => {
                let oname = self.string("an option name")?;
                let params = self.params()?;
                self.target.option(&at, &oname, &params)
            }
            "FrameBegin" => {
                let n = self.int("a frame number")?;
                self.target.frame_begin(&at, n)
            }
            "FrameEnd" => self.target.frame_end(&at),
            "WorldBegin" => self.target.world_begin(&at),
            "WorldEnd" => self.target.world_end(&at),
            "AttributeBegin" => self.target.attribute_begin(&at),
            "AttributeEnd" => self.target.attribute_end(&at),
            "TransformBegin" => self.target.transform_begin(&at),
            "TransformEnd" => self.target.transform_end(&at),
            "SolidBegin" => {
                let op = match self.keyword(
                    "a solid operation",
                    "solid operation",
                    &["primitive", "union", "intersection", "difference"],
                    &[],
                )? {
                    "primitive" => SolidOp::Primitive,
                    "union" => SolidOp::Union,
                    "intersection" => SolidOp::Intersection,
                    _ => SolidOp::Difference,
                };
                self.target.solid_begin(&at, op)
            }
            "SolidEnd" => self.target.solid_end(&at),
            "Identity" => self.target.identity(&at),
            "Translate" => {
                let d = self.fixed::<3>("3 numbers (dx dy dz)")?;
                self.target.translate(&at, d)
            }
            "Rotate" => {
                let [a, x, y, z] = self.fixed::<4>("4 numbers (angle dx dy dz)")?;
                self.target.rotate(&at, a, [x, y, z])
            }
            "Scale" => {
                let s = self.fixed::<3>("3 numbers (sx sy sz)")?;
                self.target.scale(&at, s)
            }
            "ConcatTransform" => {
                let m = self.fixed::<16>("a 4x4 matrix (16 numbers)")?;
                self.target.concat_transform(&at, &m)
            }
            "Transform" => {
                let m = self.fixed::<16>("a 4x4 matrix (16 numbers)")?;
                self.target.transform(&at, &m)
            }
            "Color" => {
                let c = self.fixed::<3>("3 numbers (an RGB color)")?;
                self.target.color(&at, c)
            }
            "Opacity" => {
                let o = self.fixed::<3>("3 numbers (an RGB opacity)")?;
                self.target.opacity(&at, o)
            }
            "ShadingRate" => {
                let r = self.number("a shading rate")?;
                self.target.shading_rate(&at, r)
            }
            "Surface" => {
                let sname = self.string("a shader name")?;
                let params = self.params()?;
                self.target.surface(&at, &sname, &params)
            }
            "LightSource" => {
                let lname = self.string("a shader name")?;
                let handle = self.light_handle(true)?;
                let params = self.params()?;
                self.target.light_source(&at, &lname, &handle, &params)
            }
            "AreaLightSource" => {
                let lname = self.string("a shader name")?;
                let handle = self.light_handle(true)?;
                let params = self.params()?;
                self.target.area_light_source(&at, &lname, &handle, &params)
            }
            "Displacement" => {
                let sname = self.string("a shader name")?;
                let params = self.params()?;
                self.target.displacement(&at, &sname, &params)
            }
            "Imager" => {
                let sname = self.string("a shader name")?;
                let params = self.params()?;
                self.target.imager(&at, &sname, &params)
            }
            "Atmosphere" => {
                let sname = self.string("a shader name")?;
                let params = self.params()?;
                self.target.atmosphere(&at, &sname, &params)
            }
            "CoordinateSystem" => {
                let cname = self.string("a coordinate system name")?;
                self.target.coordinate_system(&at, &cname)
            }
            "Illuminate" => {
                let handle = self.light_handle(false)?;
                let on_at = self.peek_loc()?;
                let on = match self.int("0 or 1")? {
                    0 => false,
                    1 => true,
                    n => {
                        return Err(Diagnostic::error(
                            &on_at,
                            format!("`Illuminate` expects 0 or 1, found {n}"),
                        ))
                    }
                };
                self.target.illuminate(&at, &handle, on)
            }
            "Attribute" => {
                let aname = self.string("an attribute name")?;
                let params = self.params()?;
                self.target.attribute(&at, &aname, &params)
            }
            "GeometricApproximation" => {
                let kind = self.string("an approximation type")?;
                let v = self.number("a value")?;
                self.target.geometric_approximation(&at, &kind, v)
            }
            "Sides" => {
                let s_at = self.peek_loc()?;
                let sides = self.int("1 or 2")?;
                if sides != 1 && sides != 2 {
                    return Err(Diagnostic::error(
                        &s_at,
                        format!("`Sides` expects 1 or 2, found {sides}"),
                    ));
                }
                self.target.sides(&at, sides)
            }
            "Orientation" => {
                let o = match self.keyword(
                    "an orientation",
                    "orientation",
                    &["outside", "inside", "lh", "rh"],
                    &[],
                )? {
                    "outside" => Orientation::Outside,
                    "inside" => Orientation::Inside,
                    "lh" => Orientation::LeftHanded,
                    _ => Orientation::RightHanded,
                };
                self.target.orientation(&at, o)
            }
            "ReverseOrientation" => self.target.reverse_orientation(&at),
            "ShadingInterpolation" => {
                let kind = match self.keyword(
                    "a shading interpolation",
                    "shading interpolation",
                    &["constant", "smooth"],
                    &[],
                )? {
                    "constant" => ShadingInterpolation::Constant,
                    _ => ShadingInterpolation::Smooth,
                };
                self.target.shading_interpolation(&at, kind)
            }
            "Basis" => {
                let u = self.basis()?;
                let ustep = self.int("a u step")?;
                let v = self.basis()?;
                let vstep = self.int("a v step")?;
                self.target.basis(&at, &u, ustep, &v, vstep)
            }
            "Patch" => {
                let kind = self.patch_type()?;
                let params = self.params()?;
                self.target.patch(&at, kind, &params)
            }
            "PatchMesh" => {
                let kind = self.patch_type()?;
                let nu = self.int("a u point count (nu)")?;
                let uwrap = self.wrap()?;
                let nv = self.int("a v point count (nv)")?;
                let vwrap = self.wrap()?;
                let params = self.params()?;
                self.target
                    .patch_mesh(&at, kind, nu, uwrap, nv, vwrap, &params)
            }
            "SubdivisionMesh" => {
                let scheme_at = self.peek_loc()?;
                let scheme = self.string("a subdivision scheme name")?;
                let nvertices = self.int_array("an array of face vertex counts (nvertices)")?;
                let vertices = self.int_array("an array of vertex indices (vertices)")?;
                // The tag arrays may be left out together (prman and Aqsis
                // accept `SubdivisionMesh "catmull-clark" [n] [v] "P" [...]`).
                let tags_given = matches!(
                    self.peek(0)?,
                    Some(Token {
                        kind: TokenKind::Open,
                        ..
                    })
                );
                fn none<T>(at: &Location) -> ArrayArg<T> {
                    ArrayArg {
                        values: Vec::new(),
                        at: at.clone(),
                        items: Vec::new(),
                    }
                }
                let (tags, nargs, intargs, floatargs) = if tags_given {
                    (
                        self.string_array("an array of tag names")?,
                        self.int_array("an array of tag argument counts (nargs)")?,
                        self.int_array("an array of integer tag arguments")?,
                        self.float_array("an array of float tag arguments")?,
                    )
                } else {
                    let here = self.peek_loc()?;
                    (none(&here), none(&here), none(&here), none(&here))
                };
                let stringargs = match self.peek(0)? {
                    Some(Token {
                        kind: TokenKind::Open,
                        ..
                    }) => Some(self.string_array("an array of string tag arguments")?),
                    _ => None,
                };
                let params = self.params()?;
                let args = SubdivArgs {
                    scheme,
                    scheme_at,
                    nvertices,
                    vertices,
                    tags,
                    nargs,
                    intargs,
                    floatargs,
                    stringargs,
                };
                self.target.subdivision_mesh(&at, &args, &params)
            }
            "TrimCurve" => {
                let args = TrimCurveArgs {
                    ncurves: self.int_array("an array of curve counts per loop (ncurves)")?,
                    order: self.int_array("an array of curve orders (order)")?,
                    knot: self.float_array("an array of knots (knot)")?,
                    min: self.float_array("an array of curve parameter minima (min)")?,
                    max: self.float_array("an array of curve parameter maxima (max)")?,
                    n: self.int_array("an array of control point counts (n)")?,
                    u: self.float_array("an array of control point u values (u)")?,
                    v: self.float_array("an array of control point v values (v)")?,
                    w: self.float_array("an array of control point weights (w)")?,
                };
                self.target.trim_curve(&at, &args)
            }
            "NuPatch" => {
                let u = self.nu_direction('u')?;
                let v = self.nu_direction('v')?;
                let params = self.params()?;
                self.target.nu_patch(&at, &u, &v, &params)
            }
            "Sphere" | "Cylinder" | "Paraboloid" => {
                let [r, zmin, zmax, thetamax] =
                    self.fixed::<4>("radius, zmin, zmax and thetamax")?;
                let q = match name {
                    "Sphere" => Quadric::Sphere {
                        radius: r,
                        zmin,
                        zmax,
                        thetamax,
                    },
                    "Cylinder" => Quadric::Cylinder {
                        radius: r,
                        zmin,
                        zmax,
                        thetamax,
                    },
                    _ => Quadric::Paraboloid {
                        rmax: r,
                        zmin,
                        zmax,
                        thetamax,
                    },
                };
                let params = self.params()?;
                self.target.quadric(&at, &q, &params)
            }
            "Cone" | "Disk" => {
                let [height, radius, thetamax] = self.fixed::<3>("height, radius and thetamax")?;
                let q = if name == "Cone" {
                    Quadric::Cone {
                        height,
                        radius,
                        thetamax,
                    }
                } else {
                    Quadric::Disk {
                        height,
                        radius,
                        thetamax,
                    }
                };
                let params = self.params()?;
                self.target.quadric(&at, &q, &params)
            }
            "Hyperboloid" => {
                let [x1, y1, z1, x2, y2, z2, thetamax] =
                    self.fixed::<7>("point1, point2 and thetamax (7 numbers)")?;
                let q = Quadric::Hyperboloid {
                    point1: [x1, y1, z1],
                    point2: [x2, y2, z2],
                    thetamax,
                };
                let params = self.params()?;
                self.target.quadric(&at, &q, &params)
            }
            "Torus" => {
                let [major_radius, minor_radius, phimin, phimax, thetamax] =
                    self.fixed::<5>("majorradius, minorradius, phimin, phimax and thetamax")?;
                let q = Quadric::Torus {
                    major_radius,
                    minor_radius,
                    phimin,
                    phimax,
                    thetamax,
                };
                let params = self.params()?;
                self.target.quadric(&at, &q, &params)
            }
            "Curves" => {
                let kind =
                    match self.keyword("a curve type", "curve type", &["linear", "cubic"], &[])? {
                        "linear" => CurveType::Linear,
                        _ => CurveType::Cubic,
                    };
                let nvertices = self.int_array("an array of curve vertex counts (nvertices)")?;
                let wrap = self.wrap()?;
                let params = self.params()?;
                self.target.curves(&at, kind, &nvertices, wrap, &params)
            }
            "Blobby" => {
                let nleaf_at = self.peek_loc()?;
                let nleaf = self.int("a leaf count (nleaf)")?;
                let code = self.int_array("an array of blobby code (integers)")?;
                let floats = self.float_array("an array of blobby floats")?;
                let strings = self.string_array("an array of blobby strings")?;
                let params = self.params()?;
                let args = BlobbyArgs {
                    nleaf,
                    nleaf_at,
                    code,
                    floats,
                    strings,
                };
                self.target.blobby(&at, &args, &params)
            }
            "Geometry" => {
                let name_at = self.peek_loc()?;
                let name = self.string("a geometry type name")?;
                let params = self.params()?;
                self.target.geometry(&at, &name, &name_at, &params)
            }
            "Points" => {
                let params = self.params()?;
                self.target.points(&at, &params)
            }
            "Polygon" => {
                let params = self.params()?;
                self.target.polygon(&at, &params)
            }
            "GeneralPolygon" => {
                let nvertices = self.int_array("an array of loop vertex counts (nvertices)")?;
                let params = self.params()?;
                self.target.general_polygon(&at, &nvertices, &params)
            }
            "PointsPolygons" => {
                let nvertices = self.int_array("an array of polygon vertex counts (nvertices)")?;
                let vertices = self.int_array("an array of vertex indices (vertices)")?;
                let params = self.params()?;
                self.target
                    .points_polygons(&at, &nvertices, &vertices, &params)
            }
            "PointsGeneralPolygons" => {
                let nloops = self.int_array("an array of loop counts (nloops)")?;
                let nvertices = self.int_array("an array of loop vertex counts (nvertices)")?;
                let vertices = self.int_array("an array of vertex indices (vertices)")?;
                let params = self.params()?;
                self.target
                    .points_general_polygons(&at, &nloops, &nvertices, &vertices, &params)
            }
            "Hider" => {
                let kind = self.string("a hider type")?;
                let params = self.params()?;
                self.target.hider(&at, &kind, &params)
            }
            "CropWindow" => {
                let w = self.fixed::<4>("4 numbers (xmin xmax ymin ymax)")?;
                self.target.crop_window(&at, w)
            }
            "Shutter" => {
                let [open, close] = self.fixed::<2>("2 numbers (open close)")?;
                self.target.shutter(&at, open, close)
            }
            "DepthOfField" => {
                let lens = match self.peek(0)? {
                    Some(Token {
                        kind: TokenKind::Number { .. },
                        ..
                    }) => Some(self.fixed::<3>("3 numbers (fstop focallength focaldistance)")?),
                    _ => None,
                };
                self.target.depth_of_field(&at, lens)
            }
            "PixelVariance" => {
                let v = self.number("a variance")?;
                self.target.pixel_variance(&at, v)
            }
            "RelativeDetail" => {
                let v = self.number("a detail scale")?;
                self.target.relative_detail(&at, v)
            }
            "Skew" => {
                let [angle, x1, y1, z1, x2, y2, z2] =
                    self.fixed::<7>("7 numbers (angle dx1 dy1 dz1 dx2 dy2 dz2)")?;
                let m = crate::basis::skew(angle, [x1, y1, z1], [x2, y2, z2])
                    .map_err(|m| Diagnostic::error(&at, m))?;
                self.target.concat_transform(&at, &m)
            }
            "Bound" => {
                // a hint for culling, which changes no image: read, unused
                self.fixed::<6>("a bound (xmin xmax ymin ymax zmin zmax)")?;
                Ok(())
            }
            "MakeTexture" | "MakeLatLongEnvironment" => {
                let picture = self.string("a picture file name")?;
                let texture = self.string("a texture file name")?;
                // wraps, filter and widths: lookups give their own here
                if name == "MakeTexture" {
                    self.string("an s wrap mode")?;
                    self.string("a t wrap mode")?;
                }
                self.string("a filter name")?;
                self.number("a filter width in s")?;
                self.number("a filter width in t")?;
                let _params = self.params()?;
                self.target.make_texture(&at, &picture, &texture)
            }
            "MakeCubeFaceEnvironment" => {
                let mut faces: [String; 6] = Default::default();
                for (face, what) in faces.iter_mut().zip([
                    "the +x face's picture",
                    "the -x face's picture",
                    "the +y face's picture",
                    "the -y face's picture",
                    "the +z face's picture",
                    "the -z face's picture",
                ]) {
                    *face = self.string(what)?;
                }
                let texture = self.string("a texture file name")?;
                let fov = self.number("the faces' field of view (degrees)")?;
                // filter and widths: lookups give their own here
                self.string("a filter name")?;
                self.number("a filter width in s")?;
                self.number("a filter width in t")?;
                let _params = self.params()?;
                self.target
                    .make_cube_face_environment(&at, &faces, &texture, fov)
            }
            "MakeShadow" => {
                let picture = self.string("a depth map (zfile) name")?;
                let texture = self.string("a shadow map file name")?;
                let _params = self.params()?;
                self.target.make_shadow(&at, &picture, &texture)
            }
            "ErrorHandler" => {
                let name = self.string("an error handler name")?;
                self.target.error_handler(&at, &name)
            }
            "GeometricRepresentation" => {
                let kind = self.string("a representation type")?;
                self.target.geometric_representation(&at, &kind)
            }
            "Matte" => {
                let on = self.int("0 or 1")?;
                self.target.matte(&at, on != 0)
            }
            "TextureCoordinates" => {
                let st = self.fixed::<8>("8 numbers (s1 t1 s2 t2 s3 t3 s4 t4)")?;
                self.target.texture_coordinates(&at, st)
            }
            "CoordSysTransform" => {
                let name = self.string("a coordinate system name")?;
                self.target.coord_sys_transform(&at, &name)
            }
            "Detail" => {
                let b = self.fixed::<6>("a bound (xmin xmax ymin ymax zmin zmax)")?;
                self.target.detail(&at, b)
            }
            "DetailRange" => {
                let r = self.fixed::<4>(
                    "4 numbers (minvisible lowertransition uppertransition maxvisible)",
                )?;
                self.target.detail_range(&at, r)
            }
            "MotionBegin" => self.motion_begin(&at),
            "MotionEnd" => {
                if self.motion.take().is_none() {
                    return Err(Diagnostic::error(
                        &at,
                        "`MotionEnd` without a matching `MotionBegin`",
                    ));
                }
                Ok(())
            }
            "ArchiveBegin" => self.inline_archive(),
            "ArchiveEnd" => Err(Diagnostic::error(
                &at,
                "`ArchiveEnd` without a matching `ArchiveBegin`",
            )),
            "Procedural" => {
                let name = self.string("a procedural name")?;
                let args = self.string_array("an array of procedural arguments")?;
                let bound = self.fixed::<6>("a bound (xmin xmax ymin ymax zmin zmax)")?;
                match self.target.procedural(&at, &name, &args, bound)? {
                    Some((shown, text)) => {
                        // the generated RIB cannot change the caller's state
                        self.target.attribute_begin(&at)?;
                        self.include(&at, &shown, text)?;
                        self.target.attribute_end(&at)
                    }
                    None => Ok(()),
                }
            }
            "ReadArchive" => {
                let name = self.string("an archive name")?;
                let _params = self.params()?;
                self.read_archive(&at, &name)
            }
            "ObjectBegin" => self.object_definition(),
            "ObjectEnd" => Err(Diagnostic::error(
                &at,
                "`ObjectEnd` without a matching `ObjectBegin`",
            )),
            "ObjectInstance" => {
                let handle_at = self.peek_loc()?;
                let handle = self.object_handle()?;
                let Some(object) = self.objects.get(&handle) else {
                    return Err(Diagnostic::error(
                        &handle_at,
                        format!("`ObjectInstance`: no object {handle} (define it with ObjectBegin {handle} … ObjectEnd)"),
                    ));
                };
                let (file, text, start, id, instanceable) = (
                    Arc::clone(&object.body.at.file),
                    object.body.text.clone(),
                    object.body.at.clone(),
                    object.id,
                    object.instanceable,
                );
                if self.target.object_instance(&at, id, instanceable)? {
                    // drawn as an instance of an earlier drawing
                    return Ok(());
                }
                // the definition runs here, with the attributes in force, in
                // an attribute block of its own
                self.target.attribute_begin(&at)?;
                self.parse_in_place(file, &text, start)?;
                self.target.attribute_end(&at)?;
                self.target.object_instance_end(&at, id)
            }
            _ => match NOT_SUPPORTED.iter().find(|(r, _)| *r == name) {
                Some((req, why)) => {
                    self.warn_once(
                        req,
                        &format!("`{req}` is not supported ({why}); ignored (reported once)"),
                    );
                    self.skip_arguments()
                }
                None => self.skip_unknown(name),
            },
        }
    }

    /// A warning at the current request, once per `key`.
    fn warn_once(&mut self, key: &str, message: &str) {
        if self.warned.insert(key.to_string()) {
            self.target.warn(Diagnostic::warning(&self.at, message));
        }
    }

    /// Skips the tokens up to the next request name.
    fn skip_arguments(&mut self) -> RiResult {
        while let Some(tok) = self.peek(0)? {
            if let TokenKind::Word(_) = tok.kind {
                break;
            }
            self.next()?;
        }
        Ok(())
    }

    /// `MotionBegin [times]`: later requests of the block are the time
    /// samples; the first of each is kept (a warning says so once).
    fn motion_begin(&mut self, at: &Location) -> RiResult {
        let times = self.float_array("an array of times")?;
        if self.motion.is_some() {
            return Err(Diagnostic::error(at, "`MotionBegin` inside a motion block"));
        }
        if times.values.is_empty() {
            return Err(Diagnostic::error(
                &times.at,
                "`MotionBegin` needs at least one time",
            ));
        }
        self.warn_once(
            "MotionBegin",
            &format!(
                "motion blur is not supported yet: each motion block renders its first time sample (t = {}) (reported once)",
                times.values[0]
            ),
        );
        self.motion = Some((times.values.len(), 0));
        Ok(())
    }

    /// `ArchiveBegin "name"` … `ArchiveEnd`: the text between is kept, not
    /// run, as the archive `name` (for `ReadArchive`; nested inline
    /// archives are part of it).
    fn inline_archive(&mut self) -> RiResult {
        let begin = self.at.clone();
        let name = self.string("an archive name")?;
        let _params = self.params()?;
        let archive = self.capture_until("ArchiveBegin", "ArchiveEnd", &begin)?;
        self.inline.insert(name, archive);
        Ok(())
    }

    /// `ReadArchive "name"`: an inline archive of that name, else the file
    /// the target finds, parsed here as if written in its place (with the
    /// declarations and inline archives in force).
    fn read_archive(&mut self, at: &Location, name: &str) -> RiResult {
        if self.depth >= MAX_ARCHIVE_DEPTH {
            return Err(Diagnostic::error(
                at,
                format!("archives nested more than {MAX_ARCHIVE_DEPTH} deep (does {name:?} read itself?)"),
            ));
        }
        let (file, text, start) = match self.inline.get(name) {
            Some(a) => (Arc::clone(&a.at.file), a.text.clone(), a.at.clone()),
            None => {
                let (shown, text) = self.target.read_archive(at, name)?;
                return self.include(at, &shown, text);
            }
        };
        self.parse_in_place(file, &text, start)
    }

    /// Parses `text` (named `shown` in messages) here, as an archive.
    fn include(&mut self, at: &Location, shown: &str, text: String) -> RiResult {
        if self.depth >= MAX_ARCHIVE_DEPTH {
            return Err(Diagnostic::error(
                at,
                format!("archives nested more than {MAX_ARCHIVE_DEPTH} deep (does {shown:?} read itself?)"),
            ));
        }
        let file: Arc<str> = shown.into();
        let start = Location::new(&file, 1, 1);
        self.parse_in_place(file, &text, start)
    }

    /// Parses `text` of `file` from `start` here, with the declarations and
    /// inline archives in force.
    fn parse_in_place(&mut self, file: Arc<str>, text: &str, start: Location) -> RiResult {
        let mut sub = Parser {
            lex: Lexer::new_at(text, &file, start.line, start.col),
            ahead: VecDeque::new(),
            decls: std::mem::take(&mut self.decls),
            warned: std::mem::take(&mut self.warned),
            inline: std::mem::take(&mut self.inline),
            objects: std::mem::take(&mut self.objects),
            depth: self.depth + 1,
            motion: None,
            request: String::new(),
            at: start,
            target: &mut *self.target,
        };
        // each level holds a parser and a request's frames: grow the
        // stack rather than overflow it
        let result = stacker::maybe_grow(256 * 1024, 4 * 1024 * 1024, || sub.run());
        self.decls = sub.decls;
        self.warned = sub.warned;
        self.inline = sub.inline;
        self.objects = sub.objects;
        result
    }

    /// `ObjectBegin handle` … `ObjectEnd`: the definition is kept as text
    /// (not run where it stands), for `ObjectInstance handle`.
    fn object_definition(&mut self) -> RiResult {
        let begin = self.at.clone();
        let handle = self.object_handle()?;
        let (body, words) = self.capture_words("ObjectBegin", "ObjectEnd", &begin)?;
        let instanceable = words.iter().all(|w| INSTANCEABLE.contains(&w.as_str()));
        let id = NEXT_OBJECT_ID.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        self.objects.insert(
            handle,
            ObjectDefinition {
                body,
                id,
                instanceable,
            },
        );
        Ok(())
    }

    /// An object handle: a number (`ObjectBegin 3`) or a string, as text.
    fn object_handle(&mut self) -> RiResult<String> {
        match self.next()? {
            Some(Token {
                kind: TokenKind::Number { text, .. },
                ..
            }) => Ok(text.to_string()),
            Some(Token {
                kind: TokenKind::Str(s),
                ..
            }) => Ok(format!("{s:?}")),
            other => Err(self.expected("an object handle (a number or a string)", other.as_ref())),
        }
    }

    /// The text from the next token up to the `end` that closes `begin`
    /// (nested pairs included), kept with where it starts.
    fn capture_until(
        &mut self,
        begin: &str,
        end: &str,
        opened: &Location,
    ) -> RiResult<InlineArchive> {
        Ok(self.capture_words(begin, end, opened)?.0)
    }

    /// [`Self::capture_until`], with the request names the text holds.
    fn capture_words(
        &mut self,
        begin: &str,
        end: &str,
        opened: &Location,
    ) -> RiResult<(InlineArchive, Vec<String>)> {
        let first = self.peek(0)?.map(|t| (t.start, t.line, t.col));
        let mut depth = 1u32;
        let mut words = Vec::new();
        while let Some(tok) = self.next()? {
            match tok.kind {
                TokenKind::Word(w) if w == begin => {
                    depth += 1;
                    words.push(w.to_string());
                }
                TokenKind::Word(w) if w == end => {
                    depth -= 1;
                    if depth == 0 {
                        let (start, line, col) = first.expect("a token was read");
                        let text = self.lex.slice(start, tok.start).to_string();
                        let at = Location::new(self.lex.file(), line, col);
                        return Ok((InlineArchive { text, at }, words));
                    }
                    words.push(w.to_string());
                }
                TokenKind::Word(w) if !words.iter().any(|x| x == w) => {
                    words.push(w.to_string());
                }
                _ => {}
            }
        }
        Err(Diagnostic::error(
            opened,
            format!("`{begin}` is not closed by `{end}` before the end of the file"),
        ))
    }

    /// A `[ ... ]` argument's tokens with their locations.
    fn array_tokens(&mut self, what: &str) -> RiResult<(Location, Vec<(Token<'a>, Location)>)> {
        let tok = self.next()?;
        let open = match tok {
            Some(
                t @ Token {
                    kind: TokenKind::Open,
                    ..
                },
            ) => t,
            other => return Err(self.expected(what, other.as_ref())),
        };
        let open_at = self.lex.loc(&open);
        let mut items = Vec::new();
        loop {
            let Some(tok) = self.next()? else {
                return Err(Diagnostic::error(
                    &open_at,
                    "unclosed `[`: end of file before `]`",
                ));
            };
            let loc = self.lex.loc(&tok);
            match &tok.kind {
                TokenKind::Close => break,
                TokenKind::Open => {
                    return Err(Diagnostic::error(&loc, "arrays cannot be nested"));
                }
                TokenKind::Word(w) => {
                    return Err(Diagnostic::error(
                        &open_at,
                        format!("unclosed `[`: found request `{w}` before `]`"),
                    ))
                }
                _ => items.push((tok, loc)),
            }
        }
        Ok((open_at, items))
    }

    /// An array whose items `convert` turns into values, each with its
    /// location; `convert` hands back a token of the wrong kind.
    fn typed_array<V>(
        &mut self,
        what: &str,
        convert: impl Fn(TokenKind<'a>, &Location) -> Result<RiResult<V>, TokenKind<'a>>,
    ) -> RiResult<ArrayArg<V>> {
        let (at, items) = self.array_tokens(what)?;
        let mut values = Vec::with_capacity(items.len());
        let mut locs = Vec::with_capacity(items.len());
        for (tok, loc) in items {
            match convert(tok.kind, &loc) {
                Ok(v) => values.push(v?),
                Err(other) => {
                    return Err(Diagnostic::error(
                        &loc,
                        format!("`{}` expects {what}, found {other}", self.request),
                    ))
                }
            }
            locs.push(loc);
        }
        Ok(ArrayArg {
            values,
            at,
            items: locs,
        })
    }

    fn int_array(&mut self, what: &str) -> RiResult<ArrayArg<i32>> {
        let request = self.request.clone();
        self.typed_array(what, |kind, loc| match kind {
            TokenKind::Number { value, .. } => Ok(to_int(value).ok_or_else(|| {
                Diagnostic::error(
                    loc,
                    format!("`{request}` expects {what}: {value} is not an integer"),
                )
            })),
            TokenKind::BadNumber { text, why } => Ok(Err(bad_number(loc, text, why))),
            other => Err(other),
        })
    }

    /// Numbers; `inf` and `infinity` (any case, optionally signed `+`) are
    /// infinity here, as RenderMan writes infinitely sharp creases.
    /// `n order [knots] min max` of one `NuPatch` direction.
    fn nu_direction(&mut self, d: char) -> RiResult<NuDirection> {
        let n_at = self.peek_loc()?;
        let n = self.int(&format!("a {d} control point count (n{d})"))?;
        let order_at = self.peek_loc()?;
        let order = self.int(&format!("a {d} order ({d}order)"))?;
        let knots = self.float_array(&format!("an array of {d} knots ({d}knot)"))?;
        let range_at = self.peek_loc()?;
        let min = self.number(&format!("the lowest {d} drawn ({d}min)"))?;
        let max = self.number(&format!("the highest {d} drawn ({d}max)"))?;
        Ok(NuDirection {
            n,
            n_at,
            order,
            order_at,
            knots,
            min,
            max,
            range_at,
        })
    }

    fn float_array(&mut self, what: &str) -> RiResult<ArrayArg<f64>> {
        self.typed_array(what, |kind, loc| match kind {
            TokenKind::Number { value, .. } => Ok(Ok(value)),
            TokenKind::BadNumber { text, .. }
                if ["inf", "+inf", "infinity", "+infinity"]
                    .contains(&text.to_ascii_lowercase().as_str()) =>
            {
                Ok(Ok(f64::INFINITY))
            }
            TokenKind::BadNumber { text, why } => Ok(Err(bad_number(loc, text, why))),
            other => Err(other),
        })
    }

    fn string_array(&mut self, what: &str) -> RiResult<ArrayArg<String>> {
        self.typed_array(what, |kind, _| match kind {
            TokenKind::Str(s) => Ok(Ok(s)),
            other => Err(other),
        })
    }

    fn skip_unknown(&mut self, name: &str) -> RiResult {
        self.warn_once(
            name,
            &format!("unknown request `{name}` ignored (reported once)"),
        );
        self.skip_arguments()
    }

    /// Where the next token starts (the request itself at end of file).
    fn peek_loc(&mut self) -> RiResult<Location> {
        let at = self.at.clone();
        Ok(match self.peek(0)? {
            Some(t) => {
                let t = t.clone();
                self.lex.loc(&t)
            }
            None => at,
        })
    }

    fn number(&mut self, what: &str) -> RiResult<f64> {
        let tok = self.next()?;
        match tok.as_ref().map(|t| &t.kind) {
            Some(TokenKind::Number { value, .. }) => Ok(*value),
            _ => Err(self.expected(what, tok.as_ref())),
        }
    }

    fn int(&mut self, what: &str) -> RiResult<i32> {
        let at = self.peek_loc()?;
        let v = self.number(what)?;
        to_int(v).ok_or_else(|| {
            Diagnostic::error(
                &at,
                format!(
                    "`{}` expects {what}, found {v}, not an integer",
                    self.request
                ),
            )
        })
    }

    fn string(&mut self, what: &str) -> RiResult<String> {
        let tok = self.next()?;
        match tok {
            Some(Token {
                kind: TokenKind::Str(s),
                ..
            }) => Ok(s),
            _ => Err(self.expected(what, tok.as_ref())),
        }
    }

    /// `N` numbers, bare or as one array.
    fn fixed<const N: usize>(&mut self, what: &str) -> RiResult<[f64; N]> {
        let mut out = [0.0; N];
        if let Some(Token {
            kind: TokenKind::Open,
            ..
        }) = self.peek(0)?
        {
            let open = self.next()?.expect("peeked");
            let open_at = self.lex.loc(&open);
            match self.array(&open_at)? {
                Array::Numbers(v) if v.len() == N => out.copy_from_slice(&v),
                Array::Numbers(v) => {
                    return Err(Diagnostic::error(
                        &open_at,
                        format!(
                            "`{}` expects {what}, the array has {}",
                            self.request,
                            v.len()
                        ),
                    ))
                }
                Array::Strings(_) => {
                    return Err(Diagnostic::error(
                        &open_at,
                        format!(
                            "`{}` expects {what}, found an array of strings",
                            self.request
                        ),
                    ))
                }
            }
        } else {
            for x in &mut out {
                *x = self.number(what)?;
            }
        }
        Ok(out)
    }

    /// The rest of an array after its `[`.
    fn array(&mut self, open_at: &Location) -> RiResult<Array> {
        let mut numbers = Vec::new();
        let mut strings = Vec::new();
        loop {
            let Some(tok) = self.next()? else {
                return Err(Diagnostic::error(
                    open_at,
                    "unclosed `[`: end of file before `]`",
                ));
            };
            match tok.kind {
                TokenKind::Close => break,
                TokenKind::Number { value, .. } if strings.is_empty() => numbers.push(value),
                TokenKind::Str(s) if numbers.is_empty() => strings.push(s),
                TokenKind::Number { .. } | TokenKind::Str(_) => {
                    return Err(Diagnostic::error(
                        &self.lex.loc(&tok),
                        format!("array mixes numbers and strings at {}", tok.kind),
                    ))
                }
                TokenKind::BadNumber { text, why } => {
                    return Err(Diagnostic::error(
                        &self.lex.loc(&tok),
                        format!("bad number `{text}`: {why}"),
                    ))
                }
                TokenKind::Open => {
                    return Err(Diagnostic::error(
                        &self.lex.loc(&tok),
                        "arrays cannot be nested",
                    ));
                }
                TokenKind::Word(w) => {
                    return Err(Diagnostic::error(
                        open_at,
                        format!("unclosed `[`: found request `{w}` before `]`"),
                    ))
                }
            }
        }
        Ok(if strings.is_empty() {
            Array::Numbers(numbers)
        } else {
            Array::Strings(strings)
        })
    }

    fn light_handle(&mut self, after_name: bool) -> RiResult<LightHandle> {
        let at = self.peek_loc()?;
        let first = self.peek(0)?.map(|t| t.kind.clone());
        match first {
            Some(TokenKind::Number { value, .. }) => {
                self.next()?;
                let n = to_int(value).ok_or_else(|| {
                    Diagnostic::error(&at, format!("light handle {value} is not an integer"))
                })?;
                Ok(LightHandle::Number(i64::from(n)))
            }
            Some(TokenKind::Str(s)) => {
                // A string followed by a value is a parameter name: the
                // handle was left out (pre-3.2 RIB has none).
                let second = self.peek(1)?.map(|t| t.kind.clone());
                let is_param = matches!(
                    second,
                    Some(TokenKind::Number { .. } | TokenKind::BadNumber { .. } | TokenKind::Open)
                );
                if after_name && is_param {
                    return Err(Diagnostic::error(
                        &at,
                        format!("`LightSource` needs a light handle (a number or a string) before the parameter {s:?}"),
                    ));
                }
                self.next()?;
                Ok(LightHandle::Name(s))
            }
            _ => {
                let tok = self.next()?;
                Err(self.expected("a light handle (a number or a string)", tok.as_ref()))
            }
        }
    }

    fn basis(&mut self) -> RiResult<BasisArg> {
        let at = self.peek_loc()?;
        if let Some(Token {
            kind: TokenKind::Str(_),
            ..
        }) = self.peek(0)?
        {
            let name = self.string("a basis")?;
            let Some((matrix, _)) = basis::named(&name) else {
                return Err(Diagnostic::error(
                    &at,
                    format!(
                        "unknown basis {name:?} (expected {} or 16 numbers)",
                        basis::NAMES
                    ),
                ));
            };
            return Ok(BasisArg {
                name: Some(name),
                matrix,
            });
        }
        let m = self.fixed::<16>("a basis name or a 4x4 basis matrix (16 numbers)")?;
        let mut matrix = [[0.0; 4]; 4];
        for (i, row) in matrix.iter_mut().enumerate() {
            row.copy_from_slice(&m[i * 4..i * 4 + 4]);
        }
        Ok(BasisArg { name: None, matrix })
    }

    fn patch_type(&mut self) -> RiResult<PatchType> {
        Ok(
            match self.keyword("a patch type", "patch type", &["bicubic", "bilinear"], &[])? {
                "bicubic" => PatchType::Bicubic,
                _ => PatchType::Bilinear,
            },
        )
    }

    fn wrap(&mut self) -> RiResult<Wrap> {
        Ok(
            match self.keyword(
                "\"periodic\" or \"nonperiodic\"",
                "wrap mode",
                &["periodic", "nonperiodic"],
                &[("nowrap", "nonperiodic"), ("wrap", "periodic")],
            )? {
                "periodic" => Wrap::Periodic,
                _ => Wrap::Nonperiodic,
            },
        )
    }

    /// A string argument that must be one of `choices`. Spellings other
    /// renderers accept where the meaning is clear (`legacy`: spelling and
    /// what it means, e.g. `"nowrap"`; or a choice in other letter case)
    /// are read as their choice with one warning per spelling; anything
    /// else is a located error listing the choices.
    fn keyword(
        &mut self,
        what: &str,
        noun: &str,
        choices: &[&'static str],
        legacy: &[(&str, &'static str)],
    ) -> RiResult<&'static str> {
        let at = self.peek_loc()?;
        let given = self.string(what)?;
        if let Some(&c) = choices.iter().find(|&&c| c == given) {
            return Ok(c);
        }
        let lower = given.to_ascii_lowercase();
        let meant = choices
            .iter()
            .copied()
            .find(|&c| c == lower)
            .or_else(|| legacy.iter().find(|(l, _)| *l == lower).map(|&(_, c)| c));
        match meant {
            Some(c) => {
                if self.warned.insert(format!("spelling {given}")) {
                    self.target.warn(Diagnostic::warning(
                        &at,
                        format!("{given:?} read as {c:?}, the RISpec's spelling (reported once)"),
                    ));
                }
                Ok(c)
            }
            None => {
                let list: Vec<String> = choices.iter().map(|c| format!("{c:?}")).collect();
                let expected = match list.split_last() {
                    Some((last, rest)) if !rest.is_empty() => {
                        format!("{} or {last}", rest.join(", "))
                    }
                    _ => list.concat(),
                };
                Err(Diagnostic::error(
                    &at,
                    format!("unknown {noun} {given:?} (expected {expected})"),
                ))
            }
        }
    }

    /// `"name" value` pairs up to the next request.
    fn params(&mut self) -> RiResult<ParamList> {
        let mut list = ParamList::default();
        while let Some(Token {
            kind: TokenKind::Str(_),
            ..
        }) = self.peek(0)?
        {
            let tok = self.next()?.expect("peeked");
            let loc = self.lex.loc(&tok);
            let TokenKind::Str(text) = tok.kind else {
                unreachable!("peeked a string")
            };
            let value = self.next()?;
            let array = match value.as_ref().map(|t| &t.kind) {
                Some(TokenKind::Open) => {
                    let open_at = self.lex.loc(value.as_ref().expect("matched"));
                    self.array(&open_at)?
                }
                Some(TokenKind::Number { value, .. }) => Array::Numbers(vec![*value]),
                Some(TokenKind::Str(s)) => Array::Strings(vec![s.clone()]),
                Some(TokenKind::BadNumber { .. }) => return Err(self.expected("", value.as_ref())),
                _ => {
                    return Err(Diagnostic::error(
                        &loc,
                        format!("parameter {text:?} of `{}` has no value", self.request),
                    ))
                }
            };
            list.params.push(self.typed(&text, loc, array)?);
        }
        Ok(list)
    }

    /// Gives a parameter its declared type and checks the values against it.
    fn typed(&self, text: &str, loc: Location, array: Array) -> RiResult<Param> {
        let err = |m: String| Diagnostic::error(&loc, m);
        let inline = params::parse_inline(text)
            .map_err(|m| err(format!("bad inline declaration {text:?}: {m}")))?;
        let (name, decl, source) = match inline {
            Some((decl, name)) => (name.to_string(), decl, DeclSource::Inline),
            None => match self.decls.lookup(text) {
                Some(decl) => (text.to_string(), decl, DeclSource::Declared),
                None => {
                    let ty = match array {
                        Array::Numbers(_) => Type::Float,
                        Array::Strings(_) => Type::String,
                    };
                    (
                        text.to_string(),
                        params::Decl::new(Class::Uniform, ty),
                        DeclSource::Inferred,
                    )
                }
            },
        };
        let values = match (array, decl.ty) {
            (Array::Strings(s), Type::String) => Values::Strings(s),
            (Array::Numbers(v), Type::Integer) => {
                let ints: Option<Vec<i32>> = v.iter().map(|&x| to_int(x)).collect();
                Values::Integers(ints.ok_or_else(|| {
                    err(format!(
                        "parameter {name:?} is declared `{decl}` but has a non-integer value"
                    ))
                })?)
            }
            (Array::Numbers(v), ty) if ty.is_numeric() => Values::Floats(v),
            (Array::Strings(_), _) => {
                return Err(err(format!(
                    "parameter {name:?} is declared `{decl}` but has string values"
                )))
            }
            (Array::Numbers(_), _) => {
                return Err(err(format!(
                    "parameter {name:?} is declared `{decl}` but has numeric values"
                )))
            }
        };
        let n = values.len();
        let stride = decl.stride();
        if n == 0 {
            return Err(err(format!("parameter {name:?} has no values")));
        }
        if n % stride != 0 {
            return Err(err(format!(
                "parameter {name:?} is declared `{decl}`: it needs a multiple of {stride} values, got {n}"
            )));
        }
        if decl.class == Class::Constant && n != stride {
            return Err(err(format!(
                "parameter {name:?} is declared `{decl}`: it needs exactly {stride} values, got {n}"
            )));
        }
        Ok(Param {
            name,
            decl,
            source,
            values,
            loc,
        })
    }
}

/// Integral values in `i32` range; RIB has no separate integer syntax.
fn to_int(v: f64) -> Option<i32> {
    (v.fract() == 0.0 && v >= f64::from(i32::MIN) && v <= f64::from(i32::MAX)).then_some(v as i32)
}

fn bad_number(loc: &Location, text: &str, why: &str) -> Diagnostic {
    Diagnostic::error(loc, format!("bad number `{text}`: {why}"))
}
