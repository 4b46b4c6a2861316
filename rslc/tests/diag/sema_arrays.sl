surface s()
{
    float a[3] = {1, 2};
    float b = 1;
    float c = b[0];
    float d[2] = 5;
    float e = a;
    Ci = a[0] + c + d[1] + e;
}
