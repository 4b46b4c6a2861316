surface s()
{
    color c = (1, 2);
    matrix m = (1, 2, 3, 4);
}
