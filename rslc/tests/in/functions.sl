// User functions: return types, output and array parameters, nesting.
float sq(float x) { return x * x; }

void splitcolor(color c; output float r, g, b;)
{
    r = comp(c, 0);
    g = comp(c, 1);
    b = comp(c, 2);
}

uniform float sum3(uniform float v[3]; float scale)
{
    return (v[0] + v[1] + v[2]) * scale;
}

varying color mixcolors(color a, color b; float t) { return mix(a, b, t); }

noreturn(float x) { }

float accum(float vals[]; output float total)
{
    total = 0;
    return total;
}

surface functions(float Kd = 1;)
{
    float scale = 2;
    float twice(float x) {
        extern float scale;
        return x * scale;
    }
    float r, g, b;
    splitcolor(Cs, r, g, b);
    Ci = color (sq(r), twice(g), b) * Kd;
    return;
}
