# What every episode config shares; a setting file sets what differs.
seed: 1
windows: {horizon: 10}
