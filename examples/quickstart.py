# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # swarmmap quickstart
#
# One simulation, one sweep, and one figure against the paper's model (Billard, Ijspeert &
# Martinoli, *Connection Science* 11(3-4), 1999). Open it with `jupytext --to notebook
# examples/quickstart.py` (or in Jupyter with the jupytext extension), or run it as a script.

# %%
import matplotlib.pyplot as plt

import swarmmap

print("swarmmap", swarmmap.__version__)

# %% [markdown]
# ## One simulation
#
# Five robots in the small arena with local communication; every object relocates every
# 40 s, over 400 s, four replicas of seed 1. `to_dataframe()` has one row per run: the spec and
# every scalar output.

# %%
sim = swarmmap.simulate("event", "local", "small", 5, period=40.0, duration=400.0, runs=4, seed=1)
sim.to_dataframe()[["replica", "n_robots", "period_s", "mean_correct", "mean_incorrect"]]

# %% [markdown]
# `series()` is the database's correct and incorrect counts over time, one row per run and
# sample; `plot()` draws them (each run thin, their mean thick), the quantities of figure 5.

# %%
sim.series().head()

# %%
sim.plot()
plt.show()

# %% [markdown]
# ## One sweep
#
# The learning time of a static environment against the number of robots (the paper's
# figure 4, small arena): every combination of the grid's values is a point, each point runs
# replicas 0-5 of seed 1. The frame does not depend on `jobs`.

# %%
ROBOTS = [2, 4, 6, 8]
runs = swarmmap.sweep(
    {"backend": "event", "comm": "local", "arena": "small", "robots": ROBOTS},
    runs=6,
    seed=1,
    jobs=2,
)
runs[["n_robots", "replica", "learned", "learning_time_s"]].head()

# %% [markdown]
# ## One figure against the model
#
# The simulated mean learning time (with its standard error) against the model's prediction:
# the equations as printed, and the `consistent` variant (a probability model of the simulated
# process; docs/model.md explains why equation (1) as printed predicts shorter times).

# %%
model = swarmmap.sweep(
    {
        "backend": "analytic",
        "variant": ["as_printed", "consistent"],
        "comm": "local",
        "arena": "small",
        "robots": ROBOTS,
    }
)
sims = runs.groupby("n_robots")["learning_time_s"].agg(["mean", "sem"])

fig, ax = plt.subplots(figsize=(6, 3.5), layout="constrained")
ax.errorbar(sims.index, sims["mean"], yerr=sims["sem"], fmt="o", capsize=3, label="event (6 runs)")
for variant, one in model.groupby("variant"):
    ax.plot(one["n_robots"], one["mean_time_s"], marker=".", label=f"model, {variant}")
ax.set_xlabel("number of robots")
ax.set_ylabel("learning time [s]")
ax.set_title("Small arena, local communication, static environment")
ax.legend(frameon=False)
plt.show()

# %%
comparison = sims.join(model.pivot(index="n_robots", columns="variant", values="mean_time_s"))
comparison.round(1)
