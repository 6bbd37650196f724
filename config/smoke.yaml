# Profile "smoke": every rule on tiny inputs, for CI (well under a minute).
profile: smoke
seed: 7
