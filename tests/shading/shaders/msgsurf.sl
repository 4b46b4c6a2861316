/* msgsurf: message passing as colour (messages test).
 * red: displacement("bumpval") is the displacement's s, and the same
 *      name asked for as a colour fails (wrong type), and a name the
 *      displacement lacks fails;
 * green: of the lights, exactly one has `__nonspecular` (0.25 as given)
 *      and its output `seen` is this shader's Kd;
 * blue: atmosphere("density") is the atmosphere's (given) density,
 *       `atmodensity`, not this shader's own `density`.
 * The output `result` is 0.5 for the atmosphere to read with surface(). */
surface
msgsurf(float Kd = 0.75; float density = 0; float atmodensity = 0;
        output varying float result = 0;)
{
    float b = -1;
    float okb = displacement("bumpval", b);
    color wrong = 0;
    float okw = displacement("bumpval", wrong);
    float none = 0;
    float okn = displacement("nosuch", none);
    float red = (okb == 1 && abs(b - s) < 1e-5 && okw == 0 && okn == 0) ? 1 : 0;
    float found = 0;
    float ns = -1;
    float seen = -1;
    illuminance(P) {
        float v = -1;
        if (lightsource("__nonspecular", v) == 1) {
            found += 1;
            ns = v;
            lightsource("seen", seen);
        }
    }
    float green = (found == 1 && ns == 0.25 && seen == Kd) ? 1 : 0;
    float d = -1;
    float okd = atmosphere("density", d);
    float blue = (okd == 1 && d == atmodensity && d != density) ? 1 : 0;
    Ci = color(red, green, blue);
    Oi = 1;
    result = 0.5;
}
