//! `NuPatch`: a non-uniform B-spline surface becomes one bicubic Bezier
//! patch per knot span (in both directions) inside umin..umax, vmin..vmax,
//! exactly: each span's Bezier control points are blossoms of the spline
//! (de Boor's algorithm with a parameter per level), and orders 2 and 3
//! are degree-elevated to 4, which is exact too.
//!
//! A rational surface (`Pw` with weights other than 1) goes through the
//! same steps in homogeneous coordinates, and its spans become rational
//! Bezier patches (points and weights), which the GPU evaluates as such.
//!
//! Vertex variables that feed shader parameters go through the same
//! basis as P: each span's 16 Bezier control values (divided by the
//! control weights where rational, so the GPU's weighted sum gives the
//! rational interpolation).
//!
//! Orders 5 to 32 keep their degrees: each span becomes a Bezier net
//! (`reyes_pipeline::BezierNet`, homogeneous control points and weights),
//! which the GPU splits (`bezier_net.wgsl`, in steps of bounded cost) and
//! dices exactly through its table-patch path; shader-bound primitive
//! variables on them are the net's own Bezier control values.
//!
//! Patches run over their spans' knot values (u, v as the RISpec gives
//! them to shaders). The current trim loops (`TrimCurve`, `trim.rs`) drop
//! the spans they remove and mark those they cross for the GPU's
//! per-sample trim. Orders above 32 are skipped with a warning (the
//! shading glue keeps a net's Bernstein weights in fixed private arrays;
//! `reyes_pipeline::bezier_net::MAX_NET_DEGREE`).

use super::super::trim::{BoxTrim, TrimSet};
use super::patches::to_camera;
use super::{primvars, Primitive};
use crate::diag::{Diagnostic, RiResult};
use crate::rib::{Class, DeclSource, NuDirection, ParamList, Type, Values};
use reyes_pipeline::{BezierPatch, PrimitiveRef};

const WHAT: &str = "`NuPatch`";

/// The highest order drawn: orders up to 4 become bicubic patches, higher
/// ones Bezier nets of their own degree (`reyes_pipeline::bezier_net`).
const MAX_ORDER: usize = reyes_pipeline::bezier_net::MAX_NET_DEGREE as usize + 1;

/// The variables a NuPatch understands; others are warned about once.
const SUPPORTED: [&str; 7] = ["P", "Pw", "Cs", "Os", "st", "s", "t"];

/// One direction, checked.
struct Direction {
    n: usize,
    /// Degree (order - 1).
    degree: usize,
    knots: Vec<f64>,
    min: f64,
    max: f64,
}

impl Direction {
    fn check(d: &NuDirection, name: char) -> RiResult<Option<Direction>> {
        if d.n < 2 {
            return Err(Diagnostic::error(
                &d.n_at,
                format!("{WHAT}: n{name} must be at least 2, got {}", d.n),
            ));
        }
        if d.order < 2 || d.order > d.n {
            return Err(Diagnostic::error(
                &d.order_at,
                format!(
                    "{WHAT}: {name}order must be 2 to n{name} ({}), got {}",
                    d.n, d.order
                ),
            ));
        }
        let (n, order) = (d.n as usize, d.order as usize);
        let knots = &d.knots.values;
        if knots.len() != n + order {
            return Err(Diagnostic::error(
                &d.knots.at,
                format!(
                    "{WHAT} needs n{name} + {name}order = {} {name} knots, got {}",
                    n + order,
                    knots.len()
                ),
            ));
        }
        for i in 1..knots.len() {
            if knots[i] < knots[i - 1] || !knots[i].is_finite() {
                return Err(Diagnostic::error(
                    d.knots.item_at(i),
                    format!(
                        "{WHAT}: the {name} knots must not decrease ({} after {})",
                        knots[i],
                        knots[i - 1]
                    ),
                ));
            }
        }
        let (lo, hi) = (knots[order - 1], knots[n]);
        let (min, max) = (d.min.max(lo), d.max.min(hi));
        if min >= max {
            return Err(Diagnostic::error(
                &d.range_at,
                format!(
                    "{WHAT}: {name}min .. {name}max ({} .. {}) leaves nothing of the surface's {lo} .. {hi}",
                    d.min, d.max
                ),
            ));
        }
        if order > MAX_ORDER {
            return Ok(None);
        }
        Ok(Some(Direction {
            n,
            degree: order - 1,
            knots: knots.clone(),
            min,
            max,
        }))
    }

    /// The spans drawn: (segment index, a, b) with the span's knot interval
    /// clipped to min .. max.
    fn spans(&self) -> Vec<(usize, f64, f64)> {
        (self.degree..self.n)
            .filter_map(|m| {
                let (a, b) = (self.knots[m].max(self.min), self.knots[m + 1].min(self.max));
                (a < b).then_some((m - self.degree, a, b))
            })
            .collect()
    }

    /// The blossom of the spline with control points `points` (this
    /// direction's) in span `m` at `ts` (one per degree).
    fn blossom<const N: usize>(&self, points: &[[f64; N]], m: usize, ts: &[f64]) -> [f64; N] {
        let p = self.degree;
        let mut d: Vec<[f64; N]> = points[m - p..=m].to_vec();
        for (r, &t) in ts.iter().enumerate() {
            let r = r + 1;
            for j in (r..=p).rev() {
                let i = m - p + j;
                let (u0, u1) = (self.knots[i], self.knots[i + p + 1 - r]);
                let a = if u1 > u0 { (t - u0) / (u1 - u0) } else { 0.0 };
                let (prev, cur) = (d[j - 1], d[j]);
                d[j] = std::array::from_fn(|c| (1.0 - a) * prev[c] + a * cur[c]);
            }
        }
        d[p]
    }

    /// The Bezier control points of span `m` over a .. b, of degree
    /// `degree` (at least the spline's: lower ones are elevated, exactly).
    fn bezier_of_degree<const N: usize>(
        &self,
        points: &[[f64; N]],
        m: usize,
        a: f64,
        b: f64,
        degree: usize,
    ) -> Vec<[f64; N]> {
        let p = self.degree;
        let mut b_pts: Vec<[f64; N]> = (0..=p)
            .map(|j| {
                let ts: Vec<f64> = (0..p).map(|k| if k < p - j { a } else { b }).collect();
                self.blossom(points, m, &ts)
            })
            .collect();
        // degree elevation: exact
        while b_pts.len() < degree + 1 {
            let q = b_pts.len(); // degree + 1 before
            let mut e = Vec::with_capacity(q + 1);
            e.push(b_pts[0]);
            for i in 1..q {
                let w = i as f64 / q as f64;
                e.push(std::array::from_fn(|c| {
                    w * b_pts[i - 1][c] + (1.0 - w) * b_pts[i][c]
                }));
            }
            e.push(b_pts[q - 1]);
            b_pts = e;
        }
        b_pts
    }

    /// The Bezier control values of degree `degree` of span `m` over
    /// a .. b as weights of the control points that reach the span:
    /// (index, weight per Bezier control value).
    fn bezier_basis_of_degree(
        &self,
        m: usize,
        a: f64,
        b: f64,
        degree: usize,
    ) -> Vec<(usize, Vec<f64>)> {
        let mut impulse = vec![[0.0]; self.n];
        (m - self.degree..=m)
            .map(|i| {
                impulse[i] = [1.0];
                let control = self.bezier_of_degree(&impulse, m, a, b, degree);
                impulse[i] = [0.0];
                (i, control.iter().map(|c| c[0]).collect())
            })
            .collect()
    }
}

impl Primitive<'_> {
    /// `NuPatch nu uorder uknot umin umax nv vorder vknot vmin vmax`.
    pub fn nu_patch(&mut self, u: &NuDirection, v: &NuDirection, params: &ParamList) -> RiResult {
        let at = self.at;
        self.require_world(WHAT)?;
        let (du, dv) = (Direction::check(u, 'u')?, Direction::check(v, 'v')?);
        let (nu, nv) = (u.n as usize, v.n as usize);
        let (su, sv) = (nu - u.order as usize + 1, nv - v.order as usize + 1);
        let expected = |class: Class| match class {
            Class::Constant => (1, "one for the surface"),
            Class::Uniform => (su * sv, "one per segment"),
            // facevarying: as varying (RISpec: per segment corner)
            Class::Varying | Class::FaceVarying => ((su + 1) * (sv + 1), "one per segment corner"),
            Class::Vertex | Class::FaceVertex => (nu * nv, "one per control point"),
        };
        let m = self.object_to_camera("a NuPatch")?;
        let mut vars = self.bindable(params, &SUPPORTED, &m);
        self.check_primvar_counts(WHAT, params, expected, |n| {
            SUPPORTED.contains(&n) || vars.iter().any(|v| v.name == n)
        })?;
        // the standard variables the records' corners cannot hold feed the
        // shading globals
        vars.extend(self.globals(params, |name, class| match name {
            "Cs" => matches!(class, Class::Constant | Class::Uniform | Class::Varying),
            "Os" => matches!(class, Class::Constant | Class::Uniform),
            _ => matches!(class, Class::Constant | Class::Varying),
        }));
        let (Some(du), Some(dv)) = (du, dv) else {
            self.out.warn_once(
                "NuPatch order".into(),
                at,
                format!(
                    "{WHAT} of order above {MAX_ORDER} is not supported; skipped (reported once)"
                ),
            );
            return Ok(());
        };
        let points = self.nu_points(params, nu * nv)?;
        let colour = |name: &str| -> RiResult<Option<(Class, Vec<[f64; 3]>)>> {
            let Some(p) = params
                .get(name)
                .filter(|p| p.source != DeclSource::Inferred)
            else {
                return Ok(None);
            };
            match p
                .floats()
                .filter(|_| p.decl.ty == Type::Color && p.decl.array == 1)
            {
                Some(v) => Ok(Some((
                    p.decl.class,
                    v.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
                ))),
                None => Err(Diagnostic::error(
                    &p.loc,
                    format!("{name:?} must be a color, not `{}`", p.decl),
                )),
            }
        };
        let (cs, os) = (colour("Cs")?, colour("Os")?);
        for (name, c) in [("Cs", &cs), ("Os", &os)] {
            let ok = match c {
                None | Some((Class::Constant | Class::Uniform, _)) => true,
                Some((Class::Varying, _)) => name == "Cs",
                Some(_) => false,
            };
            if !ok && !self.feeds_globals() {
                let p = params.get(name).expect("given");
                self.out.warn_once(
                    format!("nupatch {name}"),
                    &p.loc,
                    format!(
                        "`{}` {name:?} is not supported on a NuPatch yet: using the attribute {} (reported once)",
                        p.decl,
                        if name == "Cs" { "Color" } else { "Opacity" }
                    ),
                );
            }
        }
        let st = self.nu_st(params)?;
        let (color, opacity) = (self.state.color, self.state.opacity);
        let per_patch = |c: &Option<(Class, Vec<[f64; 3]>)>, seg: usize, default: [f64; 3]| match c
        {
            Some((Class::Constant, v)) => v[0],
            Some((Class::Uniform, v)) => v[seg],
            _ => default,
        };
        let uniform = |c: &Option<(Class, Vec<[f64; 3]>)>| matches!(c, Some((Class::Uniform, _)));
        let shared = !uniform(&cs) && !uniform(&os);
        let mut shared_index = None;
        let (uspans, vspans) = (du.spans(), dv.spans());
        let trim = self.state.trim.clone();
        let keep_inside = self.trim_keeps_inside();
        // orders above 4 keep their degrees (Bezier nets); the others
        // become bicubic patches
        let net = du.degree > 3 || dv.degree > 3;
        let (pu, pv) = if net { (du.degree, dv.degree) } else { (3, 3) };
        // the u Bezier points of every row, per u span
        let rows: Vec<Vec<Vec<[f64; 4]>>> = uspans
            .iter()
            .map(|&(seg, a, b)| {
                (0..nv)
                    .map(|r| {
                        let row = &points[r * nu..(r + 1) * nu];
                        du.bezier_of_degree(row, seg + du.degree, a, b, pu)
                    })
                    .collect()
            })
            .collect();
        for &(vseg, c, d) in &vspans {
            for (k, &(useg, a, b)) in uspans.iter().enumerate() {
                let mut span = vec![[0.0; 4]; (pu + 1) * (pv + 1)];
                for i in 0..=pu {
                    let column: Vec<[f64; 4]> = rows[k].iter().map(|row| row[i]).collect();
                    let col = dv.bezier_of_degree(&column, vseg + dv.degree, c, d, pv);
                    for (j, p) in col.iter().enumerate() {
                        span[j * (pu + 1) + i] = *p;
                    }
                }
                let seg = vseg * su + useg;
                // the trim loops: spans wholly trimmed away are not drawn,
                // those a loop crosses are trimmed on the GPU
                let trimmed = match &trim {
                    None => None,
                    Some(t) => match t.classify([a, b, c, d], keep_inside) {
                        BoxTrim::Removed => continue,
                        BoxTrim::Kept => None,
                        BoxTrim::Crossed => Some((self.trim_set_index(t), keep_inside)),
                    },
                };
                let attributes = match (shared_index, trimmed) {
                    (Some(i), None) => i,
                    _ => {
                        let i = self.attributes_trimmed(
                            per_patch(&cs, seg, color),
                            per_patch(&os, seg, opacity),
                            &m,
                            trimmed,
                        )?;
                        if shared && trimmed.is_none() {
                            shared_index = Some(i);
                        }
                        i
                    }
                };
                // varying data at the segment corners, linear across a
                // clipped segment
                let corner = |values: &[f64], width: usize, comp: usize, uu: f64, vv: f64| {
                    let fu = (uu - du.knots[useg + du.degree])
                        / (du.knots[useg + du.degree + 1] - du.knots[useg + du.degree]);
                    let fv = (vv - dv.knots[vseg + dv.degree])
                        / (dv.knots[vseg + dv.degree + 1] - dv.knots[vseg + dv.degree]);
                    let at = |i: usize, j: usize| {
                        values[((vseg + j) * (su + 1) + useg + i) * width + comp]
                    };
                    (1.0 - fv) * ((1.0 - fu) * at(0, 0) + fu * at(1, 0))
                        + fv * ((1.0 - fu) * at(0, 1) + fu * at(1, 1))
                };
                let corners = [(a, c), (b, c), (a, d), (b, d)];
                let cs_corners = match &cs {
                    Some((Class::Varying, v)) => {
                        let flat: Vec<f64> = v.iter().flatten().copied().collect();
                        Some(corners.map(|(uu, vv)| {
                            std::array::from_fn(|k| corner(&flat, 3, k, uu, vv) as f32)
                        }))
                    }
                    _ => None,
                };
                let st_corners = st.as_ref().map(|(class, values, width, comps)| {
                    corners.map(|(uu, vv)| {
                        comps.map(|k| match (class, k) {
                            (_, None) => 0.0,
                            (Class::Constant, Some(k)) => values[k] as f32,
                            (_, Some(k)) => corner(values, *width, k, uu, vv) as f32,
                        })
                    })
                });
                // varying values bilinear over each segment, as Cs
                let combo = |uu: f64, vv: f64| -> Vec<(usize, f64)> {
                    let fu = (uu - du.knots[useg + du.degree])
                        / (du.knots[useg + du.degree + 1] - du.knots[useg + du.degree]);
                    let fv = (vv - dv.knots[vseg + dv.degree])
                        / (dv.knots[vseg + dv.degree + 1] - dv.knots[vseg + dv.degree]);
                    let e = |i: usize, j: usize| (vseg + j) * (su + 1) + useg + i;
                    vec![
                        (e(0, 0), (1.0 - fu) * (1.0 - fv)),
                        (e(1, 0), fu * (1.0 - fv)),
                        (e(0, 1), (1.0 - fu) * fv),
                        (e(1, 1), fu * fv),
                    ]
                };
                let record = if net {
                    let mut net_points = Vec::with_capacity(span.len());
                    for h in &span {
                        let p = glam::DVec3::new(h[0] / h[3], h[1] / h[3], h[2] / h[3]);
                        let q = m.transform_point3(p).to_array().map(|x| x as f32);
                        if !q.iter().all(|x| x.is_finite()) {
                            return Err(Diagnostic::error(
                                at,
                                "a NuPatch control point is out of range in camera space",
                            ));
                        }
                        net_points.push([q[0], q[1], q[2], h[3] as f32]);
                    }
                    self.out.scene.bezier_nets.push(reyes_pipeline::BezierNet {
                        degree: [pu as u32, pv as u32],
                        points: net_points,
                        attributes,
                        uv: [a as f32, b as f32, c as f32, d as f32],
                        st: st_corners,
                        cs: cs_corners,
                    });
                    PrimitiveRef::Net(self.out.scene.bezier_nets.len() as u32 - 1)
                } else {
                    let homogeneous: [[f64; 4]; 16] = std::array::from_fn(|k| span[k]);
                    // polynomial where every weight is 1, else rational
                    let control = homogeneous.map(|h| [h[0] / h[3], h[1] / h[3], h[2] / h[3]]);
                    let weights = homogeneous
                        .iter()
                        .any(|h| (h[3] - 1.0).abs() > 1e-12)
                        .then(|| homogeneous.map(|h| h[3] as f32));
                    let cp = to_camera(at, &m, &control)?;
                    if let Some(world) = &mut self.out.world {
                        world.push_patch(&self.state.ctm, &control);
                    }
                    self.out.scene.patches.push(BezierPatch {
                        points: cp,
                        attributes,
                        uv: [a as f32, b as f32, c as f32, d as f32],
                        st: st_corners,
                        cs: cs_corners,
                        n: None,
                        weights,
                    });
                    PrimitiveRef::Patch(self.out.scene.patches.len() as u32 - 1)
                };
                // vertex values through the spline's basis, as P: the
                // span's Bezier control values (a net's of its own degrees),
                // divided by the control weights (the GPU weights them and
                // divides by the sum)
                let points = &points;
                let span = &span;
                let vertex = || -> Vec<primvars::Combo> {
                    let bu = du.bezier_basis_of_degree(useg + du.degree, a, b, pu);
                    let bv = dv.bezier_basis_of_degree(vseg + dv.degree, c, d, pv);
                    (0..span.len())
                        .map(|k| {
                            let (i, j) = (k % (pu + 1), k / (pu + 1));
                            let w = span[k][3];
                            let bu = &bu;
                            bv.iter()
                                .flat_map(|(r, wv)| {
                                    bu.iter().map(move |(col, wu)| {
                                        let e = r * nu + col;
                                        (e, wv[j] * wu[i] * points[e][3] / w)
                                    })
                                })
                                .collect()
                        })
                        .collect()
                };
                self.bind_primvars(WHAT, &vars, record, |class| match class {
                    Class::Constant => Some(primvars::constant(0)),
                    Class::Uniform => Some(primvars::constant(seg)),
                    Class::Varying | Class::FaceVarying => {
                        Some(corners.iter().map(|&(uu, vv)| combo(uu, vv)).collect())
                    }
                    Class::Vertex | Class::FaceVertex => Some(vertex()),
                });
            }
        }
        Ok(())
    }

    /// `Attribute "trimcurve" "sense"`: `"inside"` (the default) keeps the
    /// inside of the trim loops, `"outside"` the rest.
    fn trim_keeps_inside(&self) -> bool {
        let sense = self
            .state
            .user
            .iter()
            .find(|(name, _)| name == "trimcurve")
            .and_then(|(_, params)| params.get("sense"))
            .and_then(|p| match &p.values {
                Values::Strings(v) => v.first().cloned(),
                _ => None,
            });
        sense.as_deref() != Some("outside")
    }

    /// The scene's index of trim set `t` (its segments added on first use).
    fn trim_set_index(&mut self, t: &TrimSet) -> u32 {
        if let Some(&i) = t.scene_index.get() {
            return i;
        }
        let i = self.out.scene.trim_sets.len() as u32;
        self.out
            .scene
            .trim_sets
            .push(t.segments.iter().map(|s| s.map(|x| x as f32)).collect());
        let _ = t.scene_index.set(i);
        i
    }

    /// The control points in homogeneous coordinates: `Pw` as given (the
    /// point is xyz / w; weights must be positive), or `P` with w = 1.
    fn nu_points(&mut self, params: &ParamList, count: usize) -> RiResult<Vec<[f64; 4]>> {
        let get = |name: &str| {
            params
                .get(name)
                .filter(|p| p.source != DeclSource::Inferred)
        };
        if let Some(p) = get("Pw") {
            let values = p
                .floats()
                .filter(|_| p.decl.ty == Type::HPoint && p.decl.array == 1)
                .ok_or_else(|| {
                    Diagnostic::error(
                        &p.loc,
                        format!("\"Pw\" must be an hpoint, not `{}`", p.decl),
                    )
                })?;
            if let Some(i) = values
                .chunks_exact(4)
                .position(|c| c[3].is_nan() || c[3] <= 0.0)
            {
                return Err(Diagnostic::error(
                    &p.loc,
                    format!(
                        "{WHAT}: \"Pw\" weights must be positive, control point {i} has {}",
                        values[i * 4 + 3]
                    ),
                ));
            }
            return Ok(values
                .chunks_exact(4)
                .map(|c| [c[0], c[1], c[2], c[3]])
                .collect());
        }
        let p = get("P")
            .ok_or_else(|| Diagnostic::error(self.at, format!("{WHAT} needs \"P\" or \"Pw\"")))?;
        let values = p
            .floats()
            .filter(|_| p.decl.ty == Type::Point && p.decl.array == 1)
            .ok_or_else(|| {
                Diagnostic::error(&p.loc, format!("\"P\" must be a point, not `{}`", p.decl))
            })?;
        let points: Vec<[f64; 4]> = values
            .chunks_exact(3)
            .map(|c| [c[0], c[1], c[2], 1.0])
            .collect();
        debug_assert_eq!(points.len(), count);
        Ok(points)
    }

    /// "st" (`float[2]`) or "s"/"t", constant or varying: (class, values,
    /// floats per element, the component of s and of t).
    #[allow(clippy::type_complexity)]
    fn nu_st(
        &self,
        params: &ParamList,
    ) -> RiResult<Option<(Class, Vec<f64>, usize, [Option<usize>; 2])>> {
        let get = |name: &str| {
            params
                .get(name)
                .filter(|p| p.source != DeclSource::Inferred)
        };
        let read = |name: &str, width: usize| -> RiResult<Option<(Class, Vec<f64>)>> {
            let Some(p) = get(name) else { return Ok(None) };
            let typed = p.decl.ty == Type::Float && p.decl.array == width;
            if typed
                && self.feeds_globals()
                && !matches!(p.decl.class, Class::Constant | Class::Varying)
            {
                // the shading globals take it (`Primitive::globals`)
                return Ok(None);
            }
            let ok = typed && matches!(p.decl.class, Class::Constant | Class::Varying);
            match p.floats().filter(|_| ok) {
                Some(v) => Ok(Some((p.decl.class, v))),
                None => Err(Diagnostic::error(
                    &p.loc,
                    format!(
                        "{name:?} on a {WHAT} must be a constant or varying float{}, not `{}`",
                        if width == 2 { "[2]" } else { "" },
                        p.decl
                    ),
                )),
            }
        };
        if let Some((class, v)) = read("st", 2)? {
            return Ok(Some((class, v, 2, [Some(0), Some(1)])));
        }
        // s and t apart: interleave them (a missing one is 0)
        let (s, t) = (read("s", 1)?, read("t", 1)?);
        let class = match (&s, &t) {
            (None, None) => return Ok(None),
            (Some((a, _)), Some((b, _))) if a != b => {
                return Err(Diagnostic::error(
                    &get("t").expect("given").loc,
                    "\"s\" and \"t\" on a NuPatch must have the same class",
                ))
            }
            (Some((c, _)), _) | (_, Some((c, _))) => *c,
        };
        let n = s.as_ref().or(t.as_ref()).map_or(0, |(_, v)| v.len());
        let value = |c: &Option<(Class, Vec<f64>)>, i: usize| c.as_ref().map_or(0.0, |(_, v)| v[i]);
        let values = (0..n).flat_map(|i| [value(&s, i), value(&t, i)]).collect();
        Ok(Some((class, values, 2, [Some(0), Some(1)])))
    }
}
