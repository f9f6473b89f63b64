// placeholder: being written
#include "choreo/sdk/bvh.h"
