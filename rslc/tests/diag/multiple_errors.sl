float f(float x)
{
    return x * ;
}

surface s()
{
    float a = ;
    float b = 2
    Ci = a b;
    Oi = 1;
}

light l()
{
    Cl = (1, 2, 3, 4);
}
