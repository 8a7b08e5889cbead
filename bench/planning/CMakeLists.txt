# planning benchmarks: written next.
