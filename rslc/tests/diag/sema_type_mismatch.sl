surface s(string name = 1;)
{
    float f = Cs;
    color c = P;
    point p = "text";
    f = c;
}
