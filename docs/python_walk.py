"""The walk of docs/python.md, as one script: what a notebook user would type, cell by cell.
Run with the venv's python from the repository's root (or give SPECS=path/to/specs); it
writes its results and figures into the current folder (docs/figures/python_*.png are
its figures). tests/python runs it too, so the walk cannot drift from the module."""

import os
import sys

from matplotlib.figure import Figure

import attain

SPECS = os.environ.get("SPECS", "specs")
FIGURES = sys.argv[1] if len(sys.argv) > 1 else "."

# --- 1. a sweep: φ(τ) and the certified τ* ----------------------------------------------
robot = attain.sweep(os.path.join(SPECS, "cylindrical_robot.toml"), "robot.h5", overwrite=True)
print("answer τ* = %.9f (%s); the grid's τ* = %.7f" % (robot.answer_tau_star, robot.answer, robot.tau_star))
print("switching times of u1:", robot.polished_switches[0])

fig = Figure(figsize=(8.5, 6.5), layout="constrained")
ax_phi, ax_u = fig.subplots(2, 1)
attain.plot.phi_axes(robot, ax=ax_phi)       # φ(τ), τ* marked
attain.plot.control_axes(robot, 0, ax=ax_u)  # the optimal u1 at τ*
fig.savefig(os.path.join(FIGURES, "python_sweep.png"), dpi=110)

# --- 2. the same problem changed in Python: a spec as a dict --------------------------
import tomllib  # noqa: E402

with open(os.path.join(SPECS, "cylindrical_robot.toml"), "rb") as f:
    spec = tomllib.load(f)
spec["controls"]["intervals"] = 200
coarse = attain.sweep(spec, "robot_coarse.h5", overwrite=True)  # saved as robot_coarse.spec.toml
print("N = 200: τ* = %.9f" % coarse.answer_tau_star)

# --- 3. an identification with a progress callback ------------------------------------
def progress(p):
    if p["finished"]:
        print("%d starts in %.2f s, best cost %.3g" % (p["done"], p["elapsed"], p["best"]))


fit = attain.identify(os.path.join(SPECS, "identify_budworm_B_noise.toml"), "budworm.h5", overwrite=True,
                      progress=progress)
best = fit.estimates[fit.best]
print("best estimate:", dict(zip(fit.names, best.round(4))), "optima found:", fit.optimum.max() + 1)

fig = Figure(figsize=(7.5, 6.5), layout="constrained")
ax_w, ax_fit = fig.subplots(2, 1)
attain.plot.waterfall(fit, ax=ax_w)           # sorted costs: the optima
attain.plot.fit_axes(fit, 0, ax=ax_fit)       # the best fit against the data
fig.savefig(os.path.join(FIGURES, "python_identify.png"), dpi=110)

# --- 4. profile likelihoods from the identification -----------------------------------
prof = attain.profile("budworm.h5", "budworm_profiles.h5", overwrite=True)
for iv in prof.intervals:
    print("%-6s 95%% interval [%.4g, %.4g] (%s, %s); the Hessian's [%.4g, %.4g]"
          % (iv.name, iv.lower, iv.upper, iv.lower_end, iv.upper_end, iv.hessian_lower, iv.hessian_upper))

# --- 5. any results file, read back -----------------------------------------------------
again = attain.load("robot.h5")
print(type(again).__name__, again.tau.size, "tasks")
