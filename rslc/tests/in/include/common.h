/* Shared helpers pulled in with #include <common.h>. */
#ifndef COMMON_H
#define COMMON_H 1

#define MIX(a, b, t) ((a) * (1 - (t)) + (b) * (t))
#define SQR(x) ((x) * (x))

float luminance(color c) { return comp(c, 0) * 0.3 + comp(c, 1) * 0.59 + comp(c, 2) * 0.11; }

#endif
