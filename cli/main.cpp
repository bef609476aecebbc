// magcal: command-line front end. Each command lives in its own file.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <new>

#include "commands.hpp"
#include "magcal.h"

namespace {

const char* kUsage =
    "usage: magcal COMMAND [options]   (magcal COMMAND --help for details)\n"
    "commands:\n"
    "  calibrate INPUT     calibrate from a capture (azimuth_deg,x,y CSV or similar)\n"
    "  apply INPUT         apply a calibration JSON; prints x,y,roll_deg\n"
    "  simulate            write a simulated capture with known truth\n"
    "  evaluate            compare methods on simulated or held-out data\n"
    "  version             print the library version\n";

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

int dispatch(int argc, char** argv) {
  if (argc < 2) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  const char* c = argv[1];
  if (!std::strcmp(c, "calibrate")) return run_calibrate(argc, argv);
  if (!std::strcmp(c, "apply")) return run_apply(argc, argv);
  if (!std::strcmp(c, "simulate")) return run_simulate(argc, argv);
  if (!std::strcmp(c, "evaluate")) return run_evaluate(argc, argv);
  if (!std::strcmp(c, "version") || !std::strcmp(c, "--version")) {
    std::printf("magcal %s\n", magcal_version());
    return 0;
  }
  if (!std::strcmp(c, "help") && argc >= 3 && std::strcmp(argv[2], "help") != 0) {
    // magcal help CMD: the command's own usage.
    char help[] = "--help";
    char* args[] = {argv[0], argv[2], help};
    return dispatch(3, args);
  }
  if (!std::strcmp(c, "--help") || !std::strcmp(c, "-h") || !std::strcmp(c, "help")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  std::fprintf(stderr, "magcal: unknown command '%s'\n%s", c, kUsage);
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
