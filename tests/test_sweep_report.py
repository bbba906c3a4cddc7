"""The statistics and the output of scripts/sweep_report.py (`acuav sweep-report`).

References, per test:
  - Wilson interval: the closed form (p + z^2/2n +- z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n)
    with z = 1.959963984540054 (the 97.5 % point), written out here;
  - Spearman: +1 for any strictly increasing transform of x, -1 for a decreasing one, and the
    closed form 1 - 6 sum d^2 / (n (n^2 - 1)) on a small sample without ties;
  - quantiles: 1 ... 101 has the k-th percentile k + 1 (linear interpolation, type 7), and
    the textbook type-7 value on an uneven sample;
  - the report: a hand-made sweep whose pass counts, worst runs and correlations are known.
Run: /usr/bin/python3 tests/test_sweep_report.py (CTest: sweep_report_py).
"""
import contextlib
import io
import json
import math
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "scripts"))
import sweep_report as sr  # noqa: E402

Z975 = 1.959963984540054


def wilson_closed_form(k, n):
    p = k / n
    c = (p + Z975 ** 2 / (2 * n)) / (1 + Z975 ** 2 / n)
    h = Z975 * math.sqrt(p * (1 - p) / n + Z975 ** 2 / (4 * n * n)) / (1 + Z975 ** 2 / n)
    return c - h, c + h


class Statistics(unittest.TestCase):
    def test_wilson_equals_the_closed_form(self):
        for k, n in ((0, 10), (3, 10), (10, 10), (1, 200), (180, 200), (9500, 10000)):
            lo, hi = sr.wilson(k, n)
            elo, ehi = wilson_closed_form(k, n)
            self.assertAlmostEqual(lo, elo, delta=1e-12, msg=f"{k}/{n}")
            self.assertAlmostEqual(hi, ehi, delta=1e-12, msg=f"{k}/{n}")
        self.assertTrue(all(math.isnan(v) for v in sr.wilson(0, 0)))

    def test_spearman_of_monotone_transforms_is_plus_or_minus_one(self):
        x = [0.3, -1.2, 2.5, 0.01, 7.0, -3.3, 1.1, 0.5]
        self.assertAlmostEqual(sr.spearman(x, [math.exp(v) for v in x]), 1.0, places=14)
        self.assertAlmostEqual(sr.spearman(x, [v ** 3 + 5 for v in x]), 1.0, places=14)
        self.assertAlmostEqual(sr.spearman(x, [-math.atan(v) for v in x]), -1.0, places=14)
        self.assertTrue(math.isnan(sr.spearman(x, [2.0] * len(x))))  # a constant metric

    def test_spearman_equals_the_rank_difference_formula(self):
        x = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
        y = [2.0, 1.0, 4.0, 3.0, 6.0, 5.0]  # ranks differ by 1 everywhere: sum d^2 = 6
        n = len(x)
        self.assertAlmostEqual(sr.spearman(x, y), 1 - 6 * 6 / (n * (n * n - 1)), places=14)

    def test_quantiles_of_known_samples(self):
        q = sr.quantiles(list(range(1, 102)))
        self.assertEqual((q["p5"], q["p50"], q["p95"], q["max"]), (6.0, 51.0, 96.0, 101.0))
        # Type 7 on [10, 20, 40]: position p (n - 1) = 0.1 for p5 -> 10 + 0.1 * 10 = 11;
        # p95 -> position 1.9 -> 20 + 0.9 * 20 = 38.
        q = sr.quantiles([40.0, 10.0, 20.0])
        self.assertAlmostEqual(q["p5"], 11.0, places=12)
        self.assertAlmostEqual(q["p50"], 20.0, places=12)
        self.assertAlmostEqual(q["p95"], 38.0, places=12)
        self.assertTrue(math.isnan(sr.quantiles([])["max"]))


SWEEP = """# acuav-sweep/1 runs=6 scenario=mission digest=fnv1a64:0 t_end=scenario sample=plant.m1=uniform(0.9,1.1) runs=6 seed=1
run,plant.m1,status,reason,point_final,z_max,pass:point_final,pass_z_max,steps
0,0.95,ok,,0.002,0.001,true,true,100
1,1.05,ok,,0.012,0.002,false,true,110
2,0.91,ok,,0.001,0.003,true,true,90
3,1.09,failed,CVODE CV_TOO_MUCH_WORK at t = 3 s,,,false,false,5000
4,1.00,ok,,0.005,0.0061,true,false,105
5,1.02,ok,,0.0045,0.004,true,true,108
"""


class Report(unittest.TestCase):
    def run_report(self, text, *args):
        tmp = tempfile.TemporaryDirectory(prefix="acuav_sweep_report_")
        self.addCleanup(tmp.cleanup)
        d = tmp.name
        path = os.path.join(d, "sweep.csv")
        with open(path, "w") as f:
            f.write(text)
        err = io.StringIO()
        with contextlib.redirect_stderr(err):
            rc = sr.main([path, "--out-dir", os.path.join(d, "rep"), *args])
        return rc, d, err.getvalue()

    def test_counts_worst_runs_and_files(self):
        rc, d, _ = self.run_report(SWEEP)
        self.assertEqual(rc, 0)
        rep = os.path.join(d, "rep")
        with open(os.path.join(rep, "report.json")) as f:
            res = json.load(f)
        t = res["targets"]
        self.assertEqual(t["pass:point_final"]["passed"], 4)
        self.assertEqual(t["pass_z_max"]["passed"], 4)
        self.assertEqual(t["status ok (the run completed)"]["passed"], 5)
        lo, hi = wilson_closed_form(4, 6)
        self.assertAlmostEqual(t["pass:point_final"]["wilson95"][0], lo, delta=1e-12)
        self.assertAlmostEqual(t["pass:point_final"]["wilson95"][1], hi, delta=1e-12)
        # The failed run has no metrics: left out and counted.
        self.assertEqual(res["metrics"]["point_final"]["n"], 5)
        self.assertEqual(res["metrics"]["point_final"]["missing"], 1)
        self.assertEqual(res["metrics"]["point_final"]["max"], 0.012)
        # Worst by the targets' metrics: the failed run first, then by value.
        self.assertEqual([w["run"] for w in res["worst"]["point_final"]], [3, 1, 4, 5, 0, 2])
        self.assertEqual([w["run"] for w in res["worst"]["z_max"]][:2], [3, 4])
        self.assertEqual(res["worst"]["point_final"][1]["parameters"], {"plant.m1": 1.05})
        self.assertEqual(res["worst"]["point_final"][1]["failed_targets"], ["pass:point_final"])
        self.assertEqual(res["sampled"], ["plant.m1"])
        # Ranks of point_final 2, 5, 1, 4, 3 against plant.m1 2, 5, 1, 3, 4 (run 3 left out):
        # sum d^2 = 2, rho = 1 - 6 * 2 / (5 * 24) = 0.9.
        self.assertAlmostEqual(res["spearman"]["point_final"]["plant.m1"], 0.9, places=12)
        with open(os.path.join(rep, "report.md")) as f:
            md = f.read()
        for heading in ("## Targets", "## Metrics", "## Sensitivity", "## The 6 worst runs by point_final", "## Plots"):
            self.assertIn(heading, md)
        for f in ("hist_point_final.png", "scatter_point_final.png", "hist_steps.png"):
            with open(os.path.join(rep, f), "rb") as png:
                self.assertEqual(png.read(8), b"\x89PNG\r\n\x1a\n", f)

    def test_metric_selection(self):
        rc, d, _ = self.run_report(SWEEP, "--metric", "steps", "--plots", "none")
        self.assertEqual(rc, 0)
        with open(os.path.join(d, "rep", "report.json")) as f:
            res = json.load(f)
        self.assertEqual(list(res["metrics"]), ["steps"])
        self.assertFalse(os.path.exists(os.path.join(d, "rep", "hist_steps.png")))

    def test_bad_input_exits_2_with_one_line(self):
        rc, _, err = self.run_report("run,status\n0,ok\n")
        self.assertEqual(rc, 2)
        self.assertIn("not an acuav sweep output", err)
        self.assertEqual(err.count("\n"), 1)
        rc, _, err = self.run_report(SWEEP.replace("0,0.95,ok", "0,heavy,ok"))
        self.assertEqual(rc, 2)
        self.assertIn("column 'plant.m1' holds 'heavy', not a number", err)
        rc, _, err = self.run_report(SWEEP, "--worst-by", "nope")
        self.assertEqual(rc, 2)
        self.assertIn("--worst-by 'nope': no such metric", err)
        rc, _, err = self.run_report(SWEEP, "--metric", "z_rms")
        self.assertEqual(rc, 2)
        self.assertIn("--metric 'z_rms': no such metric", err)
        rc, _, err = self.run_report(SWEEP.rstrip("\n") + ",7\n")
        self.assertEqual(rc, 2)
        self.assertIn("line 8: 10 fields, the header has 9", err)


if __name__ == "__main__":
    unittest.main()
