float x = 1;
surface s() { Ci = 1; }
} stray
