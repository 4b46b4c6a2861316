// Imager shaders run over the final pixels (Ci premultiplied, alpha, P the
// raster position); derivatives are across neighbouring pixels.
imager vignette(float strength = 0.5; float width = 64; float height = 64;
                color bg = color(0.1, 0.2, 0.3);)
{
    float dx = xcomp(P) / width - 0.5;
    float dy = ycomp(P) / height - 0.5;
    float fade = 1 - strength * (dx * dx + dy * dy);
    Ci = Ci * fade + (1 - alpha) * bg;
    float edge = abs(Du(fade));
    Ci += edge;
    Oi = 1;
    alpha = 1;
}
