#if 1 / 0
#endif
#if 1 % (2 - 2)
#endif
surface s() { Ci = 1; }
