/* An other probe, found only when "alt" comes first on the searchpath. */
surface
probe(float Kd = .25;)
{
    Oi = Os;
    Ci = Os * Cs * Kd;
}
