/* ambientlight: a non-directional light (RISpec 3.2, Appendix A).
 * Setting L to 0 marks the light as ambient. */
light
ambientlight(float intensity = 1;
             color lightcolor = 1;)
{
    Cl = intensity * lightcolor;
    L = 0;
}
