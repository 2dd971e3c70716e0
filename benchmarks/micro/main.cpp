// Entry point of the micro-benchmarks (Google Benchmark); each *_benchmark.cpp
// in this folder registers its own benchmarks.
#include <benchmark/benchmark.h>

BENCHMARK_MAIN();
