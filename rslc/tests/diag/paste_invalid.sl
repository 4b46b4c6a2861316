#define GLUE(a, b) a ## b
surface s() { float x = GLUE(1, +); }
