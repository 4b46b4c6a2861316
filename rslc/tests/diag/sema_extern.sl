surface s()
{
    float scale = 2;
    color k = 1;
    float helper(float x)
    {
        extern float nothere;
        extern float k;
        return x * scale;
    }
    Ci = helper(1) * k;
}
