// The preprocessor: includes (twice: the guard must hold), conditionals,
// object- and function-like macros, stringizing and pasting.
#include <common.h>
#include "include/common.h"

#define KD_DEFAULT 0.8
#define PARAM(name, value) float name = value;
#define NAME(x) #x
#define GLUE(a, b) a ## b
#define LEVEL 2

#if LEVEL > 1 && defined(COMMON_H)
#define EXTRA 1
#elif LEVEL == 1
#define EXTRA 2
#else
#error not reached
#endif

#ifdef UNDEFINED_THING
this is not parsed at all @ $
#endif

surface preprocess(PARAM(Kd, KD_DEFAULT) PARAM(Ks, 0.2))
{
    float GLUE(my, var) = SQR(Kd) + EXTRA;
    string label = NAME(Kd + Ks);
    Ci = MIX(Cs, color (1, 1, 1), myvar) * luminance(Cs);
#undef SQR
    float SQR = 1;
    Oi = Os * SQR;
    printf("%s\n", label);
}
