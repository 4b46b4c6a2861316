// rslc runtime library: scalar helpers, matrices, spaces, colour spaces,
// splines and the optics functions of RISpec section 15.

fn rsl_hash_u32(x: u32) -> u32 {
    // PCG output permutation (Jarzynski & Olano 2020)
    let state = x * 747796405u + 2891336453u;
    let word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

fn rsl_bool_f(b: bool) -> f32 {
    return select(0.0, 1.0, b);
}

// mod(a, b) = a - b * floor(a / b): the result has the sign of b.
fn rsl_mod(a: f32, b: f32) -> f32 {
    if b == 0.0 {
        return 0.0;
    }
    return a - b * floor(a / b);
}

fn rsl_log_base(x: f32, base: f32) -> f32 {
    return log(x) / log(base);
}

// smoothstep defined for every edge order (WGSL's is not for e0 >= e1).
fn rsl_smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    if x <= e0 {
        return 0.0;
    }
    if x >= e1 {
        return 1.0;
    }
    let t = (x - e0) / (e1 - e0);
    return t * t * (3.0 - 2.0 * t);
}

fn rsl_ptlined(p0: vec3<f32>, p1: vec3<f32>, q: vec3<f32>) -> f32 {
    let d = p1 - p0;
    let l2 = dot(d, d);
    var t = 0.0;
    if l2 > 0.0 {
        t = clamp(dot(q - p0, d) / l2, 0.0, 1.0);
    }
    return distance(q, p0 + t * d);
}

// rotate(q, angle, p0, p1): q rotated by angle radians around the axis
// through p0 and p1 (right-handed).
fn rsl_rotate_point(q: vec3<f32>, angle: f32, p0: vec3<f32>, p1: vec3<f32>) -> vec3<f32> {
    let a = normalize(p1 - p0);
    let v = q - p0;
    let c = cos(angle);
    let s = sin(angle);
    return p0 + v * c + cross(a, v) * s + a * dot(a, v) * (1.0 - c);
}

struct RslFresnel {
    kr: f32,
    kt: f32,
    r: vec3<f32>,
    t: vec3<f32>,
}

// fresnel(I, N, eta, Kr, Kt [, R, T]): unpolarized dielectric Fresnel terms.
fn rsl_fresnel(i: vec3<f32>, n: vec3<f32>, eta: f32) -> RslFresnel {
    let ni = normalize(i);
    var nn = normalize(n);
    var e = eta;
    var c = -dot(ni, nn);
    if c < 0.0 {
        nn = -nn;
        c = -c;
    }
    let r = reflect(ni, nn);
    let k = 1.0 - e * e * (1.0 - c * c);
    if k < 0.0 {
        return RslFresnel(1.0, 0.0, r, vec3<f32>(0.0));
    }
    let ct = sqrt(k);
    let t = e * ni + (e * c - ct) * nn;
    let rs = (e * c - ct) / (e * c + ct);
    let rp = (c - e * ct) / (c + e * ct);
    let kr = clamp(0.5 * (rs * rs + rp * rp), 0.0, 1.0);
    return RslFresnel(kr, 1.0 - kr, r, t);
}

// ---- matrices -------------------------------------------------------------
// RSL composes row vectors (p' = p M); rslc stores RSL row r as column r, so
// p' = m * vec4(p, 1) and RSL "A * B" is WGSL "B * A".

fn rsl_mat_scalar(f: f32) -> mat4x4<f32> {
    return mat4x4<f32>(f, 0.0, 0.0, 0.0, 0.0, f, 0.0, 0.0, 0.0, 0.0, f, 0.0, 0.0, 0.0, 0.0, f);
}

fn rsl_mat_select(a: mat4x4<f32>, b: mat4x4<f32>, c: bool) -> mat4x4<f32> {
    return mat4x4<f32>(select(a[0], b[0], c), select(a[1], b[1], c), select(a[2], b[2], c), select(a[3], b[3], c));
}

fn rsl_mat_eq(a: mat4x4<f32>, b: mat4x4<f32>) -> bool {
    return all(a[0] == b[0]) && all(a[1] == b[1]) && all(a[2] == b[2]) && all(a[3] == b[3]);
}

fn rsl_mcomp(m: mat4x4<f32>, r: f32, c: f32) -> f32 {
    var t = m;
    return t[u32(clamp(r, 0.0, 3.0))][u32(clamp(c, 0.0, 3.0))];
}

fn rsl_setmcomp(m: mat4x4<f32>, r: f32, c: f32, x: f32) -> mat4x4<f32> {
    var t = m;
    t[u32(clamp(r, 0.0, 3.0))][u32(clamp(c, 0.0, 3.0))] = x;
    return t;
}

fn rsl_comp(v: vec3<f32>, i: f32) -> f32 {
    return v[u32(clamp(i, 0.0, 2.0))];
}

fn rsl_setcomp(v: vec3<f32>, i: f32, x: f32) -> vec3<f32> {
    var t = v;
    t[u32(clamp(i, 0.0, 2.0))] = x;
    return t;
}

fn rsl_inverse(m: mat4x4<f32>) -> mat4x4<f32> {
    let a00 = m[0][0]; let a01 = m[0][1]; let a02 = m[0][2]; let a03 = m[0][3];
    let a10 = m[1][0]; let a11 = m[1][1]; let a12 = m[1][2]; let a13 = m[1][3];
    let a20 = m[2][0]; let a21 = m[2][1]; let a22 = m[2][2]; let a23 = m[2][3];
    let a30 = m[3][0]; let a31 = m[3][1]; let a32 = m[3][2]; let a33 = m[3][3];
    let b00 = a00 * a11 - a01 * a10;
    let b01 = a00 * a12 - a02 * a10;
    let b02 = a00 * a13 - a03 * a10;
    let b03 = a01 * a12 - a02 * a11;
    let b04 = a01 * a13 - a03 * a11;
    let b05 = a02 * a13 - a03 * a12;
    let b06 = a20 * a31 - a21 * a30;
    let b07 = a20 * a32 - a22 * a30;
    let b08 = a20 * a33 - a23 * a30;
    let b09 = a21 * a32 - a22 * a31;
    let b10 = a21 * a33 - a23 * a31;
    let b11 = a22 * a33 - a23 * a32;
    let det = b00 * b11 - b01 * b10 + b02 * b09 + b03 * b08 - b04 * b07 + b05 * b06;
    let inv = select(0.0, 1.0 / det, det != 0.0);
    return mat4x4<f32>(
        (a11 * b11 - a12 * b10 + a13 * b09) * inv,
        (a02 * b10 - a01 * b11 - a03 * b09) * inv,
        (a31 * b05 - a32 * b04 + a33 * b03) * inv,
        (a22 * b04 - a21 * b05 - a23 * b03) * inv,
        (a12 * b08 - a10 * b11 - a13 * b07) * inv,
        (a00 * b11 - a02 * b08 + a03 * b07) * inv,
        (a32 * b02 - a30 * b05 - a33 * b01) * inv,
        (a20 * b05 - a22 * b02 + a23 * b01) * inv,
        (a10 * b10 - a11 * b08 + a13 * b06) * inv,
        (a01 * b08 - a00 * b10 - a03 * b06) * inv,
        (a30 * b04 - a31 * b02 + a33 * b00) * inv,
        (a21 * b02 - a20 * b04 - a23 * b00) * inv,
        (a11 * b07 - a10 * b09 - a12 * b06) * inv,
        (a00 * b09 - a01 * b07 + a02 * b06) * inv,
        (a31 * b01 - a30 * b03 - a32 * b00) * inv,
        (a20 * b03 - a21 * b01 + a22 * b00) * inv,
    );
}

fn rsl_translate_m(t: vec3<f32>) -> mat4x4<f32> {
    var m = rsl_mat_scalar(1.0);
    m[3] = vec4<f32>(t, 1.0);
    return m;
}

fn rsl_scale_m(s: vec3<f32>) -> mat4x4<f32> {
    return mat4x4<f32>(s.x, 0.0, 0.0, 0.0, 0.0, s.y, 0.0, 0.0, 0.0, 0.0, s.z, 0.0, 0.0, 0.0, 0.0, 1.0);
}

fn rsl_rotate_m(angle: f32, axis: vec3<f32>) -> mat4x4<f32> {
    let a = normalize(axis);
    let c = cos(angle);
    let s = sin(angle);
    let t = 1.0 - c;
    // columns are the images of the basis vectors (RSL rows)
    return mat4x4<f32>(
        t * a.x * a.x + c, t * a.x * a.y + s * a.z, t * a.x * a.z - s * a.y, 0.0,
        t * a.x * a.y - s * a.z, t * a.y * a.y + c, t * a.y * a.z + s * a.x, 0.0,
        t * a.x * a.z + s * a.y, t * a.y * a.z - s * a.x, t * a.z * a.z + c, 0.0,
        0.0, 0.0, 0.0, 1.0,
    );
}

// translate(m, t), rotate(m, angle, axis), scale(m, s): the transformation
// applied before m (RSL: T * m).
fn rsl_translate(m: mat4x4<f32>, t: vec3<f32>) -> mat4x4<f32> {
    return m * rsl_translate_m(t);
}

fn rsl_rotate(m: mat4x4<f32>, angle: f32, axis: vec3<f32>) -> mat4x4<f32> {
    return m * rsl_rotate_m(angle, axis);
}

fn rsl_scale(m: mat4x4<f32>, s: vec3<f32>) -> mat4x4<f32> {
    return m * rsl_scale_m(s);
}

fn rsl_xform_point(m: mat4x4<f32>, p: vec3<f32>) -> vec3<f32> {
    let h = m * vec4<f32>(p, 1.0);
    return select(h.xyz, h.xyz / h.w, h.w != 0.0 && h.w != 1.0);
}

fn rsl_xform_vector(m: mat4x4<f32>, v: vec3<f32>) -> vec3<f32> {
    return (m * vec4<f32>(v, 0.0)).xyz;
}

// Normals transform by the inverse transpose.
fn rsl_xform_normal(m: mat4x4<f32>, n: vec3<f32>) -> vec3<f32> {
    let inv = rsl_inverse(m);
    let t = mat3x3<f32>(inv[0].xyz, inv[1].xyz, inv[2].xyz);
    return transpose(t) * n;
}

// The matrix from space `from` to space `to` (0 = current).
fn rsl_space_to_space(ctx: ptr<function, ShadingContext>, src: u32, dst: u32) -> mat4x4<f32> {
    var m = rsl_mat_scalar(1.0);
    if src != 0u {
        m = rsl_space_matrix(ctx, src);
    }
    if dst != 0u {
        m = rsl_inverse(rsl_space_matrix(ctx, dst)) * m;
    }
    return m;
}

// ---- colour spaces --------------------------------------------------------
// Codes: 0 rgb, 1 hsv, 2 hsl, 3 XYZ (CIE, linear Rec. 709 primaries, D65),
// 4 xyY, 5 YIQ (NTSC).

fn rsl_hsv_to_rgb(c: vec3<f32>) -> vec3<f32> {
    let k = abs(fract(vec3<f32>(c.x) + vec3<f32>(1.0, 2.0 / 3.0, 1.0 / 3.0)) * 6.0 - 3.0);
    return c.z * mix(vec3<f32>(1.0), clamp(k - 1.0, vec3<f32>(0.0), vec3<f32>(1.0)), c.y);
}

fn rsl_rgb_to_hsv(c: vec3<f32>) -> vec3<f32> {
    let mx = max(c.x, max(c.y, c.z));
    let mn = min(c.x, min(c.y, c.z));
    let d = mx - mn;
    var h = 0.0;
    if d > 0.0 {
        if mx == c.x {
            h = (c.y - c.z) / d;
        } else if mx == c.y {
            h = 2.0 + (c.z - c.x) / d;
        } else {
            h = 4.0 + (c.x - c.y) / d;
        }
        h = fract(h / 6.0 + 1.0);
    }
    return vec3<f32>(h, select(0.0, d / mx, mx > 0.0), mx);
}

fn rsl_hsl_to_rgb(c: vec3<f32>) -> vec3<f32> {
    let l = c.z;
    let s = c.y;
    let v = select(l + s - l * s, l * (1.0 + s), l <= 0.5);
    if v <= 0.0 {
        return vec3<f32>(0.0);
    }
    let sv = (v - (2.0 * l - v)) / v;
    return rsl_hsv_to_rgb(vec3<f32>(c.x, sv, v));
}

fn rsl_rgb_to_hsl(c: vec3<f32>) -> vec3<f32> {
    let mx = max(c.x, max(c.y, c.z));
    let mn = min(c.x, min(c.y, c.z));
    let l = 0.5 * (mx + mn);
    let d = mx - mn;
    var s = 0.0;
    if d > 0.0 {
        s = select(d / (2.0 - mx - mn), d / (mx + mn), l <= 0.5);
    }
    return vec3<f32>(rsl_rgb_to_hsv(c).x, s, l);
}

fn rsl_rgb_to_xyz(c: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(
        dot(vec3<f32>(0.4124564, 0.3575761, 0.1804375), c),
        dot(vec3<f32>(0.2126729, 0.7151522, 0.0721750), c),
        dot(vec3<f32>(0.0193339, 0.1191920, 0.9503041), c),
    );
}

fn rsl_xyz_to_rgb(c: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(
        dot(vec3<f32>(3.2404542, -1.5371385, -0.4985314), c),
        dot(vec3<f32>(-0.9692660, 1.8760108, 0.0415560), c),
        dot(vec3<f32>(0.0556434, -0.2040259, 1.0572252), c),
    );
}

fn rsl_rgb_to_xyy(c: vec3<f32>) -> vec3<f32> {
    let xyz = rsl_rgb_to_xyz(c);
    let sum = xyz.x + xyz.y + xyz.z;
    if sum <= 0.0 {
        return vec3<f32>(0.0, 0.0, xyz.y);
    }
    return vec3<f32>(xyz.x / sum, xyz.y / sum, xyz.y);
}

fn rsl_xyy_to_rgb(c: vec3<f32>) -> vec3<f32> {
    if c.y <= 0.0 {
        return vec3<f32>(0.0);
    }
    let y = c.z;
    return rsl_xyz_to_rgb(vec3<f32>(c.x * y / c.y, y, (1.0 - c.x - c.y) * y / c.y));
}

fn rsl_rgb_to_yiq(c: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(
        dot(vec3<f32>(0.299, 0.587, 0.114), c),
        dot(vec3<f32>(0.596, -0.274, -0.322), c),
        dot(vec3<f32>(0.211, -0.523, 0.312), c),
    );
}

fn rsl_yiq_to_rgb(c: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(
        dot(vec3<f32>(1.0, 0.956, 0.621), c),
        dot(vec3<f32>(1.0, -0.272, -0.647), c),
        dot(vec3<f32>(1.0, -1.106, 1.703), c),
    );
}

fn rsl_color_to_rgb(space: u32, c: vec3<f32>) -> vec3<f32> {
    switch space {
        case 1u: { return rsl_hsv_to_rgb(c); }
        case 2u: { return rsl_hsl_to_rgb(c); }
        case 3u: { return rsl_xyz_to_rgb(c); }
        case 4u: { return rsl_xyy_to_rgb(c); }
        case 5u: { return rsl_yiq_to_rgb(c); }
        default: { return c; }
    }
}

fn rsl_rgb_to_color(space: u32, c: vec3<f32>) -> vec3<f32> {
    switch space {
        case 1u: { return rsl_rgb_to_hsv(c); }
        case 2u: { return rsl_rgb_to_hsl(c); }
        case 3u: { return rsl_rgb_to_xyz(c); }
        case 4u: { return rsl_rgb_to_xyy(c); }
        case 5u: { return rsl_rgb_to_yiq(c); }
        default: { return c; }
    }
}

// ctransform(from, to, c)
fn rsl_ctransform(src: u32, dst: u32, c: vec3<f32>) -> vec3<f32> {
    return rsl_rgb_to_color(dst, rsl_color_to_rgb(src, c));
}

// ---- splines --------------------------------------------------------------
// Bases: 0 catmull-rom, 1 bezier, 2 b-spline, 3 linear. A spline of n knots
// has n - 3 segments (bezier: (n - 1) / 3, stepping 3 knots); the first and
// last knots of catmull-rom, b-spline and linear only shape the ends.

struct RslSplineAt {
    first: u32,
    t: f32,
}

fn rsl_spline_at(basis: u32, x: f32, n: u32) -> RslSplineAt {
    var segments = max(n, 4u) - 3u;
    var stride = 1u;
    if basis == 1u {
        segments = max((max(n, 4u) - 1u) / 3u, 1u);
        stride = 3u;
    }
    let xs = clamp(x, 0.0, 1.0) * f32(segments);
    let seg = min(u32(floor(xs)), segments - 1u);
    return RslSplineAt(seg * stride, xs - f32(seg));
}

// The weights of the four knots of a segment at t.
fn rsl_spline_weights(basis: u32, t: f32) -> vec4<f32> {
    let t2 = t * t;
    let p = vec4<f32>(t2 * t, t2, t, 1.0);
    switch basis {
        case 1u: {
            return vec4<f32>(
                dot(p, vec4<f32>(-1.0, 3.0, -3.0, 1.0)),
                dot(p, vec4<f32>(3.0, -6.0, 3.0, 0.0)),
                dot(p, vec4<f32>(-3.0, 3.0, 0.0, 0.0)),
                dot(p, vec4<f32>(1.0, 0.0, 0.0, 0.0)),
            );
        }
        case 2u: {
            return vec4<f32>(
                dot(p, vec4<f32>(-1.0, 3.0, -3.0, 1.0)),
                dot(p, vec4<f32>(3.0, -6.0, 0.0, 4.0)),
                dot(p, vec4<f32>(-3.0, 3.0, 3.0, 1.0)),
                dot(p, vec4<f32>(1.0, 0.0, 0.0, 0.0)),
            ) / 6.0;
        }
        case 3u: {
            return vec4<f32>(0.0, 1.0 - t, t, 0.0);
        }
        default: {
            return vec4<f32>(
                dot(p, vec4<f32>(-1.0, 2.0, -1.0, 0.0)),
                dot(p, vec4<f32>(3.0, -5.0, 0.0, 2.0)),
                dot(p, vec4<f32>(-3.0, 4.0, 1.0, 0.0)),
                dot(p, vec4<f32>(1.0, -1.0, 0.0, 0.0)),
            ) * 0.5;
        }
    }
}
