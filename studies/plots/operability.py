"""The operability's figures: operability against flywheel mass per controller, a polar plot
of RMS roll over heading per controller in one sea state, and the share of time not operable
per leg or heading per controller (docs/operability.md)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from gyrostab.models.util.atomic import savefig_atomic
from gyrostab.models.util.plot_style import head_title, legend_outside, style


def _worst_state(d: dict):
    """The likeliest-weighted largest state over the first controller's heading grid: the
    row of the first leg with the largest RMS roll (its Hs and period)."""
    e = next(iter(d["controllers"].values()))
    conds = e.get("by_heading") or {}
    best = None
    for c in conds.values():
        for leg, x in c["by_leg"].items():
            s = x["sea_states"]
            roll = np.asarray(s["rms_roll_deg"], float)
            if roll.size and np.isfinite(roll).any():
                i = int(np.nanargmax(roll))
                if best is None or roll[i] > best[0]:
                    best = (roll[i], leg, float(s["hs_m"][i]), float(s["period_s"][i]))
    return best


def plot_operability(d: dict, folder, target_pct: float | None = None) -> list[str]:
    """Write ``operability_mass.png`` (with a flywheel grid; a dashed line at ``target_pct``
    when given) and ``roll_polar.png`` (with a heading grid) into ``folder``; returns the
    files written."""
    import matplotlib  # lazy: matplotlib only when a plot is asked for

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # lazy: as above

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    out = []
    own = d["settings"]["flywheel_mass_kg"]
    if any(e.get("by_mass") for e in d["controllers"].values()):
        fig, ax = plt.subplots(figsize=(6.4, 4.0))
        for i, (name, e) in enumerate(d["controllers"].items()):
            pts = {own: e["operability_pct"], **{float(m): x["operability_pct"]
                                                 for m, x in (e.get("by_mass") or {}).items()}}
            m = sorted(pts)
            ax.plot(m, [pts[k] for k in m], marker="o", label=name, **style(i))
        if target_pct is not None:
            ax.axhline(target_pct, color="k", ls="--", lw=0.8, label=f"target {target_pct:g} %")
        ax.set_xlabel("flywheel mass, kg")
        ax.set_ylabel("operability, % of time")
        ax.set_title(head_title(d["scenario"], f"operability, climate {d['climate']['name']}"))
        ax.grid(True, alpha=0.3)
        legend_outside(ax, fontsize=8)
        fig.tight_layout()
        path = folder / "operability_mass.png"
        savefig_atomic(fig, path)
        plt.close(fig)
        out.append(str(path))
    state = _worst_state(d) if d["mode"] == "headings" else None
    if state is not None:
        _, leg, hs, period = state
        fig = plt.figure(figsize=(5.6, 5.6))
        ax = fig.add_subplot(projection="polar")
        for i, (name, e) in enumerate(d["controllers"].items()):
            h, r = [], []
            for cond, c in e["by_heading"].items():
                s = c["by_leg"][leg]["sea_states"]
                j = np.nonzero((np.asarray(s["hs_m"]) == hs)
                               & (np.asarray(s["period_s"]) == period))[0]
                if j.size:
                    h.append(float(cond))
                    r.append(float(s["rms_roll_deg"][j[0]]))
            k = np.argsort(h)
            hh = np.radians(np.append(np.asarray(h)[k], np.asarray(h)[k][:1]))
            rr = np.append(np.asarray(r)[k], np.asarray(r)[k][:1])
            ax.plot(hh, rr, label=name, **style(i))
        ax.set_theta_zero_location("N")
        ax.set_title(f"RMS roll (deg) over heading (180 head seas)\n{leg}\nHs {hs:.3g} m, "
                     f"period {period:.3g} s (the grid's largest roll)", fontsize=9)
        ax.legend(loc="upper right", bbox_to_anchor=(1.15, 1.12), fontsize=8)
        fig.tight_layout()
        path = folder / "roll_polar.png"
        savefig_atomic(fig, path)
        plt.close(fig)
        out.append(str(path))
    return out


def plot_operability_by_leg(d: dict, path, title: str | None = None) -> str:
    """Bars of the share of time each controller of ``d`` (the operability's dict: its
    ``controllers``, each with ``by_leg`` or ``by_heading``) is not operable, per leg or
    heading, in percent on a log axis (a share near 100 % operable reads there as its
    complement); a condition where every criterion holds is drawn at the axis floor and
    marked. Writes the PNG at ``path``."""
    import matplotlib  # lazy: matplotlib only when a plot is asked for

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # lazy: as above

    key = "by_leg" if d["mode"] == "route" else "by_heading"
    names = list(d["controllers"])
    conds = list(next(iter(d["controllers"].values()))[key]) if names else []
    down = {n: [max(0.0, 100.0 - float(d["controllers"][n][key][c]["operability_pct"]))
                for c in conds] for n in names}
    positive = [v for vals in down.values() for v in vals if v > 0]
    floor = min(positive) / 3 if positive else 1e-6
    fig, ax = plt.subplots(figsize=(7.2, 4.2))
    width = 0.8 / max(len(names), 1)
    x = np.arange(len(conds))
    for i, n in enumerate(names):
        heights = [v if v > 0 else floor for v in down[n]]
        bars = ax.bar(x + (i - (len(names) - 1) / 2) * width, heights, width, label=n,
                      color=style(i).get("color"))
        for b, v in zip(bars, down[n], strict=True):
            if v <= 0:
                b.set_hatch("//")
    ax.set_yscale("log")
    ax.set_xticks(x)
    ax.set_xticklabels(conds if key == "by_leg" else [f"{c} deg" for c in conds],
                       rotation=20, ha="right", fontsize=8)
    ax.set_ylabel("not operable, % of time (log)")
    ax.set_title(title or head_title(d.get("scenario"), "time not operable per "
                                     + ("leg" if key == "by_leg" else "heading")
                                     + f", climate {d['climate']['name']}"), fontsize=9)
    ax.grid(True, axis="y", alpha=0.3)
    legend_outside(ax, fontsize=8)
    fig.tight_layout()
    savefig_atomic(fig, Path(path))
    plt.close(fig)
    return str(path)
