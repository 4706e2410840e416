"""Benchmarks: each module has bench_* functions returning (name, value, unit, target) rows."""
