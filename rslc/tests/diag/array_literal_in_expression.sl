surface s()
{
    float a[2] = {1, 2};
    Ci = a[0] + {1, 2};
}
