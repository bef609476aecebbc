// How a long-running command asks the C library to keep freed memory for
// reuse instead of returning it to the kernel after every unit.
#pragma once

namespace cli {

// Called once, before a command's worker threads start. Not thread safe.
// A no-op where the C library has no such setting (musl, Emscripten).
void keep_freed_heap_for_reuse();

}  // namespace cli
