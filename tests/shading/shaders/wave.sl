/* wave: pushes the surface towards the viewer by base + amp * sin(2 PI u),
 * for the displacement silhouette test. */
displacement
wave(float base = 2, amp = 1;)
{
    normal Nf = faceforward(normalize(N), I);
    P += (base + amp * sin(2 * PI * u)) * Nf;
    N = calculatenormal(P);
}
