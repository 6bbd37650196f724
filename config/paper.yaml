# Profile "paper": the paper's run counts and durations (sections 4.1, 4.2, 5.1, 5.2).
profile: paper
seed: 20260101
