"""A parameter study: the folds of the Duffing oscillator of data/models/duffing.toml at H = 3 over
a grid of forcing amplitudes and dampers, one trace per grid point on the local cores; with
``client=dask.distributed.Client(...)`` the same call runs on a cluster. Run from the repository
root: ``python python/examples/study.py``."""

import qzscont

table = qzscont.study(
    "data/models/duffing.toml",
    grid={"forcing.cos.0": [0.02, 0.05, 0.1], "damping.0.0": [0.02, 0.04]},
    what="folds",
    omega=(0.2, 3.0),
    harmonics=3,
)
table["fold_omega"] = table["fold_omega"].map(lambda omegas: ", ".join(f"{w:.6f}" for w in omegas))
print(table.drop(columns=["error"]).to_string(index=False))
table.to_csv("study.csv", index=False)
