# SPDX-License-Identifier: Apache-2.0
"""The end of a sweep: the summary table and the plot of the chosen metric."""
import statistics

GROUP_COLUMNS = ("controller", "config", "cycle")


def _number(value):
    if isinstance(value, bool):
        return float(value)
    if isinstance(value, (int, float)):
        return float(value)
    return None


def metric_values(rows, metric):
    return [v for v in (_number(r.get(metric)) for r in rows if r.get("status") == "ok") if v is not None]


def summary_lines(counts, wall_s, rows, metric):
    """The table printed at the end: points done/skipped/failed, wall time, metric statistics."""
    values = metric_values(rows, metric)
    lines = [
        f"  points      {counts['total']} ({counts['done']} run now, {counts['skipped']} already in the output, "
        f"{counts['failed']} failed now; {counts['failed_total']} failed in the output)",
        f"  wall        {wall_s:.1f} s",
    ]
    if values:
        lines.append(
            f"  {metric}  min {min(values):.6g}  median {statistics.median(values):.6g}  max {max(values):.6g}"
            f"  ({len(values)} points)"
        )
    else:
        lines.append(f"  {metric}  no values (no point ran ok, or the metric is not a number)")
    return lines


def _label(group):
    return ", ".join(str(v).rsplit("/", 1)[-1] for v in group if v)


def _groups(rows):
    groups = {}
    for r in rows:
        groups.setdefault(tuple(r.get(c, "") for c in GROUP_COLUMNS), []).append(r)
    return groups


def plot(rows, metric, grid_keys, monte_carlo, path, title):
    """Saves the metric over the swept parameters to `path` (PNG): a histogram for Monte Carlo,
    a line for one grid key, a heat map for two (others averaged), one series/panel per
    controller, configuration and cycle. Returns False when there is nothing to plot."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ok = [r for r in rows if r.get("status") == "ok" and _number(r.get(metric)) is not None]
    if not ok:
        return False
    groups = _groups(ok)
    if monte_carlo or not grid_keys:
        fig, ax = plt.subplots(figsize=(7, 4.5))
        for group, members in groups.items():
            ax.hist([_number(r[metric]) for r in members], bins=50, alpha=0.6, label=_label(group) or None)
        ax.set_xlabel(metric)
        ax.set_ylabel("points")
        if len(groups) > 1:
            ax.legend()
    elif len(grid_keys) == 1:
        key = grid_keys[0]
        fig, ax = plt.subplots(figsize=(7, 4.5))
        for group, members in groups.items():
            xs = sorted({r[key] for r in members})
            ys = [statistics.mean(_number(r[metric]) for r in members if r[key] == x) for x in xs]
            ax.plot(xs, ys, marker="o", label=_label(group) or None)
        ax.set_xlabel(key)
        ax.set_ylabel(metric)
        if len(groups) > 1:
            ax.legend()
    else:
        fig = _heat_maps(plt, groups, metric, grid_keys[0], grid_keys[1])
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def _heat_maps(plt, groups, metric, x_key, y_key):
    fig, axes = plt.subplots(1, len(groups), figsize=(5 * len(groups), 4.5), squeeze=False)
    for ax, (group, members) in zip(axes[0], groups.items()):
        xs = sorted({r[x_key] for r in members})
        ys = sorted({r[y_key] for r in members})
        grid = [[float("nan")] * len(xs) for _ in ys]
        for j, y in enumerate(ys):
            for i, x in enumerate(xs):
                cell = [_number(r[metric]) for r in members if r[x_key] == x and r[y_key] == y]
                if cell:
                    grid[j][i] = statistics.mean(cell)
        image = ax.imshow(grid, origin="lower", aspect="auto", interpolation="nearest")
        ax.set_xticks(range(len(xs)), [f"{x:.4g}" if isinstance(x, float) else x for x in xs], rotation=45)
        ax.set_yticks(range(len(ys)), [f"{y:.4g}" if isinstance(y, float) else y for y in ys])
        ax.set_xlabel(x_key)
        ax.set_ylabel(y_key)
        ax.set_title(_label(group))
        fig.colorbar(image, ax=ax, label=metric)
    return fig
