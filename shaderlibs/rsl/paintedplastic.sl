/* paintedplastic: plastic whose diffuse color comes from a texture map
 * (RISpec 3.2, Appendix A). */
surface
paintedplastic(float Ks = .5, Kd = .5, Ka = 1, roughness = .1;
               color specularcolor = 1;
               string texturename = "";)
{
    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    color Ct = Cs;
    if (texturename != "")
        Ct *= color texture(texturename);
    Oi = Os;
    Ci = Os * (Ct * (Ka * ambient() + Kd * diffuse(Nf))
               + specularcolor * Ks * specular(Nf, V, roughness));
}
