void set(float x; output float y)
{
    x = 1;
    y = 2;
}

surface s()
{
    float a = 0;
    set(a, 1);
    set(a, Cs);
    Ci = a;
}
