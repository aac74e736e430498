"""The benchmarks' Python side (docs/performance.md): FMPy and scipy timings, internal
step counts and the report that puts them beside the Rust numbers."""
