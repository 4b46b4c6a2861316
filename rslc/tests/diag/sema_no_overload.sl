surface s()
{
    float a = sin(1, 2);
    float b = normalize("x");
    color c = mix(Cs, P, 0.5);
    Ci = a * b * c;
}
