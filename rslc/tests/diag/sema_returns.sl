float f() { return; }
void g() { return 1; }
float h() { return "text"; }

surface s()
{
    Ci = f() + h();
    g();
    return 1;
}
