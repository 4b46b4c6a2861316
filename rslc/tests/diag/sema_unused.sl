surface s(float Kd = 1;)
{
    float used = Kd;
    float never;
    color alsonever = 0;
    {
        float inner = 1;
    }
    Ci = used;
}
