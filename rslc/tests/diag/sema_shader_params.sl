surface s(float Kd; color c = "red";)
{
    Ci = Kd * c;
}
