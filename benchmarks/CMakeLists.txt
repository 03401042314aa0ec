# Benchmarks land with the speed-against-error work.
