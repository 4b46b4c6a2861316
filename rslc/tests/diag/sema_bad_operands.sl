surface s()
{
    color c = Cs . Cs;
    float f = "a" + 1;
    vector v = P ^ Cs;
    float r = (s < t) + 1;
    float q = Cs < Cs ? 1 : 0;
    Ci = c * f * r * q + v;
}
