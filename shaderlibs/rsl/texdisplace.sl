/* texdisplace: displaces along the normal by a texture map, with the
 * map's 0.5 as the rest level, and scaled texture coordinates. */
displacement
texdisplace(float Km = 0.1;
            string texturename = "";
            float sscale = 1, tscale = 1;
            float offset = 0.5;)
{
    if (texturename != "") {
        float amp = Km * (float texture(texturename, s * sscale, t * tscale) - offset);
        P += amp * normalize(N);
        N = calculatenormal(P);
    }
}
