"""Benchmarks (`make bench`): each `bench_*` returns rows (name, value, unit, target_or_None)."""
