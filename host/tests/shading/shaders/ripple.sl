/* ripple: a displacement along the normal. */
displacement
ripple(float Km = .1; float freq = 10;)
{
    P += Km * sin(freq * s) * normalize(N);
    N = calculatenormal(P);
}
