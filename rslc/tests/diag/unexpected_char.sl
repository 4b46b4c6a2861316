surface s()
{
    Ci = 1 @ 2;
    Oi = $;
}
