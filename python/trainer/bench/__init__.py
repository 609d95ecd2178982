"""Measurements, never assertions: throughput and memory (`benchmarks`), the long soak of
the learning envs (`soak`), COMAN standing in a scenario (`stand`, `cpgwalk demo`)."""
