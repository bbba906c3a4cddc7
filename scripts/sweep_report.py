#!/usr/bin/env python3
"""The report of an `acuav sweep` output (`acuav sweep-report sweep.csv --out-dir D` runs this).

Reads a sweep CSV (UTF-8; first line '# acuav-sweep/...', then the header and one row per run)
and writes into D (created, with its missing parents):
  report.md          what a person reads: the sweep, the pass rate of every target with its
                     Wilson 95 % interval, the quantiles of every metric (a metric with one value
                     in every run says "constant: VALUE" and gets no figure), the rank
                     correlation (Spearman) of every other metric with every parameter, the worst
                     runs with their parameters, and the figures;
  report.json        the same numbers for programs;
  the figures (--plots summary, the default):
    pass_rates.png       the pass rate of every target with its Wilson 95 % interval;
    sensitivity.png      Spearman's rho of every metric that varies with every parameter that
                         varies;
    hist_<metric>.png    the histogram of each metric the worst runs are listed by (--worst-by);
    scatter_<metric>.png that metric against each parameter, one panel per parameter;
  --plots all: hist_ and scatter_ of every metric that varies; --plots none: no PNGs.

The columns, by their place in the header (docs/cli.md, "acuav sweep"):
  run, PARAMETERS..., status, reason, then the results. A result column whose values are all
  true/false (or 1/0, pass/fail) and whose name is pass:X (what acuav sweep writes for the
  scenario's target on metric X), pass_X, X_pass, X_passed or all_passed is a target; every
  other numeric result column is a metric. `status` = ok is a target of its own.
Runs whose metric is empty or not finite (a failed run) are left out of that metric's numbers
and counted. The worst runs are those with the largest values of each metric of --worst-by
(default: the metrics of the targets, else the first metric); larger is worse.

The whole input is checked before anything is drawn, and every output is written into a
temporary folder first (D/.sweep-report.tmp.PID, or PARENT/.NAME.tmp.PID when D does not
exist) and moved into place only when all of it is written: a failed report leaves D as it was.

Needs numpy, scipy and matplotlib: Debian's python3-numpy, python3-scipy, python3-matplotlib
for /usr/bin/python3. Exit status: 0 success, 2 a failed report (bad input, an output that
cannot be written), with one line on stderr.
"""
import argparse
import csv
import io
import json
import logging
import math
import os
import re
import shutil
import signal
import stat
import sys
import traceback
import warnings

PROG = "acuav sweep-report"
WHO = "acuav: sweep-report"  # the start of every line on stderr, as the other subcommands of acuav

try:
    import numpy as np
except ImportError as e:  # pragma: no cover
    sys.stderr.write(f"{WHO}: needs numpy ({e}); run it with /usr/bin/python3 "
                     "(apt-get install python3-numpy python3-scipy python3-matplotlib)\n")
    sys.exit(2)

QUANTILES = (5, 50, 95)
TARGET_NAME = re.compile(r"^(pass:.+|pass_.+|.+_pass|.+_passed|all_passed)$")
TRUE_WORDS = {"1", "true", "pass", "passed", "yes"}
FALSE_WORDS = {"0", "false", "fail", "failed", "no"}
PLOT_SETS = ("summary", "all", "none")


class BadInput(Exception):
    """A failed report (bad input, an output that cannot be written): one line on stderr, exit 2."""


def scipy_stats():
    """scipy.stats, imported when the first statistic is computed (after the input is read: the
    import takes a second)."""
    try:
        from scipy import stats
    except ImportError as e:  # pragma: no cover
        raise BadInput(f"needs scipy ({e}; Debian: apt-get install python3-scipy)")
    return stats


# ---- the statistics (checked against closed forms in tests/test_sweep_report.py) -------------

def quantiles(values, percents=QUANTILES):
    """The percentiles of `values` (numpy's default linear interpolation, Hyndman-Fan type 7) and
    the maximum, as a dict {"p5": ..., "p50": ..., "p95": ..., "max": ...}; NaNs for no values."""
    x = np.asarray(values, dtype=float)
    if x.size == 0:
        return {**{f"p{p}": math.nan for p in percents}, "max": math.nan}
    q = np.percentile(x, percents)
    return {**{f"p{p}": float(v) for p, v in zip(percents, q)}, "max": float(np.max(x))}


def wilson(passed, n, confidence=0.95):
    """The Wilson score interval of a pass rate passed / n (scipy's binomtest, method 'wilson',
    no continuity correction): (low, high); (nan, nan) for n = 0."""
    if n == 0:
        return (math.nan, math.nan)
    ci = scipy_stats().binomtest(int(passed), int(n)).proportion_ci(confidence_level=confidence, method="wilson")
    return (float(ci.low), float(ci.high))


def spearman(x, y):
    """Spearman's rank correlation of x and y (scipy.stats.spearmanr; ties get mean ranks);
    nan when either is constant or fewer than 3 pairs."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    if x.size < 3 or np.all(x == x[0]) or np.all(y == y[0]):
        return math.nan
    return float(scipy_stats().spearmanr(x, y)[0])


# ---- reading the sweep -----------------------------------------------------------------------

def read_text(path):
    """The text of the sweep file `path`: a regular file, decoded as UTF-8 (what acuav writes);
    BadInput naming the line and the byte otherwise."""
    try:
        st = os.stat(path)
        if not stat.S_ISREG(st.st_mode):
            kind = "a folder" if stat.S_ISDIR(st.st_mode) else "not a regular file"
            raise BadInput(f"cannot read '{path}': {kind}")
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise BadInput(f"cannot read '{path}': {e.strerror}")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        line = data.count(b"\n", 0, e.start) + 1
        column = e.start - (data.rfind(b"\n", 0, e.start) + 1) + 1
        raise BadInput(f"'{path}' line {line}, column {column}: byte 0x{data[e.start]:02x} is not UTF-8 "
                       "(not an acuav sweep output)")


class Sweep:
    """The columns of a sweep output, by role. Every check of the input is made here, so a
    Sweep that exists can be reported."""

    def __init__(self, path):
        lines = io.StringIO(read_text(path), newline="")
        first = lines.readline().rstrip("\r\n")
        if not first.startswith("# acuav-sweep/"):
            raise BadInput(f"'{path}' is not an acuav sweep output (expected the first line '# acuav-sweep/...')")
        reader = csv.reader(lines, strict=True)
        try:
            rows = list(reader)
        except csv.Error as e:
            raise BadInput(f"'{path}' line {reader.line_num + 1}: {e}")
        if not rows:
            raise BadInput(f"'{path}': no column header after the first line")
        self.first = first
        self.header = rows[0]
        self.rows = rows[1:]
        seen = set()
        for name in self.header:
            if name in seen:
                raise BadInput(f"'{path}' line 2: column '{name}' appears twice")
            seen.add(name)
        for i, r in enumerate(self.rows):
            if len(r) != len(self.header):
                raise BadInput(f"'{path}' line {i + 3}: {len(r)} fields, the header has {len(self.header)}")
        if not self.rows:
            raise BadInput(f"'{path}': no runs")
        if self.header[0] != "run" or "status" not in self.header:
            raise BadInput(f"'{path}': expected the columns run, PARAMETERS..., status, ...; got {','.join(self.header[:4])}...")
        s = self.header.index("status")
        self.params = self.header[1:s]
        self.sampled = [m.group(1) for m in re.finditer(r" sample=([^=*+]+)[*+]?=", first)]  # PATH=, PATH*=, PATH+=
        col = {name: [r[i] for r in self.rows] for i, name in enumerate(self.header)}
        self.run = []
        for i, t in enumerate(col["run"]):
            if not re.fullmatch(r"[0-9]+", t.strip()):
                raise BadInput(f"'{path}' line {i + 3}: column 'run' holds '{t}', not a run number (a whole number >= 0)")
            self.run.append(int(t))
        self.status = col["status"]
        self.reason = col.get("reason", [""] * len(self.rows))
        self.values = {}
        for p in self.params:
            self.values[p] = self._numbers(p, col[p], path, parameter=True)
        self.targets, self.metrics = {}, []
        for name in self.header[s + 1:]:
            if name == "reason":
                continue
            words = {v.strip().lower() for v in col[name]}
            if TARGET_NAME.match(name) and words <= TRUE_WORDS | FALSE_WORDS:
                self.targets[name] = [v.strip().lower() in TRUE_WORDS for v in col[name]]
            else:
                try:
                    self.values[name] = self._numbers(name, col[name], path, parameter=False)
                    self.metrics.append(name)
                except BadInput:
                    pass  # a text column: neither a metric nor a target

    @staticmethod
    def _numbers(name, texts, path, parameter):
        """The column as numbers. A parameter needs a finite number in every row; a metric may
        be empty or not finite (a failed run: NaN)."""
        out = []
        for i, t in enumerate(texts):
            t = t.strip()
            if t == "" and not parameter:
                out.append(math.nan)
                continue
            try:
                v = float(t)
            except ValueError:
                raise BadInput(f"'{path}' line {i + 3}: column '{name}' holds '{t}', not a number")
            if parameter and not math.isfinite(v):
                raise BadInput(f"'{path}' line {i + 3}: parameter column '{name}' holds '{t}', not a finite number")
            out.append(v)
        return np.array(out)


# ---- the report ------------------------------------------------------------------------------

def fmt(v, digits=4):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "–"
    if isinstance(v, (int, np.integer)):
        return str(v)
    if v == 0:
        return "0"
    return f"{v:.{digits}g}"


def slug(name):
    return re.sub(r"[^A-Za-z0-9]+", "_", name).strip("_") or "col"


def target_metric(target, metrics):
    """The metric a target checks: pass:X / pass_X / X_pass / X_passed -> X, when X is a metric."""
    m = re.match(r"^pass[:_](.+)$", target) or re.match(r"^(.+?)_pass(ed)?$", target)
    if m and m.group(1) in metrics:
        return m.group(1)
    return None


def analyse(sweep, worst_n, worst_by):
    n = len(sweep.rows)
    targets = {"status ok (the run completed)": [s == "ok" for s in sweep.status], **sweep.targets}
    out = {"source": sweep.first, "runs": n, "parameters": sweep.params, "sampled": sweep.sampled,
           "status": {s: sweep.status.count(s) for s in sorted(set(sweep.status))},
           "targets": {}, "metrics": {}, "spearman": {}, "worst": {}}
    for name, passed in targets.items():
        k = int(sum(passed))
        lo, hi = wilson(k, n)
        out["targets"][name] = {"passed": k, "runs": n, "rate": k / n, "wilson95": [lo, hi]}
    varying = [p for p in sweep.params if np.unique(sweep.values[p]).size > 1]
    for m in sweep.metrics:
        v = sweep.values[m]
        finite = np.isfinite(v)
        out["metrics"][m] = {"n": int(finite.sum()), "missing": int((~finite).sum()), **quantiles(v[finite]),
                             "constant": constant_value(v[finite])}
        out["spearman"][m] = {p: spearman(sweep.values[p][finite], v[finite]) for p in varying}
    if not worst_by:
        worst_by = [tm for tm in (target_metric(t, sweep.metrics) for t in sweep.targets) if tm]
        worst_by = list(dict.fromkeys(worst_by)) or sweep.metrics[:1]
    for m in worst_by:
        if m not in sweep.values or m in sweep.params:
            raise BadInput(f"--worst-by '{m}': no such metric (metrics: {', '.join(sweep.metrics)})")
        v = sweep.values[m]
        # NaN (a failed run) first: it is worse than any number; then by value, largest first.
        order = [i for i in range(n) if math.isnan(v[i])] + sorted(
            (i for i in range(n) if not math.isnan(v[i])), key=lambda i: -v[i])
        out["worst"][m] = [{"run": sweep.run[i], "value": float(v[i]), "status": sweep.status[i],
                            "reason": sweep.reason[i],
                            "failed_targets": [t for t, p in sweep.targets.items() if not p[i]],
                            "parameters": {p: float(sweep.values[p][i]) for p in sweep.params}}
                           for i in order[:worst_n]]
    out["varying"] = varying
    out["worst_by"] = worst_by
    return out


def constant_value(finite_values):
    """The one value of a metric that has the same value in every run that produced it, else None
    (also None when no run produced it)."""
    if finite_values.size == 0 or not np.all(finite_values == finite_values[0]):
        return None
    return float(finite_values[0])


def varying_metrics(sweep, res):
    """The metrics with at least two different values: the ones with figures and a sensitivity."""
    return [m for m in sweep.metrics if res["metrics"][m]["n"] > 0 and res["metrics"][m]["constant"] is None]


def figure_plan(sweep, res, plot_set):
    """The figures to draw, in order, as (file name, what, metric or None); file names are unique.
    summary: the pass rates, the sensitivity, and hist_/scatter_ of the --worst-by metrics; all:
    hist_/scatter_ of every metric that varies; none: nothing."""
    if plot_set == "none":
        return []
    varying = varying_metrics(sweep, res)
    plan = [("pass_rates.png", "pass_rates", None)]
    if varying and res["varying"]:
        plan.append(("sensitivity.png", "sensitivity", None))
    chosen = varying if plot_set == "all" else [m for m in res["worst_by"] if m in varying]
    for name in chosen + (res["varying"] if chosen else []):
        v = sweep.values[name]
        v = v[np.isfinite(v)]
        if not math.isfinite(float(np.max(v)) - float(np.min(v))):  # no axis or bins can span it
            raise BadInput(f"column '{name}' spans {fmt(float(np.min(v)))} ... {fmt(float(np.max(v)))}, "
                           "more than a double holds: no figure can show it (--plots none, or --metric)")
    used = {f for f, _, _ in plan}
    for m in chosen:
        base, k = slug(m), 1
        while f"hist_{base}.png" in used or f"scatter_{base}.png" in used:  # two names, one slug
            k += 1
            base = f"{slug(m)}_{k}"
        plan.append((f"hist_{base}.png", "hist", m))
        used.add(f"hist_{base}.png")
        if res["varying"]:
            plan.append((f"scatter_{base}.png", "scatter", m))
            used.add(f"scatter_{base}.png")
    return plan


def load_pyplot():
    """matplotlib's pyplot on the Agg backend, quiet (its notes on the font cache and the config
    folder would be extra lines on stderr)."""
    logging.getLogger("matplotlib").setLevel(logging.ERROR)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        raise BadInput(f"needs matplotlib for the figures ({e}; --plots none draws none; Debian: "
                       "apt-get install python3-matplotlib)")
    return plt


def draw(plt, sweep, res, what, m, path):
    """Draws one figure of figure_plan into `path` (PNG)."""
    if what == "pass_rates":
        names = list(res["targets"])
        rate = np.array([res["targets"][t]["rate"] for t in names])
        lo = np.array([res["targets"][t]["wilson95"][0] for t in names])
        hi = np.array([res["targets"][t]["wilson95"][1] for t in names])
        fig, ax = plt.subplots(figsize=(6.0, 0.9 + 0.4 * len(names)))
        y = np.arange(len(names))
        ax.barh(y, 100 * rate, color="#4477aa", height=0.6)
        ax.errorbar(100 * rate, y, xerr=[100 * (rate - lo), 100 * (hi - rate)], fmt="none", ecolor="k",
                    capsize=3, linewidth=0.8)
        ax.set_yticks(y, names, fontsize=8)
        ax.invert_yaxis()
        ax.set_xlim(0, 100)
        ax.set_xlabel("pass rate [%] (bar: Wilson 95 %)")
        ax.set_title(f"{res['runs']} runs", fontsize=9)
    elif what == "sensitivity":
        rows, cols = varying_metrics(sweep, res), res["varying"]
        rho = np.array([[res["spearman"][r][p] for p in cols] for r in rows], dtype=float)
        fig, ax = plt.subplots(figsize=(3.5 + 0.45 * len(cols), 1.2 + 0.3 * len(rows)))
        im = ax.imshow(np.ma.masked_invalid(rho), cmap="RdBu_r", vmin=-1, vmax=1, aspect="auto")
        ax.set_xticks(np.arange(len(cols)), cols, rotation=90, fontsize=7)
        ax.set_yticks(np.arange(len(rows)), rows, fontsize=7)
        if rho.size <= 400:
            for (i, j), v in np.ndenumerate(rho):
                if math.isfinite(v):
                    ax.text(j, i, f"{v:.2f}", ha="center", va="center", fontsize=6)
        fig.colorbar(im, ax=ax, label="Spearman rho")
        ax.set_title(f"|rho| below {2 / math.sqrt(res['runs']):.2f} is noise", fontsize=9)
    elif what == "hist":
        v = sweep.values[m]
        v = v[np.isfinite(v)]
        fig, ax = plt.subplots(figsize=(5.5, 3.6))
        ax.hist(v, bins=min(50, max(10, int(math.sqrt(v.size)))), color="#4477aa", edgecolor="white", linewidth=0.4)
        q = res["metrics"][m]
        for key, style in (("p5", ":"), ("p50", "--"), ("p95", ":")):
            ax.axvline(q[key], color="k", linestyle=style, linewidth=0.8)
        ax.set_xlabel(m)
        ax.set_ylabel("runs")
        ax.set_title(f"{m}: 5 / 50 / 95 % dotted, dashed, dotted", fontsize=9)
    else:  # scatter: one panel per parameter that varies
        params = res["varying"]
        cols = min(3, len(params))
        nrows = (len(params) + cols - 1) // cols
        fig, axes = plt.subplots(nrows, cols, figsize=(4.0 * cols, 3.2 * nrows), squeeze=False)
        vm = sweep.values[m]
        ok = np.isfinite(vm)
        for k, p in enumerate(params):
            ax = axes[k // cols][k % cols]
            ax.scatter(sweep.values[p][ok], vm[ok], s=6, alpha=0.6, color="#4477aa", linewidths=0)
            ax.set_xlabel(p, fontsize=8)
            ax.set_ylabel(m, fontsize=8)
            ax.set_title(f"Spearman {fmt(res['spearman'][m][p], 2)}", fontsize=8)
            ax.tick_params(labelsize=7)
        for k in range(len(params), nrows * cols):
            axes[k // cols][k % cols].set_visible(False)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def markdown(sweep, res, plan, csv_name):
    L = []
    L.append(f"# Sweep report: {csv_name}\n")
    L.append(f"`{res['source']}`\n")
    st = ", ".join(f"{k} {v}" for k, v in res["status"].items())
    L.append(f"{res['runs']} runs ({st}). Parameters: "
             + (", ".join(f"`{p}`" + (" (sampled)" if p in res["sampled"] else "") for p in sweep.params) or "none")
             + ".\n")
    L.append("## Targets\n")
    L.append("The pass rate with its Wilson 95 % score interval (the interval a binomial proportion "
             "of this many runs leaves).\n")
    L.append("| target | passed | rate | Wilson 95 % |")
    L.append("|---|---:|---:|---|")
    for t, r in res["targets"].items():
        lo, hi = r["wilson95"]
        L.append(f"| {t} | {r['passed']} / {r['runs']} | {100 * r['rate']:.1f} % | "
                 f"[{100 * lo:.1f} %, {100 * hi:.1f} %] |")
    L.append("")
    L.append("## Metrics\n")
    L.append("Quantiles over the runs that produced the metric (linear interpolation).\n")
    constant = [m for m in res["metrics"] if res["metrics"][m]["constant"] is not None]
    L.append("| metric | runs | 5 % | 50 % | 95 % | max |")
    L.append("|---|---:|---:|---:|---:|---:|")
    for m, q in res["metrics"].items():
        if m in constant:
            continue
        miss = f" ({q['missing']} missing)" if q["missing"] else ""
        L.append(f"| {m} | {q['n']}{miss} | {fmt(q['p5'])} | {fmt(q['p50'])} | {fmt(q['p95'])} | {fmt(q['max'])} |")
    L.append("")
    if constant:
        L.append("The same value in every run that produced it (no figure, no sensitivity):\n")
        for m in constant:
            q = res["metrics"][m]
            miss = f" ({q['missing']} missing)" if q["missing"] else ""
            L.append(f"- {m}: constant: {fmt(q['constant'], 6)}{miss}")
        L.append("")
    varying = varying_metrics(sweep, res)
    if res["varying"] and varying:
        L.append("## Sensitivity\n")
        L.append("Spearman's rank correlation of each metric with each parameter: +1 the metric "
                 "grows with the parameter, -1 it falls, 0 no monotone relation. With n runs, "
                 f"|rho| below about 2/sqrt(n) = {2 / math.sqrt(res['runs']):.2f} is noise.\n")
        L.append("| metric | " + " | ".join(f"`{p}`" for p in res["varying"]) + " |")
        L.append("|---|" + "---:|" * len(res["varying"]))
        for m in varying:
            L.append(f"| {m} | " + " | ".join(fmt(res["spearman"][m][p], 2) for p in res["varying"]) + " |")
        L.append("")
    for m, runs in res["worst"].items():
        L.append(f"## The {len(runs)} worst runs by {m}\n")
        L.append(f"| run | {m} | status | failed targets | " + " | ".join(f"`{p}`" for p in sweep.params) + " |")
        L.append("|---:|---:|---|---|" + "---:|" * len(sweep.params))
        for r in runs:
            ft = ", ".join(r["failed_targets"]) or "–"
            stt = r["status"] + (f" ({r['reason']})" if r["reason"] else "")
            L.append(f"| {r['run']} | {fmt(r['value'], 6)} | {stt} | {ft} | "
                     + " | ".join(fmt(r["parameters"][p], 6) for p in sweep.params) + " |")
        L.append("")
    if plan:
        L.append("## Figures\n")
        captions = {"pass_rates": "the pass rates with their Wilson 95 % intervals",
                    "sensitivity": "Spearman's rho of each metric with each parameter"}
        for f, what, m in plan:
            alt = captions.get(what) or (f"histogram of {m}" if what == "hist" else f"{m} against the parameters")
            L.append(f"![{alt}]({f})")
        others = [m for m in varying if m not in {m for _, _, m in plan}]
        if others:
            L.append("")
            L.append(f"`--plots all` draws the figures of the other metrics that vary ({len(others)}).")
        L.append("")
    return "\n".join(L) + "\n"


def nan_to_none(x):
    """JSON has no NaN or infinity: None (null) for them."""
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, dict):
        return {k: nan_to_none(v) for k, v in x.items()}
    if isinstance(x, list):
        return [nan_to_none(v) for v in x]
    return x


# ---- the output folder -----------------------------------------------------------------------

class OutDir:
    """The output folder: checked before anything is drawn, written through a temporary folder.

    OutDir(path, names, inputs) checks that `path` is a folder or can be made one (every existing
    ancestor a folder), that none of the files `names` would replace a folder or one of `inputs`.
    `with out:` makes the missing parents and the temporary folder; out.file(name) is where to
    write; out.commit() moves the files into place (report.md last), or the whole folder when
    `path` did not exist. Leaving the block without commit() removes the temporary folder and
    the parents it made."""

    def __init__(self, path, names, inputs):
        if path == "":
            raise BadInput("--out-dir: expected a folder, got an empty path")
        self.path = os.path.abspath(path)
        self.names = names
        self.shown = path
        self.exists = os.path.lexists(self.path)
        if self.exists:
            if not os.path.isdir(self.path):
                raise BadInput(f"--out-dir '{path}': exists and is not a folder")
            for name in names:
                dest = os.path.join(self.path, name)
                if os.path.lexists(dest) and not os.path.isfile(dest):
                    kind = "a folder" if os.path.isdir(dest) else "not a regular file"
                    raise BadInput(f"--out-dir '{path}': '{os.path.join(path, name)}' is {kind}; "
                                   "nothing written")
                for i in inputs:
                    if os.path.exists(dest) and os.path.exists(i) and os.path.samefile(dest, i):
                        raise BadInput(f"--out-dir '{path}': '{os.path.join(path, name)}' is the input "
                                       f"'{i}'; nothing written")
            self.tmp = os.path.join(self.path, f".sweep-report.tmp.{os.getpid()}")
        else:
            ancestor = os.path.dirname(self.path)
            while not os.path.lexists(ancestor):
                ancestor = os.path.dirname(ancestor)
            if not os.path.isdir(ancestor):
                shown = ancestor if os.path.isabs(path) else os.path.relpath(ancestor)
                raise BadInput(f"--out-dir '{path}': '{shown}' is not a folder")
            self.tmp = os.path.join(os.path.dirname(self.path), f".{os.path.basename(self.path)}.tmp.{os.getpid()}")
        self.made = []  # the missing parents this made, outermost first
        self.committed = False

    def __enter__(self):
        try:
            missing, p = [], os.path.dirname(self.path)
            while not os.path.lexists(p):
                missing.append(p)
                p = os.path.dirname(p)
            for p in reversed(missing):
                os.mkdir(p)
                self.made.append(p)
            os.mkdir(self.tmp)
        except OSError as e:
            self._clean()
            raise BadInput(f"--out-dir '{self.shown}': cannot make '{e.filename}': {e.strerror}")
        return self

    def file(self, name):
        return os.path.join(self.tmp, name)

    def commit(self):
        try:
            if self.exists:
                for name in sorted(self.names, key=lambda n: n == "report.md"):  # report.md last
                    os.replace(self.file(name), os.path.join(self.path, name))
                os.rmdir(self.tmp)
            else:
                os.rename(self.tmp, self.path)
        except OSError as e:
            raise BadInput(f"--out-dir '{self.shown}': cannot move the report into place: {e.strerror}")
        self.committed = True

    def __exit__(self, *exc):
        if not self.committed:
            self._clean()
        return False

    def _clean(self):
        shutil.rmtree(self.tmp, ignore_errors=True)
        for p in reversed(self.made):
            try:
                os.rmdir(p)
            except OSError:
                pass


# ---- the command -----------------------------------------------------------------------------

class OneLineParser(argparse.ArgumentParser):
    """argparse with errors on one line (the CLI's contract), exit 2."""

    def error(self, message):
        self.exit(2, f"{WHO}: {message} (see --help)\n")


class Terminated(Exception):
    """SIGTERM: the report stops, and its temporary folder is removed."""


def report(a):
    """The report of the arguments `a`: every check first, then the figures and the two files
    into a temporary folder, then into place. Returns the line for stderr."""
    if a.worst < 0:
        raise BadInput(f"--worst: expected a whole number >= 0, got {a.worst}")
    if a.out_dir == "":
        raise BadInput("--out-dir: expected a folder, got an empty path")
    sweep = Sweep(a.csv)
    for m in a.metric:
        if m not in sweep.metrics:
            raise BadInput(f"--metric '{m}': no such metric (metrics: {', '.join(sweep.metrics)})")
    if a.metric:
        sweep.metrics = list(dict.fromkeys(a.metric))
    res = analyse(sweep, a.worst, a.worst_by)
    plan = figure_plan(sweep, res, a.plots)
    md = markdown(sweep, res, plan, os.path.basename(a.csv))
    js = json.dumps(nan_to_none(res), indent=1, allow_nan=False)
    out = OutDir(a.out_dir, [f for f, _, _ in plan] + ["report.json", "report.md"], [a.csv])
    plt = load_pyplot() if plan else None
    with out:
        for f, what, m in plan:
            draw(plt, sweep, res, what, m, out.file(f))
        for name, text in (("report.json", js), ("report.md", md)):
            with open(out.file(name), "w", encoding="utf-8") as f:
                f.write(text)
        out.commit()
    n_const = sum(1 for q in res["metrics"].values() if q["constant"] is not None)
    return (f"{WHO}: {res['runs']} runs, {len(sweep.metrics)} metrics ({n_const} constant), "
            f"{len(res['targets'])} targets, {len(sweep.params)} parameters, {len(plan)} figures -> "
            f"{os.path.join(a.out_dir, 'report.md')}")


def main(argv=None):
    ap = OneLineParser(prog=PROG, description=__doc__.split("\n\n")[0],
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv", help="the output of acuav sweep (or sweep-merge)")
    ap.add_argument("--out-dir", required=True,
                    help="folder for report.md, report.json and the PNGs (created, with its parents)")
    ap.add_argument("--worst", type=int, default=10, help="how many worst runs to list (default 10)")
    ap.add_argument("--worst-by", action="append", default=[], metavar="METRIC",
                    help="list the worst runs by this metric (repeatable; default: the targets' metrics)")
    ap.add_argument("--metric", action="append", default=[], metavar="METRIC",
                    help="report only these metrics (repeatable; default: every metric column)")
    ap.add_argument("--plots", choices=PLOT_SETS, default="summary",
                    help="summary (default: the pass rates, the sensitivity, the --worst-by metrics), "
                         "all (every metric that varies) or none")
    try:
        a = ap.parse_args(argv)
    except SystemExit as e:
        return 2 if e.code else 0

    def terminate(signum, frame):
        raise Terminated()

    previous = signal.signal(signal.SIGTERM, terminate)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # one line on stderr: numpy's and matplotlib's notes are not errors
            line = report(a)
    except BadInput as e:
        sys.stderr.write(f"{WHO}: {e}\n")
        return 2
    except (Terminated, KeyboardInterrupt):
        sys.stderr.write(f"{WHO}: interrupted; nothing written\n")
        return 2
    except Exception as e:  # a defect of this script: still one line, and nothing written
        where = traceback.extract_tb(e.__traceback__)[-1]
        sys.stderr.write(f"{WHO}: internal error: {type(e).__name__}: {e} "
                         f"({os.path.basename(where.filename)}:{where.lineno}); nothing written\n")
        return 2
    finally:
        signal.signal(signal.SIGTERM, previous)
    sys.stderr.write(line + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
