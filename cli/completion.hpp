// The bash completion script of this CLI (magcal completion bash), written
// from the parsed definition (cli/definition.hpp): the commands, options,
// choices and file arguments it completes are the ones the CLI checks its
// command line against, the core's choice names among them, so completion
// cannot offer what the CLI does not take.
#pragma once

#include <string>

namespace cli {

std::string bash_completion();

}  // namespace cli
