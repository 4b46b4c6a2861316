/* keylight: a point light with categories. */
light
keylight(float intensity = 2;
         color lightcolor = color (1, .9, .8);
         point from = point "shader" (0, 0, 0);
         string __category = "key, rim";)
{
    illuminate(from) {
        Cl = intensity * lightcolor / (L . L);
    }
}
