/* broken: a type error rslc reports with its location. */
surface
broken(float Kd = 1;)
{
    color c = "not a colour";
    Ci = c * Kd;
}
