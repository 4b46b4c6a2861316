// rslc runtime library: ambient(), diffuse(), specular(), phong() and
// specularbrdf() as RISpec defines them through illuminance loops, over the
// lights the pipeline provides (rsl_light_count / rsl_light_eval). These
// loops contain no barrier, so they run per invocation.
//
// Specular highlights use exponent 8 / roughness, as prman-compatible
// renderers (Aqsis, BMRT) and the pipeline's built-in plastic do.

fn rsl_specular_exponent(roughness: f32) -> f32 {
    return 8.0 / max(roughness, 1e-4);
}

// The light's direction as illuminance sees it (from the point to the
// light), and whether the light shines on the point from within `angle` of
// `axis`.
fn rsl_in_cone(dir: vec3<f32>, axis: vec3<f32>, angle: f32) -> bool {
    if angle >= RSL_PI {
        return true;
    }
    let l = length(dir) * length(axis);
    if l <= 0.0 {
        return true;
    }
    return dot(dir, axis) >= cos(angle) * l;
}

fn rsl_ambient(ctx: ptr<function, ShadingContext>) -> vec3<f32> {
    var c = vec3<f32>(0.0);
    let n = rsl_light_count(ctx);
    for (var k = 0u; k < n; k++) {
        // count the loop for the megakernel's back-edge budget
        (*ctx).iterations += 1u;
        let s = rsl_light_eval(ctx, k, (*ctx).P);
        if s.state == RSL_LIGHT_AMBIENT {
            c += s.Cl;
        }
    }
    return c;
}

fn rsl_diffuse(ctx: ptr<function, ShadingContext>, nn: vec3<f32>) -> vec3<f32> {
    var c = vec3<f32>(0.0);
    let n = normalize(nn);
    let count = rsl_light_count(ctx);
    for (var k = 0u; k < count; k++) {
        // count the loop for the megakernel's back-edge budget
        (*ctx).iterations += 1u;
        let s = rsl_light_eval(ctx, k, (*ctx).P);
        let l = -s.L;
        if s.state == RSL_LIGHT_LIT && rsl_in_cone(l, n, RSL_PI / 2.0) {
            c += s.Cl * max(dot(normalize(l), n), 0.0);
        }
    }
    return c;
}

fn rsl_specularbrdf(l: vec3<f32>, n: vec3<f32>, v: vec3<f32>, roughness: f32) -> f32 {
    let h = normalize(normalize(l) + normalize(v));
    return pow(max(0.0, dot(normalize(n), h)), rsl_specular_exponent(roughness));
}

fn rsl_specular(ctx: ptr<function, ShadingContext>, nn: vec3<f32>, v: vec3<f32>, roughness: f32) -> vec3<f32> {
    var c = vec3<f32>(0.0);
    let n = normalize(nn);
    let count = rsl_light_count(ctx);
    for (var k = 0u; k < count; k++) {
        // count the loop for the megakernel's back-edge budget
        (*ctx).iterations += 1u;
        let s = rsl_light_eval(ctx, k, (*ctx).P);
        let l = -s.L;
        if s.state == RSL_LIGHT_LIT && rsl_in_cone(l, n, RSL_PI / 2.0) {
            c += s.Cl * rsl_specularbrdf(l, n, v, roughness);
        }
    }
    return c;
}

fn rsl_phong(ctx: ptr<function, ShadingContext>, nn: vec3<f32>, v: vec3<f32>, size: f32) -> vec3<f32> {
    var c = vec3<f32>(0.0);
    let n = normalize(nn);
    let r = reflect(-normalize(v), n);
    let count = rsl_light_count(ctx);
    for (var k = 0u; k < count; k++) {
        // count the loop for the megakernel's back-edge budget
        (*ctx).iterations += 1u;
        let s = rsl_light_eval(ctx, k, (*ctx).P);
        let l = -s.L;
        if s.state == RSL_LIGHT_LIT && rsl_in_cone(l, n, RSL_PI / 2.0) {
            c += s.Cl * pow(max(0.0, dot(r, normalize(l))), size);
        }
    }
    return c;
}
