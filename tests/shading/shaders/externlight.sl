/* externlight: a light loop in a function that names the light's L and
 * Cl as extern globals (Advanced RenderMan's LocIllum* functions), and
 * the same loop written in the shader (`inline` 1): they must agree. */
color lightloop(normal n;)
{
    color C = 0;
    extern point P;
    illuminance (P, n, PI / 2) {
        extern vector L;
        extern color Cl;
        C += Cl * (n . normalize(L));
    }
    return C;
}

surface
externlight(float inline = 0;)
{
    normal Nf = faceforward(normalize(N), I);
    color C = 0;
    if (inline == 1) {
        illuminance (P, Nf, PI / 2) {
            C += Cl * (Nf . normalize(L));
        }
    } else {
        C = lightloop(Nf);
    }
    Ci = C;
    Oi = 1;
}
