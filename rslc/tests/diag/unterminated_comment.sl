surface s()
{
    Ci = 1; /* this comment
    never ends
}
