// Back-end coverage: varying control flow with derivatives inside (masks
// and workgroup-wide loop tests), returns under varying conditions, noise,
// splines, spaces, colour spaces, matrices, optics, lookups and constant
// string folding.
float ramp(float x)
{
    if (x < 0)
        return 0;
    if (x > 1)
        return 1;
    return x;
}

void bend(output point p; float amount)
{
    setxcomp(p, xcomp(p) + amount);
}

surface backend(float Kd = 1;
                float freq = 4;
                string mapname = "grid.tx";
                color tint = color "hsv" (0.5, 1, 1);
                matrix basis = 1;
                float weights[2] = {0.5, 0.5};
                output varying float mark = 0;
                string __category = "";)
{
    uniform string label = concat("wood", "grain");
    uniform string fmt = format("%s-%d", label, 3);
    float hit = match("^wood", label);
    point Pw = transform("world", P);
    point Po = transform("object", "world", P);
    vector Vw = vtransform("shader", I);
    normal Nw = ntransform("world", N);
    point Pm = transform(basis, P);
    float n1 = noise(s * freq);
    float n2 = noise(s, t);
    color n3 = noise(Pw);
    vector n4 = noise(Pw, time);
    float pn = pnoise(Pw, point (4, 4, 4));
    color cn = cellnoise(Po);
    float r = random();
    color sp = spline("bspline", t, color 0, color 1, color (1, 0, 0), color 0, color 1);
    float sf = spline(s, 0, 0.25, 0.5, 1, 1);
    point pp = spline("linear", s, Pw, Po, Pm, Pw);
    color hsv = ctransform("hsv", Cs);
    color back = ctransform("hsl", "rgb", hsv);
    float dsdu = Du(s);
    vector dpdv = Dv(P);
    float dd = Deriv(s * s, s);
    normal cn2 = calculatenormal(P);
    float a = area(P);
    float fw = filterwidth(s);
    float st = filterstep(0.5, s) + filterstep(0.5, s, s + 0.1);
    float kr, kt;
    vector R, T;
    fresnel(normalize(I), normalize(N), 1 / 1.5, kr, kt, R, T);
    matrix m = translate(basis, vector (1, 2, 3)) * rotate(basis, PI / 4, vector (0, 0, 1));
    m = scale(m, point (2, 2, 2)) / m;
    float det = determinant(m) + comp(m, 3, 0);
    setcomp(m, 0, 0, 2);
    color c = 0;
    float i;
    // a varying loop with a derivative inside: the loop test is workgroup-wide
    for (i = 0; i < n1 * 8; i += 1) {
        if (i > 5 && Du(i * s) > 0)
            break;
        c += Dv(color (s, t, i));
    }
    // a varying if with a texture (derivative footprint) in one branch
    if (n2 > 0.5)
        c += color texture(mapname, s, t, "blur", 0.01, "width", 2);
    else
        c += tint;
    point q = P;
    bend(q, ramp(n1 * 2 - 0.5));
    float found = 0;
    attribute("identifier:name", found);
    float depthv = depth(P);
    float ang = atan(ycomp(Pw), xcomp(Pw)) + weights[1];
    mark = hit + r + ang + depthv;
    Ci = Kd * c * (sp + hsv + back) * (sf + dsdu + dd + a + fw + st + kr + kt + det + pn + found)
         + cn + n3 + length(dpdv + cn2 + R + T + n4 + Vw + Nw + pp + (q - P)) * 0.01;
    printf("%s %f\n", fmt, mark);
}

displacement backend_displace(float Km = 0.1;)
{
    float amp = Km * (noise(P * 4) - 0.5);
    uniform float k;
    for (k = 0; k < 2; k += 1)
        amp += 0.5 * amp * noise(P * 8 * (k + 1));
    P += amp * normalize(N);
    N = calculatenormal(P);
}

light backend_light(float intensity = 1;
                    color lightcolor = 1;
                    string __category = "backlight,rim";
                    string shadowname = "light.shad";)
{
    solar(vector (0, 0, 1), 0.1) {
        Cl = intensity * lightcolor;
        if (zcomp(Ps) > 10)
            Cl *= 1 - shadow(shadowname, Ps);
    }
}
