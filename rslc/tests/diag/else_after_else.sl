#if 1
#else
#else
#endif
surface s() { Ci = 1; }
