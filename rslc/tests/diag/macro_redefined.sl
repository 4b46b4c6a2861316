#define SCALE 1
#define SCALE 2
surface s() { Ci = SCALE; }
