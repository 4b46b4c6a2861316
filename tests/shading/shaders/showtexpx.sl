/* showtexpx: showtex with the footprint passed explicitly, as the
 * four-corner form of texture(). The micropolygon's edges to its grid
 * neighbours in u and v (as the implicit footprint of texture(name, s, t)
 * takes them) are scaled to `pixels` pixels each in raster space (0: kept
 * as they are) and, with `centred` 1, centred at the shading point rather
 * than starting there. "pixels" 0 "centred" 1 is the implicit footprint
 * (rslc/ABI.md: centred on the point). */
surface
showtexpx(string texturename = "";
          float freq = 1, pixels = 1, centred = 1;
          string filter = "gaussian";)
{
    float ss = s * freq, tt = t * freq;
    point Pr = transform("raster", P);
    float lu = length(Du(Pr) * du), lv = length(Dv(Pr) * dv);
    float ku = pixels <= 0 ? 1 : lu > 0 ? pixels / lu : 0;
    float kv = pixels <= 0 ? 1 : lv > 0 ? pixels / lv : 0;
    float su = Du(ss) * du * ku, tu = Du(tt) * du * ku;
    float sv = Dv(ss) * dv * kv, tv = Dv(tt) * dv * kv;
    float s0 = ss - centred * 0.5 * (su + sv);
    float t0 = tt - centred * 0.5 * (tu + tv);
    Ci = color texture(texturename, s0, t0, s0 + su, t0 + tu,
                       s0 + su + sv, t0 + tu + tv, s0 + sv, t0 + tv,
                       "filter", filter);
    Oi = 1;
}
