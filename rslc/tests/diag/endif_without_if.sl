surface s() { Ci = 1; }
#endif
#elif 1
