/* brick: a running-bond brick wall in (s, t) with filtered mortar joints
 * and a per-brick colour variation. */
surface
brick(float Ka = 1, Kd = 1;
      color brickcolor = color (0.5, 0.15, 0.14);
      color mortarcolor = color (0.5, 0.5, 0.5);
      float brickwidth = 0.25, brickheight = 0.08, mortarthickness = 0.01;
      float variation = 0.3;)
{
    float bmwidth = brickwidth + mortarthickness;
    float bmheight = brickheight + mortarthickness;
    float mwf = mortarthickness * 0.5 / bmwidth;
    float mhf = mortarthickness * 0.5 / bmheight;
    float scoord = s / bmwidth;
    float tcoord = t / bmheight;
    /* every other row is shifted by half a brick */
    if (mod(tcoord * 0.5, 1) > 0.5)
        scoord += 0.5;
    float sbrick = floor(scoord);
    float tbrick = floor(tcoord);
    scoord -= sbrick;
    tcoord -= tbrick;
    /* 1 inside a brick, 0 in the mortar, box-filtered at the edges */
    float w = filterstep(mwf, scoord) - filterstep(1 - mwf, scoord);
    float h = filterstep(mhf, tcoord) - filterstep(1 - mhf, tcoord);
    color bc = brickcolor * (1 - variation / 2 + variation * float cellnoise(sbrick, tbrick));
    color Ct = mix(mortarcolor, bc, w * h);

    normal Nf = faceforward(normalize(N), I);
    Oi = Os;
    Ci = Os * Ct * (Ka * ambient() + Kd * diffuse(Nf));
}
