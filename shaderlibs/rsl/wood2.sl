/* wood2: procedural wood with noise-perturbed growth rings and fine grain,
 * lit like plastic. txtscale scales the pattern (the uteapot scene uses
 * txtscale 0.1); rings run around the shader-space z axis. */
surface
wood2(float Ka = 1, Kd = 0.75, Ks = 0.3, roughness = 0.15;
      float txtscale = 1;
      float ringscale = 10;
      float grainscale = 40;
      float wobble = 0.4;
      color lightwood = color (0.69, 0.44, 0.25);
      color darkwood = color (0.35, 0.22, 0.08);
      color specularcolor = 1;)
{
    point PP = transform("shader", P) * txtscale;
    /* wobble the rings: a low-frequency vector noise offset */
    PP += wobble * (vector noise(PP) - 0.5);
    float r = ringscale * sqrt(xcomp(PP) * xcomp(PP) + ycomp(PP) * ycomp(PP));
    r += 0.5 * noise(r);
    float ring = mod(r, 1);
    /* early wood fades into late wood, then a sharp boundary */
    ring = smoothstep(0, 0.8, ring) - smoothstep(0.83, 1, ring);
    /* grain: stretched along the rings' axis */
    float grain = noise(point (xcomp(PP), ycomp(PP), zcomp(PP) * 0.05) * grainscale);
    color Ct = mix(lightwood, darkwood, ring) * (0.85 + 0.3 * grain);

    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    Oi = Os;
    Ci = Os * (Ct * (Ka * ambient() + Kd * diffuse(Nf))
               + specularcolor * Ks * specular(Nf, V, roughness));
}
