# The worked example of docs/extending.md: a new setting that extends a shipped config and sets only
# what differs (a 6x6 grid with two targets and two agents).
base: configs/eval/8x8_sigma0.0625.yaml
grid: {rows: 6, cols: 6}
targets: {k: 2}
team: {agents: 2}
eval: {trials: 4, max_measurements: 30, policies: [max_variance, eig], plots: false}
