surface s()
{
    float a, b;
    a + b = 1;
    (a) += 2;
    comp(Cs, 0) = 3;
}
