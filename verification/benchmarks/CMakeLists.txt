# Benchmarks: Google Benchmark micro-benchmarks; registered as ctest label `bench` (on demand).
