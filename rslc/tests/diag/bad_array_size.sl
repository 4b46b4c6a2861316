surface s()
{
    float a[1.5];
    float b[0];
}
