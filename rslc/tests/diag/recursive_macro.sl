#define Kd (Kd * 2)
surface s(float Kd = 1;) { Ci = Kd; }
