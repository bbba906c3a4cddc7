"""The statistics and the output of scripts/sweep_report.py (`acuav sweep-report`).

References, per test:
  - Wilson interval: the closed form (p + z^2/2n +- z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n)
    with z = 1.959963984540054 (the 97.5 % point), written out here;
  - Spearman: +1 for any strictly increasing transform of x, -1 for a decreasing one, and the
    closed form 1 - 6 sum d^2 / (n (n^2 - 1)) on a small sample without ties;
  - quantiles: 1 ... 101 has the k-th percentile k + 1 (linear interpolation, type 7), and
    the textbook type-7 value on an uneven sample;
  - the report: a hand-made sweep whose pass counts, worst runs and correlations are known;
  - the figures: the sets the script's documentation names (summary, all, none), a constant
    metric (one value by construction) without a figure;
  - the error paths, the script run as `acuav sweep-report` runs it (a child process of
    /usr/bin/python3): the contract of docs/cli.md, exit 2 and one line on stderr, and the
    output folder as it was (missing stays missing, an existing report.md intact, no temporary
    folder left).
Run: /usr/bin/python3 tests/test_sweep_report.py (CTest: sweep_report_py).
"""
import contextlib
import io
import json
import math
import os
import subprocess
import sys
import tempfile
import time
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
        for heading in ("## Targets", "## Metrics", "## Sensitivity", "## The 6 worst runs by point_final", "## Figures"):
            self.assertIn(heading, md)
        # The summary set: the pass rates, the sensitivity, hist_ and scatter_ of the --worst-by
        # metrics (here the targets' point_final and z_max), and not those of steps.
        self.assertEqual(sorted(f for f in os.listdir(rep) if f.endswith(".png")),
                         ["hist_point_final.png", "hist_z_max.png", "pass_rates.png",
                          "scatter_point_final.png", "scatter_z_max.png", "sensitivity.png"])
        for f in ("pass_rates.png", "sensitivity.png", "hist_point_final.png", "scatter_point_final.png"):
            with open(os.path.join(rep, f), "rb") as png:
                self.assertEqual(png.read(8), b"\x89PNG\r\n\x1a\n", f)
            self.assertIn(f"]({f})", md)
        self.assertIn("`--plots all` draws the figures of the other metrics that vary (1)", md)

    def test_a_constant_metric_says_constant_and_gets_no_figure(self):
        # tries is 1 in every run that produced it (the failed run 3 has none): constant by construction.
        text = SWEEP.replace(",steps\n", ",steps,tries\n")
        text = "\n".join(line + (",,"[:1] if line.startswith("3,") else ",1") if line[:1].isdigit() else line
                         for line in text.rstrip("\n").split("\n")) + "\n"
        rc, d, _ = self.run_report(text, "--plots", "all")
        self.assertEqual(rc, 0)
        rep = os.path.join(d, "rep")
        with open(os.path.join(rep, "report.md")) as f:
            md = f.read()
        self.assertIn("- tries: constant: 1 (1 missing)", md)
        self.assertNotIn("| tries |", md)  # neither in the quantiles nor in the sensitivity
        with open(os.path.join(rep, "report.json")) as f:
            res = json.load(f)
        self.assertEqual(res["metrics"]["tries"]["constant"], 1.0)
        self.assertIsNone(res["metrics"]["steps"]["constant"])
        # --plots all: every metric that varies, and no figure of the constant one.
        self.assertEqual(sorted(f for f in os.listdir(rep) if f.endswith(".png")),
                         ["hist_point_final.png", "hist_steps.png", "hist_z_max.png", "pass_rates.png",
                          "scatter_point_final.png", "scatter_steps.png", "scatter_z_max.png", "sensitivity.png"])
        self.assertNotIn("--plots all", md)

    def test_metric_selection(self):
        rc, d, _ = self.run_report(SWEEP, "--metric", "steps", "--plots", "none")
        self.assertEqual(rc, 0)
        with open(os.path.join(d, "rep", "report.json")) as f:
            res = json.load(f)
        self.assertEqual(list(res["metrics"]), ["steps"])
        self.assertEqual([f for f in os.listdir(os.path.join(d, "rep")) if f.endswith(".png")], [])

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


SCRIPT = os.path.join(HERE, "..", "scripts", "sweep_report.py")
PREVIOUS = "previous report\n"


class ErrorPaths(unittest.TestCase):
    """Each way the report can fail: exit 2, one line 'acuav: sweep-report: ...' holding the
    needle, nothing on stdout, and the output folder as it was."""

    def setUp(self):
        tmp = tempfile.TemporaryDirectory(prefix="acuav_sweep_report_err_")
        self.addCleanup(tmp.cleanup)
        self.d = tmp.name

    def write(self, name, data):
        path = os.path.join(self.d, name)
        with open(path, "wb") as f:
            f.write(data.encode() if isinstance(data, str) else data)
        return path

    def existing_out_dir(self, *folders):
        """An output folder that holds a previous report.md and the given subfolders."""
        out = os.path.join(self.d, "old")
        os.makedirs(out)
        for sub in folders:
            os.makedirs(os.path.join(out, sub))
        self.write(os.path.join("old", "report.md"), PREVIOUS)
        return out

    def fails(self, needle, csv_text=SWEEP, out=None, args=(), csv_path=None):
        csv_path = csv_path or self.write("sweep.csv", csv_text)
        out = os.path.join(self.d, "rep") if out is None else out
        before = sorted(os.listdir(out)) if os.path.isdir(out) else None
        was_file = os.path.isfile(out)
        r = subprocess.run([sys.executable, SCRIPT, csv_path, "--out-dir", out, *args],
                           capture_output=True, text=True, timeout=120)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertEqual(r.stdout, "")
        self.assertEqual(r.stderr.count("\n"), 1, r.stderr)
        self.assertTrue(r.stderr.startswith("acuav: sweep-report: "), r.stderr)
        self.assertIn(needle, r.stderr)
        if was_file:
            with open(out) as f:
                self.assertEqual(f.read(), PREVIOUS)
        elif before is None:
            self.assertFalse(os.path.lexists(out) and out, f"{out} was made")
        else:
            self.assertEqual(sorted(os.listdir(out)), before)
            if "report.md" in before:
                with open(os.path.join(out, "report.md")) as f:
                    self.assertEqual(f.read(), PREVIOUS)
        self.assertEqual([f for f in os.listdir(self.d) if ".tmp." in f], [])
        return r.stderr

    def test_a_run_number_that_is_not_a_whole_number(self):
        for bad in ("x2", "2.5", "-2", ""):
            self.fails(f"line 5: column 'run' holds '{bad}', not a run number",
                       SWEEP.replace("\n2,0.91,", f"\n{bad},0.91,"))

    def test_a_byte_that_is_not_utf8(self):
        self.fails("line 3, column 12: byte 0xff is not UTF-8", SWEEP.encode().replace(b"0,0.95,ok,,0.002", b"0,0.95,ok,,\xff0.002"))

    def test_report_json_a_folder_leaves_the_previous_report(self):
        self.fails("report.json' is a folder; nothing written", out=self.existing_out_dir("report.json"))

    def test_a_png_a_folder_leaves_the_previous_report(self):
        self.fails("hist_point_final.png' is a folder", out=self.existing_out_dir("hist_point_final.png"))

    def test_an_out_dir_under_a_regular_file(self):
        a_file = self.write("a_file", PREVIOUS)
        self.fails("a_file' is not a folder", out=os.path.join(a_file, "sub", "rep"))
        with open(a_file) as f:
            self.assertEqual(f.read(), PREVIOUS)

    def test_an_out_dir_that_is_a_regular_file(self):
        self.fails("exists and is not a folder", out=self.write("a_file", PREVIOUS))

    def test_the_input_as_an_output(self):
        out = self.existing_out_dir()
        self.fails("is the input", csv_path=self.write(os.path.join("old", "report.json"), SWEEP), out=out)

    def test_input_that_is_not_a_regular_file(self):
        self.fails("a folder", csv_path=self.d)
        self.fails("not a regular file", csv_path="/dev/zero")
        self.fails("No such file", csv_path=os.path.join(self.d, "none.csv"))

    def test_a_column_twice(self):
        self.fails("column 'z_max' appears twice", SWEEP.replace(",steps\n", ",z_max\n"))

    def test_a_parameter_that_is_not_finite(self):
        self.fails("parameter column 'plant.m1' holds 'nan', not a finite number", SWEEP.replace("2,0.91,", "2,nan,"))

    def test_a_metric_wider_than_a_double(self):
        text = SWEEP.replace("0,0.95,ok,,0.002", "0,0.95,ok,,-1.7e308").replace("1,1.05,ok,,0.012", "1,1.05,ok,,1.7e308")
        self.fails("column 'point_final' spans -1.7e+308 ... 1.7e+308", text)

    def test_bad_options(self):
        self.fails("--worst: expected a whole number >= 0, got -1", args=("--worst", "-1"))
        self.fails("argument --worst: invalid int value: 'abc'", args=("--worst", "abc"))
        self.fails("argument --plots: invalid choice: 'some'", args=("--plots", "some"))
        self.fails("--out-dir: expected a folder, got an empty path", out="")

    def test_sigterm_while_drawing_leaves_nothing(self):
        # 40 metrics that vary, --plots all: 81 figures, seconds of drawing; SIGTERM as soon as
        # the temporary folder exists.
        header = "run,p,status,reason," + ",".join(f"m{k}" for k in range(40))
        rows = [f"{i},{i},ok,," + ",".join(str((i * (k + 3)) % 17) for k in range(40)) for i in range(30)]
        csv_path = self.write("sweep.csv", "# acuav-sweep/1 runs=30\n" + header + "\n" + "\n".join(rows) + "\n")
        out = os.path.join(self.d, "rep")
        p = subprocess.Popen([sys.executable, SCRIPT, csv_path, "--out-dir", out, "--plots", "all"],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        tmp = os.path.join(self.d, f".rep.tmp.{p.pid}")
        for _ in range(6000):
            if os.path.isdir(tmp) or p.poll() is not None:
                break
            time.sleep(0.01)
        p.terminate()
        out_text, err = p.communicate(timeout=120)
        self.assertEqual(p.returncode, 2, err)
        self.assertEqual((out_text, err), ("", "acuav: sweep-report: interrupted; nothing written\n"))
        self.assertEqual(os.listdir(self.d), ["sweep.csv"])

    def test_a_failure_while_drawing_leaves_nothing(self):
        # The figures fail after the first one (a defect, simulated): one line, the temporary
        # folder and the parents it made removed, an existing report.md intact.
        real, count = sr.draw, []

        def draw_then_fail(*a):
            count.append(1)
            if len(count) > 1:
                raise RuntimeError("simulated")
            real(*a)

        sr.draw = draw_then_fail
        self.addCleanup(setattr, sr, "draw", real)
        csv_path = self.write("sweep.csv", SWEEP)
        for out in (os.path.join(self.d, "new", "parent", "rep"), self.existing_out_dir()):
            before = sorted(os.listdir(out)) if os.path.isdir(out) else None
            count.clear()
            err = io.StringIO()
            with contextlib.redirect_stderr(err):
                rc = sr.main([csv_path, "--out-dir", out])
            self.assertEqual(rc, 2)
            self.assertEqual(err.getvalue().count("\n"), 1, err.getvalue())
            self.assertIn("internal error: RuntimeError: simulated", err.getvalue())
            self.assertEqual(len(count), 2)
            if before is None:
                self.assertFalse(os.path.lexists(os.path.join(self.d, "new")))
            else:
                self.assertEqual(sorted(os.listdir(out)), before)
                with open(os.path.join(out, "report.md")) as f:
                    self.assertEqual(f.read(), PREVIOUS)


if __name__ == "__main__":
    unittest.main()
