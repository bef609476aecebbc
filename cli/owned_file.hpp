// A C stream that closes when its owner goes out of scope, on every return
// path of a reader; stdin, which the process owns, is never closed.
#pragma once

#include <cstdio>
#include <memory>

namespace cli {

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f && f != stdin) std::fclose(f);
  }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

}  // namespace cli
