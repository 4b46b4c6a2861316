surface s()
{
    Ci = Cs * Kd;
    Oi = undefined_fn(1);
}
