/* msgatmo: an atmosphere that keeps the surface's colour where it reads
 * the surface's output `result` (0.5) with surface(), and blacks it out
 * elsewhere (messages test). */
volume
msgatmo(float density = 0;)
{
    float r = -1;
    if (surface("result", r) == 0 || r != 0.5)
        Ci = 0;
}
