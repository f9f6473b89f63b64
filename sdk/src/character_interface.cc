// placeholder: being written
#include "choreo/sdk/character_interface.h"
