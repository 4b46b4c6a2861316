#define VERSION 3.5
#if VERSION > 3
#endif
surface s() { Ci = 1; }
