surface s()
{
    illuminate(P) { Ci = 1; }
    solar() { Ci = 1; }
    illuminance(P) { Ci += Cl; }
}

light l()
{
    illuminance(P) { Cl = 1; }
    illuminate() { Cl = 1; }
    illuminate(P, vector (0, 0, 1), 0.5, "extra") { Cl = 1; }
}
