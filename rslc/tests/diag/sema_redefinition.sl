float f(float x) { return x; }
float f(float y) { return y; }

surface s()
{
    float a = 1;
    float a = 2;
    Ci = a;
}

surface s() { Ci = 0; }
