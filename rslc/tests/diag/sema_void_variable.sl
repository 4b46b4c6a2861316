surface s()
{
    void nothing;
    float y[];
    Ci = 0;
}
