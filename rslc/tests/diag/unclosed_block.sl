surface s()
{
    if (1) {
        Ci = 1;
