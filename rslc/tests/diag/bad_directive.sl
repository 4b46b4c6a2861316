#frobnicate now
surface s() { Ci = 1; }
