/* msglight: a distant light whose parameters the surface reads with
 * lightsource(): `__nonspecular`, as given, and the output `seen`, the
 * value of the surface's `Kd` that this light read with surface(). */
light
msglight(float intensity = 1; float __nonspecular = 0; output varying float seen = -1;)
{
    solar(vector(0, 0, 1), 0) {
        Cl = intensity;
        float kd = -1;
        if (surface("Kd", kd) == 1)
            seen = kd;
    }
}
