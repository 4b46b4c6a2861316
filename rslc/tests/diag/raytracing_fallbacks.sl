// What needs ray tracing or point clouds compiles to a fallback, warned
// once per shader and function; the rest of the shader runs.
surface aoplastic(float samples = 16;)
{
    normal Nf = faceforward(normalize(N), I);
    float occ = occlusion(P, Nf, samples, "maxdist", 10);
    float occ2 = occlusion(P, Nf, samples);
    color indirect = indirectdiffuse(P, Nf, samples);
    color through = transmission(P, P + Nf);
    color mirrored = trace(P, reflect(I, Nf));
    float baked = bake3d("cloud.ptc", "", P, Nf, "_occ", occ);
    float got = texture3d("cloud.ptc", P, Nf, "_occ", occ2);
    float misses = 0;
    color hitc = 0;
    gather("illuminance", P, Nf, PI / 2, samples, "surface:Ci", hitc) {
        misses -= 1;
    } else {
        misses += 1;
    }
    gather("illuminance", P, Nf, PI / 2, samples) {
        misses -= 1;
    }
    Ci = Cs * (1 - occ) * through + indirect + mirrored + baked + got + misses / samples;
    Oi = Os;
}

// Aqsis's forms: occlusion from a map, bake to a file
surface aqsisbake()
{
    float occ = occlusion("occ.map", P, N, 16);
    bake("out.bake", s, t, occ);
    Ci = 1 - occ;
}
