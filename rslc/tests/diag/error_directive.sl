#ifndef QUALITY
#error QUALITY must be defined (use -DQUALITY=n)
#endif
surface s() { Ci = 1; }
