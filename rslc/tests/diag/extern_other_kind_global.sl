// A helper shared with light shaders may declare `extern point Ps`: in a
// surface that is harmless until Ps is used, which says where it exists.
surface shared()
{
    void helper(output point q;)
    {
        extern point P, Ps;
        q = P;
    }
    void uses(output point q;)
    {
        extern point Ps;
        q = Ps;
    }
    point a = 0, b = 0;
    helper(a);
    uses(b);
    Ci = color(a) + color(b);
}
