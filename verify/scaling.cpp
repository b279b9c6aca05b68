#include "walkrun/verify/scaling.h"
