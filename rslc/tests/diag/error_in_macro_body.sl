#define BROKEN(x) ((x) + * 2)
surface s()
{
    float a = BROKEN(3);
}
