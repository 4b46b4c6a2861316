surface s()
{
    float a = 5 % 2;
    float b = 1 << 3;
}
