/* ghost: a light here, named where a surface is asked for. */
light
ghost(float intensity = 1;)
{
    solar() {
        Cl = intensity;
    }
}
