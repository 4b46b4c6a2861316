#ifdef FOO
surface s() { Ci = 1; }
