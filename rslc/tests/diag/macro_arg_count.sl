#define LERP(a, b, t) ((a) + ((b) - (a)) * (t))
surface s() { Ci = LERP(0, 1); }
