// Shade stage: the built-in surface shaders (RISpec plastic, matte,
// constant, defaultsurface) lit by the primitive's active lights. RSL
// shaders join this dispatch by surface id in the shading issue.

struct Shaded {
    ci: vec3<f32>,
    oi: vec3<f32>,
}

struct Illumination {
    ambient: vec3<f32>,
    diffuse: vec3<f32>,
    specular: vec3<f32>,
}

// ambient(), diffuse(Nf) and specular(Nf, V, roughness) over the material's
// light list in one loop, as RenderMan's illuminance(P, Nf, PI/2) sees it.
fn illuminate(mat: Material, p: vec3<f32>, nf: vec3<f32>, v: vec3<f32>, roughness: f32) -> Illumination {
    var out = Illumination(vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0));
    // Aqsis and BMRT use exponent 8 / roughness for prman-compatible highlights.
    let exponent = 8.0 / max(roughness, 1e-4);
    for (var k = 0u; k < mat.light_count; k++) {
        let light = lights[light_indices[mat.light_start + k]];
        var cl = light.color.rgb;
        var l: vec3<f32>;
        if light.kind == LIGHT_AMBIENT {
            out.ambient += cl;
            continue;
        } else if light.kind == LIGHT_DISTANT {
            l = -light.direction.xyz;
        } else {
            l = light.position.xyz - p;
            cl = cl / max(dot(l, l), 1e-30);
        }
        let ln = normalize(l);
        let cosine = dot(ln, nf);
        if cosine <= 0.0 {
            continue;
        }
        out.diffuse += cl * cosine;
        let h = normalize(ln + v);
        out.specular += cl * pow(max(0.0, dot(nf, h)), exponent);
    }
    return out;
}

fn shade_point(mat: Material, cs: vec3<f32>, p: vec3<f32>, n: vec3<f32>) -> Shaded {
    let os = mat.opacity.rgb;
    let nn = normalize(n);
    let i = p;
    // faceforward(normalize(N), I)
    var nf = nn;
    if dot(nn, i) > 0.0 {
        nf = -nn;
    }
    let v = -normalize(i);
    var ci: vec3<f32>;
    switch mat.surface {
        case SURFACE_PLASTIC: {
            let il = illuminate(mat, p, nf, v, mat.specular.w);
            let k = mat.coefficients;
            ci = os * (cs * (k.x * il.ambient + k.y * il.diffuse) + mat.specular.rgb * k.z * il.specular);
        }
        case SURFACE_MATTE: {
            let il = illuminate(mat, p, nf, v, 1.0);
            let k = mat.coefficients;
            ci = os * cs * (k.x * il.ambient + k.y * il.diffuse);
        }
        case SURFACE_CONSTANT: {
            ci = os * cs;
        }
        default: {
            let d = dot(normalize(i), nn);
            ci = os * cs * (0.2 + 0.8 * d * d);
        }
    }
    return Shaded(ci, os);
}
