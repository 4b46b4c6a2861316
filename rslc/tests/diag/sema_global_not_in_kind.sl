light l()
{
    Cl = Ci;
    Ol = Os;
}

displacement d()
{
    P += N * s;
    Ci = 0;
}
