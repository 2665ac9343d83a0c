"""Maps of a touch sweep (``hexa report sweep FILE``): over stiffness x depth, for each robot variant (every other
axis the sweep varied), the iteration from which the touch met all four goals and the last iteration's final
force; failed cells marked.
"""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib import patheffects  # noqa: E402
from matplotlib.colors import Normalize, TwoSlopeNorm  # noqa: E402

from .sweep import SweepFiles, summarise  # noqa: E402
from .touch_task import TASK_OPTIONS  # noqa: E402

__all__ = ["MAP_AXES", "read_summary", "sweep_map", "cell_label", "plot_sweep"]

MAP_AXES = ("stiffness", "depth")   # the maps' rows and columns


def read_summary(path: Path) -> pd.DataFrame:
    """The per-cell summary of the sweep whose records are ``path``: its .summary.parquet, or made from the records
    when that is missing or parts of an unfinished run lie beside it. FileNotFoundError naming the file.
    """
    files = SweepFiles(Path(path))
    if files.parts.is_dir():   # a sweep stopped or running: its summary, if any, is older than its parts
        return summarise(files.read())
    if files.summary.exists():
        return pd.read_parquet(files.summary)
    if not files.out.exists():
        raise FileNotFoundError(f"no sweep records at {files.out} (hexa sweep touch --out writes them)")
    return summarise(pd.read_parquet(files.out))


def _variant_axes(summary: pd.DataFrame) -> list[str]:
    """The options other than the maps' that take more than one value in ``summary``."""
    return [name for name in TASK_OPTIONS if name not in (*MAP_AXES, "seed")
            and summary[name].nunique(dropna=False) > 1]


def sweep_map(summary: pd.DataFrame) -> pd.DataFrame:
    """One row per variant, stiffness and depth: over the cell's repeats, the median iteration of convergence of
    those that converged (``converged_at``, NaN: none did), the share that converged, the mean final force [N] and
    the failed repeats.
    """
    keys = [*_variant_axes(summary), *MAP_AXES]
    grouped = summary.groupby(keys, dropna=False, sort=True)
    return grouped.agg(converged_at=("converged_at", "median"), converged=("converged", "mean"),
                       final_force=("final_force", "mean"), failed=("failed", "sum"),
                       repeats=("cell", "size")).reset_index()


def cell_label(name: str, value: float, failed: int, repeats: int) -> str:
    """What a map's square says: its ``value`` of ``name`` (converged_at: an iteration; final_force: [N]; NaN:
    "not met"), and how many of its ``repeats`` failed, if any (alone when all did).
    """
    text = "not met" if np.isnan(value) else f"{value:.0f}" if name == "converged_at" else f"{value:.2f}"
    if failed == 0:
        return text
    return f"{failed:.0f}/{repeats:.0f} failed" if failed == repeats else f"{text}\n{failed:.0f}/{repeats:.0f} failed"


def plot_sweep(path: Path, summary: pd.DataFrame) -> Path:
    """Heat maps of :func:`sweep_map`, saved as PNG at ``path``: a column per variant, the iterations to
    convergence above and the final force below (white at f_d); a cell with failed repeats is hatched and says how
    many of its repeats failed (beside the others' figure), one that did not converge says so.
    """
    if summary["depth"].isna().any():
        raise ValueError("the maps are over stiffness x depth: sweep the obstacle's depth (--grid depth=...), not "
                         "its height")
    table = sweep_map(summary)
    variants = _variant_axes(summary)
    groups = list(table.groupby(variants, dropna=False, sort=True)) if variants else [((), table)]
    stiffness = sorted(table["stiffness"].unique())
    depth = sorted(table["depth"].unique())
    iterations = int(summary["iterations"].max())
    fig, axes = plt.subplots(2, len(groups), figsize=(1.3 * len(depth) * len(groups) + 3, 2 * len(stiffness) + 3),
                             squeeze=False)
    for col, (values, group) in enumerate(groups):
        values = values if isinstance(values, tuple) else (values,)
        label = ", ".join(f"{n.replace('_', ' ')} {v:g}" if isinstance(v, float) else f"{n.replace('_', ' ')} {v}"
                          for n, v in zip(variants, values, strict=True)) or "every cell"
        grid = {name: np.full((len(stiffness), len(depth)), np.nan) for name in ("converged_at", "final_force",
                                                                              "failed", "converged", "repeats")}
        for _, row in group.iterrows():
            i, j = stiffness.index(row["stiffness"]), depth.index(row["depth"])
            for name in grid:
                grid[name][i, j] = row[name]
        f_d = float(np.median(group["force_desired"])) if "force_desired" in group else TASK_OPTIONS["force_desired"]
        finals = grid["final_force"][np.isfinite(grid["final_force"])]
        spread = max(0.1, float(np.abs(finals - f_d).max())) if finals.size else 0.1
        norms = {"converged_at": Normalize(1, iterations), "final_force": TwoSlopeNorm(f_d, f_d - spread, f_d + spread)}
        for ax, name, cmap, unit in ((axes[0, col], "converged_at", "viridis_r", "iteration"),
                                     (axes[1, col], "final_force", "coolwarm", f"N (f_d {f_d:g} N white)")):
            image = ax.imshow(grid[name], cmap=cmap, norm=norms[name], aspect="auto", origin="lower")
            fig.colorbar(image, ax=ax, label=unit, shrink=0.8)
            for i in range(len(stiffness)):
                for j in range(len(depth)):
                    if grid["failed"][i, j] > 0:
                        ax.add_patch(plt.Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, hatch="xx", color="red"))
                    label = cell_label(name, grid[name][i, j], grid["failed"][i, j], grid["repeats"][i, j])
                    ax.text(j, i, label, ha="center", va="center", fontsize=9, color="white",
                            path_effects=[patheffects.withStroke(linewidth=2, foreground="black")])
            ax.set_xticks(range(len(depth)), [f"{d * 1e3:g}" for d in depth])
            ax.set_yticks(range(len(stiffness)), [f"{k:g}" for k in stiffness])
            ax.set(xlabel="depth below the resting tool [mm]", ylabel="stiffness [N/m]",
                   title=f"{label}\n" + ("iteration from which all four goals held" if name == "converged_at"
                                         else "final force, last iteration"))
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
