#define
#define 3 4
#undef
surface s() { Ci = 1; }
