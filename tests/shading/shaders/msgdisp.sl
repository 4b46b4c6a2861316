/* msgdisp: a displacement that moves nothing and computes an output for
 * the surface to read with displacement() (messages test). */
displacement
msgdisp(output varying float bumpval = 0;)
{
    bumpval = s;
}
