"""quality.png: each commanded joint against Pepper's limits (shaded), with the moments the
safety stage clamped (red x, at a limit) and speed-limited (orange triangles) marked.

Drawn for `peppertrace report`, the GUI's recording details and `make demo`'s report;
matplotlib's Agg backend, no display.
"""
from peppertrace.core.pepper import joint_limits
from peppertrace.core.quality import at_limit, speed_limited


def plot_quality(path, motion, figures, title):
    """`motion`: core.gesture.Motion; `figures`: core.quality.quality()'s result."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = motion.names
    cols = 2 if len(names) > 1 else 1
    rows = -(-len(names) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(11, 1.9 * rows + 1.2), sharex=True,
                             squeeze=False)
    fraction = figures["speed_fraction"]
    # Left arm in the left column, right arm in the right one, as angles.png.
    order = _column_order(names, rows, cols)
    for ax in axes.ravel():
        ax.set_visible(False)
    for (r, c), name in order.items():
        ax = axes[r, c]
        ax.set_visible(True)
        t, q = motion.tracks[name]
        lo, hi = joint_limits(name)
        ax.axhspan(lo, hi, color="tab:green", alpha=0.12, lw=0)
        ax.axhline(lo, color="tab:green", lw=0.6)
        ax.axhline(hi, color="tab:green", lw=0.6)
        ax.plot(t, q, color="tab:blue", lw=1.1)
        marks = ((at_limit(name, q), "x", "tab:red", "clamped (at a limit)"),
                 (speed_limited(name, t, q, fraction), "v", "tab:orange", "speed-limited"))
        for sel, marker, color, label in marks:
            if sel.any():
                ax.plot(t[sel], q[sel], marker, color=color, ms=4, ls="none", label=label)
        ldlj = figures["smoothness_ldlj"].get(name)
        ax.set_title(f"{name}  LDLJ {ldlj:.1f}" if ldlj is not None else name, fontsize=8,
                     loc="left")
        ax.set_ylim(lo - 0.3, hi + 0.3)
        ax.tick_params(labelsize=7)
    for c in range(cols):
        axes[rows - 1, c].set_xlabel("t (s) from the first command")
    handles, labels = [], []
    for ax in axes.ravel():
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if lab not in labels:
                handles.append(h)
                labels.append(lab)
    if handles:
        fig.legend(handles, labels, fontsize=7, loc="lower right")
    arms = ", ".join(f"{a} {v:.0%}" for a, v in figures["tracked_share_per_arm"].items())
    fig.suptitle(f"{title}: {figures['duration_s']:.1f} s, tracked {figures['tracked_share']:.0%}"
                 f" ({arms}), {figures['clamped_commands']} clamped, "
                 f"{figures['speed_limited_commands']} speed-limited commands", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)


def _column_order(names, rows, cols):
    left = [n for n in names if n.startswith("L")]
    right = [n for n in names if n.startswith("R")]
    other = [n for n in names if n not in left and n not in right]
    if cols == 2 and max(len(left), len(right)) + -(-len(other) // 2) <= rows:
        out = {(i, 0): n for i, n in enumerate(left)}
        out.update({(i, 1): n for i, n in enumerate(right)})
        free = [(r, c) for r in range(rows) for c in range(cols) if (r, c) not in out]
        out.update(dict(zip(free, other)))
        return out
    return {(i // cols, i % cols): n for i, n in enumerate(names)}
