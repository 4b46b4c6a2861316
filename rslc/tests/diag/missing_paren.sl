surface s()
{
    if (Ci > 0 {
        Ci = 0;
    }
    Oi = 1;
}
