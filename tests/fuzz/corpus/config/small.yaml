seed: 1
threads: 2
limits: {max_memory_mb: 100}
grid:
  rows: 1
  cols: 16
