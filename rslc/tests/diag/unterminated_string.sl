surface s(string name = "open;)
{
    Ci = 1;
}
