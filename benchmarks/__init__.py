"""Benchmarks of the closure toolkit (run as scripts or `python -m benchmarks ...`)."""
