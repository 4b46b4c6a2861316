/* mapped: a constant texture name, a texture-name parameter and a shadow
 * lookup. */
surface
mapped(string mapname = "grid.tif"; string shadowname = "";)
{
    color c = color texture(mapname) + color texture("fixed.tif");
    float sh = shadow(shadowname, P);
    Oi = Os;
    Ci = Os * c * (1 - sh);
}
