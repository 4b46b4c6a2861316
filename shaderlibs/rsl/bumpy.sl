/* bumpy: displaces the surface along its normal by a bump map
 * (RISpec 3.2, Appendix A). */
displacement
bumpy(float Km = 1;
      string texturename = "";)
{
    float amp = Km * float texture(texturename, s, t);
    P += amp * normalize(N);
    N = calculatenormal(P);
}
