// magcal: command-line front end. Each command lives in its own file.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <new>
#include <string>

#include "args.hpp"
#include "commands.hpp"
#include "completion.hpp"
#include "definition.hpp"
#include "magcal.h"

namespace {

// A command's output that did not reach its destination (a full disk, a
// closed pipe) is a failure with the system's reason, whatever the command
// thought of its own work.
int finished(const char* cmd, int rc) {
  errno = 0;
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
    std::fprintf(stderr, "magcal %s: cannot write to stdout: %s\n", cmd, errno ? std::strerror(errno) : "write error");
    return rc == 0 ? 1 : rc;
  }
  return rc;
}

int run_version(int argc, char** argv) {
  cli::Args a;
  if (const int rc = cli::begin_command("version", argc, argv, &a); rc >= 0) return rc;
  std::printf("magcal %s\n", magcal_version());
  return 0;
}

int run_completion(int argc, char** argv) {
  cli::Args a;
  if (const int rc = cli::begin_command("completion", argc, argv, &a); rc >= 0) return rc;
  if (a.positional[0] != "bash") return cli::fail("completion", "'" + a.positional[0] + "': only bash is supported", 2);
  std::fputs(cli::bash_completion().c_str(), stdout);
  return 0;
}

// The implementations of the definition's commands (cli/commands.json).
struct Runner {
  const char* name;
  int (*run)(int, char**);
};
constexpr Runner kRunners[] = {{"calibrate", run_calibrate}, {"batch", run_batch},           {"history", run_history},
                               {"apply", run_apply},         {"simulate", run_simulate},     {"verify", run_verify},
                               {"send", run_send},           {"evaluate", run_evaluate},     {"completion", run_completion},
                               {"version", run_version}};

int dispatch(int argc, char** argv) {
  // The usage is built from the definition when it is printed, not before:
  // magcal --version needs none of it.
  if (argc < 2) {
    std::fputs(cli::program_usage().c_str(), stderr);
    return 2;
  }
  const std::string c = argv[1];
  if (c == "--version") {
    std::printf("magcal %s\n", magcal_version());
    return 0;
  }
  if (c == "help" && argc >= 3 && std::strcmp(argv[2], "help") != 0) {
    // magcal help CMD: the command's own usage.
    char help[] = "--help";
    char* args[] = {argv[0], argv[2], help};
    return dispatch(3, args);
  }
  if (c == "--help" || c == "-h" || c == "help") {
    std::fputs(cli::program_usage().c_str(), stdout);
    return 0;
  }
  if (cli::find_command(c))
    for (const Runner& r : kRunners)
      if (c == r.name) return r.run(argc, argv);
#ifdef MAGCAL_CLI_VIEW
  // Left out of this build (wasm/cli_native_only.cpp): say why, not that they do not exist.
  if (c == "batch") return run_batch(argc, argv);
  if (c == "history") return run_history(argc, argv);
#endif
  std::fprintf(stderr, "magcal: unknown command '%s'\n%s", c.c_str(), cli::program_usage().c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  const char* cmd = argc > 1 ? argv[1] : "";
  try {
    return finished(cmd, dispatch(argc, argv));
  } catch (const std::bad_alloc&) {
    // Under a memory limit (ulimit -v, a container) an allocation can fail anywhere.
    std::fprintf(stderr, "magcal %s: out of memory (OUT_OF_MEMORY)\n", cmd);
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "magcal %s: internal error: %s (INTERNAL)\n", cmd, e.what());
    return 1;
  }
}
