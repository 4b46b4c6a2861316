/* dented: dents from a sum of noise octaves of turbulence, cubed so the
 * surface stays mostly smooth (after The RenderMan Companion). */
displacement
dented(float Km = 1;
       float frequency = 1;
       float octaves = 6;)
{
    float size = 4;
    float magnitude = 0;
    float i;
    point PP = transform("shader", P) * frequency;
    for (i = 0; i < octaves; i += 1) {
        magnitude += abs(0.5 - noise(PP * size)) / size;
        size *= 2;
    }
    P -= Km * magnitude * magnitude * magnitude * normalize(N);
    N = calculatenormal(P);
}
