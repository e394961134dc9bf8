"""Benchmarks behind ``flexbiped bench`` (timings on this machine; no asserts)."""
