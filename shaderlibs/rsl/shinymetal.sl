/* shinymetal: metal that also reflects an environment map
 * (RISpec 3.2, Appendix A). */
surface
shinymetal(float Ka = 1, Ks = 1, Kr = 1, roughness = .1;
           string texturename = "";)
{
    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    vector D = reflect(I, Nf);
    D = vtransform("world", D);
    Oi = Os;
    if (texturename != "")
        Ci = Os * Cs * (Ka * ambient() + Ks * specular(Nf, V, roughness)
                        + Kr * color environment(texturename, D));
    else
        Ci = Os * Cs * (Ka * ambient() + Ks * specular(Nf, V, roughness));
}
