"""Benchmarks (``make bench``): each ``bench_*.py`` measures a figure beside a baseline."""
