surface s()
{
    color c = Cs . Cs;
    float f = "a" + 1;
    vector v = P ^ Cs;
    float r = (s < t) + "x";
    float q = Cs < Cs ? 1 : 0;
    Ci = c * f * r * q + v;
}
