/* showdpdu: the lengths of dPdu and dPdv (red, green), times scale, so a
 * test can read the surface derivatives back from the image. */
surface
showdpdu(float scale = 1;)
{
    Ci = color(length(dPdu), length(dPdv), 0) * scale;
    Oi = 1;
}
