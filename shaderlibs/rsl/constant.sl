/* constant: the surface is lit only by its own color (RISpec 3.2, Appendix A). */
surface
constant()
{
    Oi = Os;
    Ci = Os * Cs;
}
