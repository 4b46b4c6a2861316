// Message passing needs the parameter's name when the scene is linked, and
// interior/exterior volumes are never run: both lookups always fail, with
// a warning.
surface asks(string which = "Kd";)
{
    float v = 0;
    float a = displacement(which, v);
    float b = incident("density", v);
    Ci = a + b + v;
}
