surface s()
{
    Cs = 1;
    I = vector (0, 0, 1);
    Ci = Cs;
}

light l()
{
    P = point (0, 0, 0);
    Cl = 1;
}
