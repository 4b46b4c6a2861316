// Back-end limits: defaults must be constants, light shaders have no grid
// neighbours, functions cannot recurse.
float fact(float n)
{
    if (n <= 1)
        return 1;
    return n * fact(n - 1);
}

surface defaults(float a = 1; float b = a * 2;)
{
    Ci = a + b + fact(3);
}

light slope(float intensity = 1;)
{
    Cl = intensity * Du(s);
}
