#include "does_not_exist.h"
#include <nor_this.h>
surface s() { Ci = 1; }
