// The subcommands of the magcal CLI. Each returns the process exit code:
// 0 success, 1 a failure in the data or a file, 2 a usage error.
#pragma once

int run_calibrate(int argc, char** argv);
int run_apply(int argc, char** argv);
int run_simulate(int argc, char** argv);
int run_batch(int argc, char** argv);
int run_history(int argc, char** argv);
int run_verify(int argc, char** argv);
int run_send(int argc, char** argv);
// Provided by cli/evaluate.cpp (a weak placeholder exists until then).
int run_evaluate(int argc, char** argv);
