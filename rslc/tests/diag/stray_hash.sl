surface s()
{
    Ci = 1 # 2;
}
