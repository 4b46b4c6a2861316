surface s(float Kd = 1; color = 2; output)
{
    Ci = Kd;
}
