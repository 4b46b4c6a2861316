surface missing_semi()
{
    float a = 1
    float b = 2;
    Ci = a * b
}
