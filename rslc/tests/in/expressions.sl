// Operator precedence, casts, triples and matrices.
surface expressions(float Kd = 0.5; color tint = color "rgb" (1, 0.5, 0.25);)
{
    float a = 1, b = 2, c = 3;
    float r = a + b * c - a / b / c;
    r = a - b - c;
    r = -a * b;
    r = !a && b || c ? 1 : 0;
    r = (a < b) == (b >= c) ? a : b;
    r = a > b ? a : b < c ? b : c;
    vector v = vector (1, 2, 3);
    vector w = v ^ vector (0, 1, 0) * 2;
    float d = v . w * 3;
    d = N . I * 2;
    point p = point "world" (0, 0, 0);
    color h = color "hsv" (0.5, 1, 1);
    matrix m = matrix "world" (1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1);
    matrix ident = 1;
    float f = float -a;
    a += 1; b -= 2; c *= 3; d /= 4;
    a = b = c;
    r = (a + b) * (c - d);
    r = 1.5e2 + .25 + 3. + 1e-3;
    Ci = tint * Kd * (Cs + 0.1) * r * f * comp(m, 0, 0) * comp(ident, 1, 1) + h;
    P += p;
}

// C's number suffixes, as aqsl accepts them (COMPAT.md)
surface suffixes(float a = 0.5f; float b = 2L;)
{
    Ci = a * 1.0f + b * .25F + 1e-1f + 0x10u * 0;
}

// A relation is the float 1 or 0 in arithmetic and where a float is wanted
// (aqsl's and prman's reading; COMPAT.md)
surface relations(float bias = -1; float opacity = 0.5;)
{
    float gate = opacity * (bias != -1);
    float up = s > 0.5;
    Ci = gate + up;
}
