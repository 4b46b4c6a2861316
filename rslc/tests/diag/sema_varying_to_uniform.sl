surface s(uniform float Kd = 1;)
{
    uniform float u = 1;
    u = s;
    Kd = t * 2;
    uniform color c = Cs;
    Ci = u * Kd * c;
}
