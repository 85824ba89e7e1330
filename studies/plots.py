"""Time-series plots of closed-loop runs (the panels of thesis Figures 5.1.2-5.3.4)."""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from gyrostab.models.atomic import savefig_atomic  # noqa: E402


def plot_run(results, path: str, loss_angle_deg: float | None = None,
             title: str | None = None) -> None:
    """Gyro angle, vehicle angle, motor torque and gyro counter torque against time, one
    line per run; the precession limit is drawn when given. Writes a PNG to ``path``."""
    fig, axes = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
    for r in results:
        label = r.controller
        axes[0].plot(r.t, np.degrees(r.x[:, 0]), label=label)
        axes[1].plot(r.t, np.degrees(r.x[:, 2]), label=label)
        axes[2].step(r.t[:-1], r.u, where="post", label=label)
        axes[3].plot(r.t, r.gyro_torque, label=label)
    if loss_angle_deg:
        for sign in (1, -1):
            axes[0].axhline(sign * loss_angle_deg, color="k", ls="--", lw=0.8)
    labels = ["gyro (precession) angle [deg]", "vehicle (roll) angle [deg]",
              "gimbal motor torque [N m]", "gyro counter torque [N m]"]
    for ax, lab in zip(axes, labels, strict=True):
        ax.set_ylabel(lab)
        ax.grid(True, alpha=0.4)
    axes[-1].set_xlabel("time [s]")
    axes[0].legend(loc="best", fontsize=8)
    fig.suptitle(title or (results[0].scenario if results else ""))
    fig.tight_layout()
    savefig_atomic(fig, path, dpi=110)
    plt.close(fig)
