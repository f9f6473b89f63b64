// `choreo new-plugin NAME --kind KIND`: writes an out-of-tree plugin that builds against the
// installed SDK (find_package(Choreo)) and passes the conformance kit as it is.
#pragma once

#include "commands.h"

namespace choreo::app {

int NewPluginCommand(const Args& args);

}  // namespace choreo::app
