/* Float literals that do not survive the conversion to 32-bit floats. */
surface lossy_literal(float big = 1e39; float tiny = 1e-50;)
{
    float fine = 1e-30;
    Ci = Cs * (fine + 3.4e38);
    Oi = Os;
}
