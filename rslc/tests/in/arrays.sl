// Fixed-size arrays, initializers and uniform/varying declarations.
surface arrays(float weights[3] = {0.25, 0.5, 0.25};
               output varying float coverage = 0;)
{
    uniform float i;
    varying color ramp[4] = { color (1, 0, 0), color (0, 1, 0), color (0, 0, 1), 1 };
    float acc[2];
    acc[0] = weights[0] + weights[1];
    acc[1] = acc[0] * weights[2];
    for (i = 0; i < 4; i += 1)
        Ci += ramp[i] * acc[1];
    coverage = acc[0];
}
