/* gridrandom: random() stored in a uniform variable is one number per
 * grid (red, as prman's and Aqsis's debug shaders colour grids); stored
 * in a varying one, one per point (green). */
surface
gridrandom()
{
    uniform float g = random();
    float p = random();
    Ci = color(g, p, 0);
    Oi = 1;
}
