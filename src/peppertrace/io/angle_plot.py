"""The ten arm joints over time against Pepper's limits (shaded): one figure for every report.

`peppertrace offline` and `make demo` both draw it; matplotlib's Agg backend, no display.
"""
import numpy as np

from peppertrace.core.pepper import ARM_JOINTS, JOINT_LIMITS


def plot_joint_angles(path, t, q, title, xlabel="t (s)", command_label=None, steps=False,
                      measured=None, measured_label=None):
    """`q` is (N, 10) in ARM_JOINTS order; NaN rows (untracked frames) leave gaps.

    `measured` is an optional (t, q) pair drawn dashed over the commands.
    """
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(5, 2, figsize=(11, 10), sharex=True)
    for i, name in enumerate(ARM_JOINTS):
        ax = axes[i % 5, i // 5]
        lo, hi = JOINT_LIMITS[name]
        ax.axhspan(lo, hi, color="tab:green", alpha=0.12, lw=0)
        ax.axhline(lo, color="tab:green", lw=0.6)
        ax.axhline(hi, color="tab:green", lw=0.6)
        ax.plot(t, np.asarray(q)[:, i], color="tab:blue", lw=1.2,
                drawstyle="steps-post" if steps else "default", label=command_label)
        if measured is not None:
            ax.plot(measured[0], np.asarray(measured[1])[:, i], color="tab:orange", lw=0.9,
                    ls="--", label=measured_label)
        ax.set_ylabel(f"{name}\n(rad)", fontsize=8)
        ax.set_ylim(lo - 0.3, hi + 0.3)
        ax.tick_params(labelsize=7)
    for ax in axes[-1]:
        ax.set_xlabel(xlabel)
    if command_label:
        axes[0, 0].legend(fontsize=7, loc="lower left")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)
