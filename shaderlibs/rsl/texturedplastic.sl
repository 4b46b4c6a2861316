/* texturedplastic: plastic whose diffuse colour is a texture map with
 * scaled and offset coordinates and optional blur. */
surface
texturedplastic(float Ks = .5, Kd = .5, Ka = 1, roughness = .1;
                color specularcolor = 1;
                string texturename = "";
                float sscale = 1, tscale = 1, soffset = 0, toffset = 0;
                float blur = 0;)
{
    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    color Ct = Cs;
    if (texturename != "") {
        float ss = s * sscale + soffset;
        float tt = t * tscale + toffset;
        Ct *= color texture(texturename, ss, tt, "blur", blur);
    }
    Oi = Os;
    Ci = Os * (Ct * (Ka * ambient() + Kd * diffuse(Nf))
               + specularcolor * Ks * specular(Nf, V, roughness));
}
