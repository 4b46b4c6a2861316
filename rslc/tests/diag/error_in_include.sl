#include "include/broken.h"
surface s() { Ci = helper(1); }
