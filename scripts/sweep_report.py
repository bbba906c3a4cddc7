#!/usr/bin/env python3
"""The report of an `acuav sweep` output (`acuav sweep-report sweep.csv --out-dir D` runs this).

Reads a sweep CSV (first line '# acuav-sweep/...', then the header and one row per run) and
writes into D:
  report.md          what a person reads: the sweep, the pass rate of every target with its
                     Wilson 95 % interval, the quantiles of every metric, the rank correlation
                     (Spearman) of every metric with every parameter, the worst runs with their
                     parameters, and the plots;
  report.json        the same numbers for programs;
  hist_<metric>.png  the histogram of each metric (--plots none: no PNGs);
  scatter_<metric>.png  the metric against each parameter, one panel per parameter.

The columns, by their place in the header (docs/cli.md, "acuav sweep"):
  run, PARAMETERS..., status, reason, then the results. A result column whose values are all
  true/false (or 1/0, pass/fail) and whose name is pass:X (what acuav sweep writes for the
  scenario's target on metric X), pass_X, X_pass, X_passed or all_passed is a target; every other numeric result column is a metric. `status` = ok is a target of its own.
Runs whose metric is empty or not finite (a failed run) are left out of that metric's numbers
and counted. The worst runs are those with the largest values of each metric of --worst-by
(default: the metrics of the targets, else the first metric); larger is worse.

Needs numpy, scipy and matplotlib: Debian's python3-numpy, python3-scipy, python3-matplotlib
for /usr/bin/python3. Exit status: 0 success, 2 bad input (one line on stderr).
"""
import argparse
import csv
import json
import math
import os
import re
import sys

PROG = "acuav sweep-report"

try:
    import numpy as np
    from scipy import stats as sps
except ImportError as e:  # pragma: no cover
    sys.stderr.write(f"{PROG}: needs numpy and scipy ({e}); run it with /usr/bin/python3 "
                     "(apt-get install python3-numpy python3-scipy python3-matplotlib)\n")
    sys.exit(2)

QUANTILES = (5, 50, 95)
TARGET_NAME = re.compile(r"^(pass:.+|pass_.+|.+_pass|.+_passed|all_passed)$")
TRUE_WORDS = {"1", "true", "pass", "passed", "yes"}
FALSE_WORDS = {"0", "false", "fail", "failed", "no"}


class BadInput(Exception):
    """Bad input: one line on stderr, exit 2."""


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
    ci = sps.binomtest(int(passed), int(n)).proportion_ci(confidence_level=confidence, method="wilson")
    return (float(ci.low), float(ci.high))


def spearman(x, y):
    """Spearman's rank correlation of x and y (scipy.stats.spearmanr; ties get mean ranks);
    nan when either is constant or fewer than 3 pairs."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    if x.size < 3 or np.all(x == x[0]) or np.all(y == y[0]):
        return math.nan
    return float(sps.spearmanr(x, y)[0])


# ---- reading the sweep -----------------------------------------------------------------------

class Sweep:
    """The columns of a sweep output, by role."""

    def __init__(self, path):
        try:
            with open(path, newline="") as f:
                first = f.readline().rstrip("\n")
                rows = list(csv.reader(f))
        except OSError as e:
            raise BadInput(f"cannot read '{path}': {e.strerror}")
        if not first.startswith("# acuav-sweep/"):
            raise BadInput(f"'{path}' is not an acuav sweep output (expected the first line '# acuav-sweep/...')")
        if not rows:
            raise BadInput(f"'{path}': no column header after the first line")
        self.first = first
        self.header = rows[0]
        self.rows = rows[1:]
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
        self.run = [int(v) for v in col["run"]]
        self.status = col["status"]
        self.reason = col.get("reason", [""] * len(self.rows))
        self.values = {}
        for p in self.params:
            self.values[p] = self._numbers(p, col[p], path, allow_empty=False)
        self.targets, self.metrics = {}, []
        for name in self.header[s + 1:]:
            if name == "reason":
                continue
            words = {v.strip().lower() for v in col[name]}
            if TARGET_NAME.match(name) and words <= TRUE_WORDS | FALSE_WORDS:
                self.targets[name] = [v.strip().lower() in TRUE_WORDS for v in col[name]]
            else:
                try:
                    self.values[name] = self._numbers(name, col[name], path, allow_empty=True)
                    self.metrics.append(name)
                except BadInput:
                    pass  # a text column: neither a metric nor a target

    @staticmethod
    def _numbers(name, texts, path, allow_empty):
        out = []
        for t in texts:
            t = t.strip()
            if t == "" and allow_empty:
                out.append(math.nan)
                continue
            try:
                out.append(float(t))
            except ValueError:
                raise BadInput(f"'{path}': column '{name}' holds '{t}', not a number")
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
        out["metrics"][m] = {"n": int(finite.sum()), "missing": int((~finite).sum()), **quantiles(v[finite])}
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
    return out


def plots(sweep, res, out_dir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    files = {}
    for m in sweep.metrics:
        v = sweep.values[m]
        v = v[np.isfinite(v)]
        if v.size == 0:
            continue
        fig, ax = plt.subplots(figsize=(5.5, 3.6))
        ax.hist(v, bins=min(50, max(10, int(math.sqrt(v.size)))), color="#4477aa", edgecolor="white", linewidth=0.4)
        q = res["metrics"][m]
        for key, style in (("p5", ":"), ("p50", "--"), ("p95", ":")):
            ax.axvline(q[key], color="k", linestyle=style, linewidth=0.8)
        ax.set_xlabel(m)
        ax.set_ylabel("runs")
        ax.set_title(f"{m}: 5 / 50 / 95 % dotted, dashed, dotted", fontsize=9)
        fig.tight_layout()
        h = f"hist_{slug(m)}.png"
        fig.savefig(os.path.join(out_dir, h), dpi=110)
        plt.close(fig)
        files.setdefault(m, {})["hist"] = h
        params = res["varying"]
        if not params:
            continue
        cols = min(3, len(params))
        rows = (len(params) + cols - 1) // cols
        fig, axes = plt.subplots(rows, cols, figsize=(4.0 * cols, 3.2 * rows), squeeze=False)
        vm = sweep.values[m]
        ok = np.isfinite(vm)
        for k, p in enumerate(params):
            ax = axes[k // cols][k % cols]
            ax.scatter(sweep.values[p][ok], vm[ok], s=6, alpha=0.6, color="#4477aa", linewidths=0)
            ax.set_xlabel(p, fontsize=8)
            ax.set_ylabel(m, fontsize=8)
            ax.set_title(f"Spearman {fmt(res['spearman'][m][p], 2)}", fontsize=8)
            ax.tick_params(labelsize=7)
        for k in range(len(params), rows * cols):
            axes[k // cols][k % cols].set_visible(False)
        fig.tight_layout()
        s = f"scatter_{slug(m)}.png"
        fig.savefig(os.path.join(out_dir, s), dpi=110)
        plt.close(fig)
        files[m]["scatter"] = s
    return files


def markdown(sweep, res, files, csv_name):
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
    L.append("| metric | runs | 5 % | 50 % | 95 % | max |")
    L.append("|---|---:|---:|---:|---:|---:|")
    for m, q in res["metrics"].items():
        miss = f" ({q['missing']} missing)" if q["missing"] else ""
        L.append(f"| {m} | {q['n']}{miss} | {fmt(q['p5'])} | {fmt(q['p50'])} | {fmt(q['p95'])} | {fmt(q['max'])} |")
    L.append("")
    if res["varying"]:
        L.append("## Sensitivity\n")
        L.append("Spearman's rank correlation of each metric with each parameter: +1 the metric "
                 "grows with the parameter, -1 it falls, 0 no monotone relation. With n runs, "
                 f"|rho| below about 2/sqrt(n) = {2 / math.sqrt(res['runs']):.2f} is noise.\n")
        L.append("| metric | " + " | ".join(f"`{p}`" for p in res["varying"]) + " |")
        L.append("|---|" + "---:|" * len(res["varying"]))
        for m in sweep.metrics:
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
    if files:
        L.append("## Plots\n")
        for m, f in files.items():
            L.append(f"### {m}\n")
            L.append(f"![histogram of {m}]({f['hist']})")
            if "scatter" in f:
                L.append(f"![{m} against the parameters]({f['scatter']})")
            L.append("")
    return "\n".join(L) + "\n"


def nan_to_none(x):
    if isinstance(x, float) and math.isnan(x):
        return None
    if isinstance(x, dict):
        return {k: nan_to_none(v) for k, v in x.items()}
    if isinstance(x, list):
        return [nan_to_none(v) for v in x]
    return x


class OneLineParser(argparse.ArgumentParser):
    """argparse with errors on one line (the CLI's contract), exit 2."""

    def error(self, message):
        self.exit(2, f"{PROG}: {message} (see --help)\n")


def main(argv=None):
    ap = OneLineParser(prog=PROG, description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv", help="the output of acuav sweep (or sweep-merge)")
    ap.add_argument("--out-dir", required=True, help="folder for report.md, report.json and the PNGs (created)")
    ap.add_argument("--worst", type=int, default=10, help="how many worst runs to list (default 10)")
    ap.add_argument("--worst-by", action="append", default=[], metavar="METRIC",
                    help="list the worst runs by this metric (repeatable; default: the targets' metrics)")
    ap.add_argument("--metric", action="append", default=[], metavar="METRIC",
                    help="report only these metrics (repeatable; default: every metric column)")
    ap.add_argument("--plots", choices=("all", "none"), default="all", help="write the PNGs (default all)")
    try:
        a = ap.parse_args(argv)
    except SystemExit as e:
        return 2 if e.code else 0
    try:
        if a.worst < 0:
            raise BadInput(f"--worst: expected a whole number >= 0, got {a.worst}")
        sweep = Sweep(a.csv)
        for m in a.metric:
            if m not in sweep.metrics:
                raise BadInput(f"--metric '{m}': no such metric (metrics: {', '.join(sweep.metrics)})")
        if a.metric:
            sweep.metrics = list(dict.fromkeys(a.metric))
        res = analyse(sweep, a.worst, a.worst_by)
        try:
            os.makedirs(a.out_dir, exist_ok=True)
        except OSError as e:
            raise BadInput(f"--out-dir '{a.out_dir}': {e.strerror}")
        files = plots(sweep, res, a.out_dir) if a.plots == "all" else {}
        with open(os.path.join(a.out_dir, "report.md"), "w") as f:
            f.write(markdown(sweep, res, files, os.path.basename(a.csv)))
        with open(os.path.join(a.out_dir, "report.json"), "w") as f:
            json.dump(nan_to_none(res), f, indent=1)
    except BadInput as e:
        sys.stderr.write(f"{PROG}: {e}\n")
        return 2
    n_t = len(res["targets"])
    sys.stderr.write(f"{PROG}: {res['runs']} runs, {len(sweep.metrics)} metrics, {n_t} targets, "
                     f"{len(sweep.params)} parameters -> {os.path.join(a.out_dir, 'report.md')}\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
