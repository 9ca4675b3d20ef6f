"""The calibration picture: per module, observed runtimes against the declared density, and observed
rates (with their Wilson intervals) against the declared probabilities.  matplotlib, Agg back-end.

The declared density of a set of runs is the mean of the densities declared for each run: what the
runtime histogram should look like if the PLP is right, also when parameters differ between runs.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from plp_rosplan.monitor.calibrate import ModuleCalibration
from plp_rosplan.monitor.tracker import Outcome

_COLOURS = {Outcome.SUCCESS: "tab:blue", Outcome.FAILURE: "tab:orange"}


def _runtimes(axes: plt.Axes, calibration: ModuleCalibration) -> None:
    ended = calibration.ended
    longest = max((r.runtime for r in ended), default=1.0)
    for outcome in (Outcome.SUCCESS, Outcome.FAILURE):
        runs = [r for r in ended if r.outcome is outcome]
        attribute = "runtime_given_success" if outcome is Outcome.SUCCESS else "runtime_given_failure"
        declared = [
            e.distribution
            for r in runs
            if (e := getattr(r.estimate, attribute)) is not None and e.distribution
        ]
        for distribution in declared:
            longest = max(longest, distribution.quantile(0.99))
        if runs:
            axes.hist(
                [r.runtime for r in runs],
                bins=min(20, max(5, len(runs) // 3)),
                density=True,
                alpha=0.45,
                color=_COLOURS[outcome],
                label=f"observed, {outcome.value}",
            )
        if declared:
            grid = np.linspace(0.0, longest * 1.05, 300)
            density = np.mean([d.pdf(grid) for d in declared], axis=0)
            axes.plot(grid, density, color=_COLOURS[outcome], label=f"declared, {outcome.value}")
    axes.set_xlabel("runtime (s)")
    axes.set_ylabel("density")
    axes.legend(fontsize="small")


def _probabilities(axes: plt.Axes, calibration: ModuleCalibration) -> None:
    checks = calibration.probabilities
    positions = np.arange(len(checks))
    for y, check in zip(positions, checks):
        colour = "tab:red" if check.flagged else "tab:green"
        low, high = check.interval
        axes.errorbar(
            [check.rate],
            [y],
            xerr=[[check.rate - low], [high - check.rate]],
            fmt="o",
            color=colour,
            capsize=4,
            label="observed (Wilson interval)" if y == 0 else None,
        )
        if check.declared_runs:
            axes.plot(
                [check.declared_low, check.declared_high],
                [y + 0.2, y + 0.2],
                color="black",
                linewidth=3,
                solid_capstyle="butt",
            )
            axes.plot(
                [check.declared_point], [y + 0.2], "D", color="black", label="declared" if y == 0 else None
            )
    axes.set_yticks(positions, [c.name for c in checks], fontsize="small")
    axes.set_ylim(-0.6, len(checks) - 0.2)
    axes.set_xlim(-0.02, 1.02)
    axes.set_xlabel("probability (red: off)")
    if checks:
        axes.legend(fontsize="small", loc="best", framealpha=0.6)


def plot_calibrations(calibrations: Sequence[ModuleCalibration], path: str | Path) -> Path:
    """Writes the picture of every module that has ended runs; returns the file written."""
    shown = [c for c in calibrations if c.ended]
    figure, grid = plt.subplots(max(1, len(shown)), 2, figsize=(12, 3.2 * max(1, len(shown))), squeeze=False)
    for row, calibration in zip(grid, shown):
        flags = calibration.flags
        verdict = f"{len(flags)} number(s) off" if flags else "as declared"
        late = [c.name.removeprefix("runtime ") for c in calibration.runtimes if c.flagged]
        row[0].set_title(
            f"{calibration.plp}: runtimes ({len(calibration.ended)} runs)"
            + (f"; off: {', '.join(late)}" if late else ""),
            fontsize="medium",
            color="tab:red" if late else "black",
        )
        row[1].set_title(
            f"{calibration.plp}: {verdict}", fontsize="medium", color="tab:red" if flags else "black"
        )
        _runtimes(row[0], calibration)
        _probabilities(row[1], calibration)
    if not shown:
        for axes in grid[0]:
            axes.set_axis_off()
        grid[0][0].text(0.0, 0.5, "no ended runs in the log", fontsize="large")
    figure.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path, dpi=100)
    plt.close(figure)
    return path
