/* showspace: colours each point by its position in a named space, so a
 * test can read coordinates back from the image:
 * Ci = (transform(space, P) - (ox, oy, oz)) * scale. "uv" and "st" show the
 * parametric and texture coordinates instead. */
surface
showspace(string space = "world";
          float scale = 1, ox = 0, oy = 0, oz = 0;)
{
    point Q;
    if (space == "uv") {
        Q = point(u, v, 0);
    } else if (space == "st") {
        Q = point(s, t, 0);
    } else {
        Q = transform(space, P);
    }
    Ci = (color(xcomp(Q), ycomp(Q), zcomp(Q)) - color(ox, oy, oz)) * scale;
    Oi = 1;
}
