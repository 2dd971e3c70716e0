// Entry point of the micro-benchmarks (Google Benchmark); each *_benchmark.cpp in this
// folder registers its own benchmarks. Adds the program's provenance (version, git
// commit, build type, compiler, sanitizers, CPU model), the command line and whether heap
// allocations are counted (allocation_counter.hpp) to the context Google Benchmark writes
// with its results (the "context" object of --benchmark_format=json).
#include <benchmark/benchmark.h>

#include <string>

#include "benchmarks/harness/provenance.hpp"
#include "benchmarks/micro/allocation_counter.hpp"

int main(int argc, char** argv) {
  std::string command;
  for (int i = 0; i < argc; ++i) {
    if (i > 0) command += ' ';
    command += argv[i];
  }
  benchmark::AddCustomContext("command", command);
  const bc::BuildInfo& build = bc::build_info();
  const bc::MachineInfo machine = bc::machine_info();
  benchmark::AddCustomContext("beamcontact_version", build.version);
  benchmark::AddCustomContext("beamcontact_git_commit", build.git_commit);
  benchmark::AddCustomContext("beamcontact_build_type", build.build_type);
  benchmark::AddCustomContext("compiler", build.compiler);
  benchmark::AddCustomContext("sanitizers", build.sanitizers.empty() ? "none" : build.sanitizers);
  benchmark::AddCustomContext("cpu_model", machine.cpu_model);
  benchmark::AddCustomContext("os", machine.os);
  benchmark::AddCustomContext("allocations_counted", bc::allocations_counted() ? "yes" : "no");
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
