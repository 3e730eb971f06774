# bench/: Google Benchmark cases for the runtime sampler against its peers (see scripts/bench).
