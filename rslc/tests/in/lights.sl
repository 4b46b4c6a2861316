// Light loops: illuminance with category, axis and angle; illuminate; solar.
surface lights(float Kd = 1;)
{
    color C = 0;
    normal Nf = faceforward(normalize(N), I);
    illuminance(P)
        C += Cl;
    illuminance(P, Nf, PI / 2) {
        C += Cl * normalize(L) . Nf;
    }
    illuminance("specular", P, Nf, PI / 2)
        C += Cl;
    illuminance("-diffuse", P, Nf, PI / 2, "lightcache", "reuse") {
        float nondiff = 0;
        lightsource("__nondiffuse", nondiff);
        C += (1 - nondiff) * Cl;
    }
    Ci = C * Kd;
}

// Ns: the normal of the surface point being lit (prman's, Aqsis's)
light facing(float intensity = 1;)
{
    solar() {
        Cl = intensity * max(0, Ns . vector(0, 0, -1));
    }
}

light lightloops(point from = point "shader" (0, 0, 0); vector dir = vector "shader" (0, 0, 1);)
{
    illuminate(from)
        Cl = 1;
    illuminate(from, dir, PI / 4) {
        Cl = 1 / (L . L);
    }
    solar()
        Cl = 0.5;
    solar(dir, 0.1)
        Cl = 0.25;
}

// A light loop in a function: `extern` L and Cl are the loop's light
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

surface usesloop()
{
    Ci = lightloop(normalize(N));
}
