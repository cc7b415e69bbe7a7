# The paper's published results (Tables I, II and III), for the reports to
# print beside ours. Success counts are out of 5 trials per cell; the
# segmentation figures are mean and standard deviation over the paper's
# demonstrations. Never used to tune anything.
success:
  complete:
    ours:                 {forward: {peg: 5, battery: 5, lock: 5, screw: 5}, reverse: {peg: 5, battery: 5, lock: 5, screw: 5}}
    dmp:                  {forward: {peg: 5, battery: 3, lock: 5, screw: 2}, reverse: {peg: 5, battery: 5, lock: 4, screw: 0}}
    dmp_admittance:       {forward: {peg: 5, battery: 5, lock: 0, screw: 2}, reverse: {peg: 5, battery: 5, lock: 5, screw: 0}}
    dmp_twist_admittance: {forward: {peg: 5, battery: 5, lock: 5, screw: 0}, reverse: {peg: 5, battery: 5, lock: 0, screw: 0}}
  unfinished:
    ours:                 {forward: {peg: 5, battery: 5, lock: 5, screw: 3}, reverse: {peg: 5, battery: 5, lock: 5, screw: 3}}
    dmp:                  {forward: {peg: 0, battery: 0, lock: 0, screw: 2}, reverse: {peg: 5, battery: 5, lock: 5, screw: 0}}
    dmp_admittance:       {forward: {peg: 0, battery: 0, lock: 0, screw: 2}, reverse: {peg: 5, battery: 5, lock: 5, screw: 0}}
    dmp_twist_admittance: {forward: {peg: 5, battery: 5, lock: 4, screw: 0}, reverse: {peg: 5, battery: 5, lock: 0, screw: 0}}
trials_per_cell: 5
segmentation:   # F1 at 0.2/0.5/0.8 s tolerance, variation of information, count error: [mean, std]
  ours: {f1_02: [0.67, 0.44], f1_05: [0.92, 0.24], f1_08: [0.98, 0.07], vi: [0.29, 0.32], count: [0.05, 0.22]}
  hgs:  {f1_02: [0.60, 0.48], f1_05: [0.75, 0.41], f1_08: [0.91, 0.25], vi: [0.39, 0.43], count: [0.00, 0.00]}
  kts:  {f1_02: [0.65, 0.46], f1_05: [0.90, 0.26], f1_08: [0.94, 0.23], vi: [0.32, 0.36], count: [0.05, 0.22]}
  awe:  {f1_02: [0.56, 0.38], f1_05: [0.67, 0.31], f1_08: [0.79, 0.23], vi: [0.72, 0.56], count: [2.50, 3.68]}
