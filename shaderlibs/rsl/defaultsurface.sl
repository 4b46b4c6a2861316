/* defaultsurface: used when no surface shader is given; lights the surface
 * as if by a headlight at the eye (RISpec 3.2, Appendix A). */
surface
defaultsurface(float Kd = .8, Ka = .2;)
{
    float d = normalize(I) . normalize(N);
    Ci = Os * Cs * (Ka + Kd * d * d);
    Oi = Os;
}
