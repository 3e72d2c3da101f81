grid: {rows: 4, cols: 4}
planner: {samples: 10}

#--set
eval.policies=[eig,das]
sensing.sigma=0.2
team={agents: 2, p_drop: 0.5}
