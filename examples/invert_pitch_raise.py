#!/usr/bin/env python3
# %% [markdown]
# # Inverting the bundled pitch raise from Python
#
# A notebook-style script (cells marked `# %%`, as Jupyter, VS Code and
# Spyder read them; or run it whole):
#
#     PYTHONPATH=build/python python3 examples/invert_pitch_raise.py [OUT_DIR]
#
# It inverts `examples/pitch_raise.csv` (a synthetic recording whose truth
# is known, examples/README.md), compares the fitted Q(t) and Ps(t) with
# that truth, and, when matplotlib is there, draws the recording with the
# fitted model and the parameters into OUT_DIR (default: out/python).

# %%
import os
import sys

import numpy as np

import glissando

here = os.path.dirname(os.path.abspath(__file__))
recording = os.path.join(here, "pitch_raise.csv")
out_dir = sys.argv[1] if len(sys.argv) > 1 else os.path.join("out", "python")

# %% [markdown]
# ## The recording
# Both edge trajectories (mm from the glottal midline) at 3704 frames per
# second, with the file's metadata.

# %%
rec = glissando.read_trajectory(recording)
print(rec)
print("fs = %.0f Hz, %d samples, %.3f s" % (rec.meta["fs_hz"], len(rec.time_s),
                                            rec.time_s[-1]))

# %% [markdown]
# ## The inversion
# Both sides jointly with the fast method (one Ps(t), the left Q(t) and the
# right/left ratio q_asym(t)); `side="left"` would fit one side with the
# symmetric model, `method="paper"` the seed's own scheme.

# %%
p = glissando.invert(recording)
s = p.summary
print("%s, side %s: converged %s after %d simulations, correlation %.4f, "
      "f0 error %.2f %%" % (s["method"], s["side"], s["converged"],
                            s["simulations"], s["correlation"],
                            100 * s["f0_rel_rms"]))
ok = p.flags == "ok"
print("%d frames, %d usable; Q %.2f -> %.2f, Ps %.1f -> %.1f cm H2O"
      % (len(ok), ok.sum(), p.Q[ok][0], p.Q[ok][-1], p.ps_cmH2O[ok][0],
         p.ps_cmH2O[ok][-1]))

# %% [markdown]
# ## Against the truth
# The recording's own Q and ps_cmH2O columns are what made it.

# %%
truth = glissando.read_csv(recording, columns=["time_s", "Q", "ps_cmH2O"])
q_true = np.interp(p.time_s, truth.time_s, truth.Q)
ps_true = np.interp(p.time_s, truth.time_s, truth.ps_cmH2O)
print("median |dQ|/Q = %.2f %%, median |dPs|/Ps = %.2f %% (usable frames)"
      % (100 * np.median(abs(p.Q[ok] / q_true[ok] - 1)),
         100 * np.median(abs(p.ps_cmH2O[ok] / ps_true[ok] - 1))))

# %% [markdown]
# ## Figures (if matplotlib is installed)

# %%
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    plt = None
    print("matplotlib is not installed: no figures (apt-get install "
          "python3-matplotlib)")
if plt is not None:
    os.makedirs(out_dir, exist_ok=True)
    fig, ax = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    f = p.fit
    ax[0].plot(f.time_s, f.exp_left_mm, lw=0.6, label="recording, left")
    ax[0].plot(f.time_s, f.model_left_mm, lw=0.6, label="model, left")
    ax[0].set_ylabel("edge (mm)")
    ax[0].legend(loc="upper right")
    ax[1].plot(p.time_s, p.Q, "o-", ms=3, label="fitted Q")
    ax[1].plot(p.time_s, q_true, "k--", label="truth")
    ax[1].set_ylabel("Q")
    ax[1].legend()
    ax[2].plot(p.time_s, p.ps_cmH2O, "o-", ms=3, label="fitted Ps")
    ax[2].plot(p.time_s, p.ps_mean_cmH2O, label="its sliding mean")
    ax[2].plot(p.time_s, ps_true, "k--", label="truth")
    ax[2].set_ylabel("Ps (cm H2O)")
    ax[2].set_xlabel("time (s)")
    ax[2].legend()
    path = os.path.join(out_dir, "invert_pitch_raise.png")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    print("wrote", path)
