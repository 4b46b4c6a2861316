/* plastic: diffuse plus a white specular highlight (RISpec 3.2, Appendix A). */
surface
plastic(float Ks = .5, Kd = .5, Ka = 1, roughness = .1;
        color specularcolor = 1;)
{
    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    Oi = Os;
    Ci = Os * (Cs * (Ka * ambient() + Kd * diffuse(Nf))
               + specularcolor * Ks * specular(Nf, V, roughness));
}
