/* showtex: a texture's colour, unlit (Ci = texture, Oi = 1), so that a
 * test can compare the image with the ideal filtered texture directly.
 * s and t are multiplied by freq; width, blur, filter and fill go to the
 * lookup ("width" 0 turns the filter into a point lookup). */
surface
showtex(string texturename = "";
        float freq = 1, width = 1, blur = 0, fill = 0;
        string filter = "gaussian";)
{
    Ci = color texture(texturename, s * freq, t * freq,
                       "width", width, "blur", blur, "filter", filter,
                       "fill", fill);
    Oi = 1;
}
