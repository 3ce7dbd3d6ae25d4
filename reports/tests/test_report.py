"""nurbs-report on saved inputs (inputs/README.md says how each was made)."""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
INPUTS = os.path.join(HERE, "inputs")
REPORT = os.environ.get("NURBS_REPORT", os.path.join(HERE, "..", "nurbs-report"))


def read(path):
    with open(path) as f:
        return f.read()


def write_json(path, doc):
    with open(path, "w") as f:
        json.dump(doc, f)
    return path


def run(*args):
    return subprocess.run(["/usr/bin/python3", REPORT, *args], capture_output=True, text=True)


class ReportTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.out = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def test_verify_report_has_tables_and_the_paper_figures(self):
        r = run("--verify", os.path.join(INPUTS, "verify-paper.json"), "--out", self.out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(r.stdout.strip(), os.path.join(os.path.abspath(self.out), "index.html"))
        md = read(os.path.join(self.out, "summary.md"))
        runs = json.loads(read(os.path.join(INPUTS, "verify-paper.json")))["runs"]
        # The accuracy table shows the numbers of the JSON, in um.
        for run_ in runs:
            self.assertIn(f"{run_['chord_error_max_mm'] * 1e3:.4f}", md)
            self.assertIn(f"{run_['feed_fluctuation_max']:.3e}", md)
        # Kinematics: the tangential acceleration of each run, as nurbs-verify measured it.
        for run_ in runs:
            self.assertIn(f"{run_['accel_max_mm_s2']:.0f}", md)
        # Both runs exceed 1 um somewhere: both are flagged (bold in Markdown).
        self.assertIn("2 of 2 runs exceed their chord tolerance", md)
        for fig in ("fig2-paper-table1.png", "fig3-paper-table1.png", "fig4-paper-table1.png",
                    "fig5-paper-table1-chord-limited-200.png"):
            self.assertTrue(os.path.getsize(os.path.join(self.out, fig)) > 10000, fig)
        page = read(os.path.join(self.out, "index.html"))
        self.assertEqual(page.count("data:image/png;base64,"), 4)  # self-contained
        self.assertIn('<td class="over">', page)  # the cells over tolerance are marked
        self.assertIn("AMD EPYC", page)  # context of the run

    def test_a_certified_figure_shows_the_digits_its_enclosure_decides_and_is_marked(self):
        doc = json.loads(read(os.path.join(INPUTS, "verify-paper.json")))
        run_ = doc["runs"][0]
        run_.update(reference_tier="certified", chord_error_max_mm=1.7678039770764e-3,
                    chord_error_max_mm_lo=1.767803976615823e-3, chord_error_max_mm_hi=1.7678039770764e-3,
                    eval_error_max_mm=1.23e-13, eval_error_max_mm_lo=4.56e-14, eval_error_max_mm_hi=1.23e-13,
                    steps_undecided=2, steps_by_wide=3, steps_by_fallback=7)
        doc["runs"][1].update(reference_tier="mp50")
        r = run("--verify", write_json(os.path.join(self.out, "certified.json"), doc), "--out", self.out)
        self.assertEqual(r.returncode, 0, r.stderr)
        md = read(os.path.join(self.out, "summary.md"))
        # Both ends round to 1.767803977 um at 10 digits and differ at 11: ten digits, marked.
        self.assertIn("1.767803977\u2020", md)
        self.assertNotIn("1.7678039771", md)
        self.assertIn("certified (2 undecided, 3 in wide intervals, 7 by mp50)", md)
        self.assertIn("| [4.56e-11, 1.23e-10] |", md)  # an evaluation error no digit of which is decided
        self.assertIn(f"{doc['runs'][1]['chord_error_max_mm'] * 1e3:.4f}", md)  # mp50: as before, unmarked
        self.assertIn("the digits the certified reference's enclosure decides", md)

    def test_lookahead_motion_table_and_figure_beside_chord_limited(self):
        src = os.path.join(INPUTS, "verify-lookahead.json")
        r = run("--verify", src, "--out", self.out)
        self.assertEqual(r.returncode, 0, r.stderr)
        md = read(os.path.join(self.out, "summary.md"))
        la = next(x for x in json.loads(read(src))["runs"] if x["variant"] == "lookahead")
        self.assertIn("## Motion (lookahead)", md)
        row = next(line for line in md.splitlines() if line.startswith("| paper-table1 | 100 | 2000 | 50000"))
        self.assertIn(f"| {la['duration_s']:.3f} | {la['time_bound_s']:.3f} | {100 * la['time_over_bound']:+.1f} % | "
                      f"{la['time_bound_jerk_s']:.3f} | {100 * la['time_over_jerk_bound']:+.1f} % |", row)
        # The figure's acceleration comes from the trace's arcs as nurbs-verify's does: the
        # largest |a| of the lookahead column equals the JSON's accel_max_mm_s2.
        sys.path.insert(0, os.path.dirname(os.path.realpath(REPORT)))
        from nurbs_report.figures import motion_of
        from nurbs_report.inputs import trace_of
        la["_source"] = src
        m = motion_of(la, trace_of(la))
        self.assertAlmostEqual(max(abs(m["a"])) / la["accel_max_mm_s2"], 1.0, places=6)
        self.assertLessEqual(max(abs(m["j"])), 1.05 * la["motion_limits"]["jerk_mm_s3"])
        self.assertTrue(os.path.getsize(os.path.join(self.out, "motion-paper-table1-100.png")) > 20000)

    def test_toolpath_totals_come_from_the_paths_of_the_json(self):
        src = os.path.join(INPUTS, "verify-toolpath.json")
        r = run("--verify", src, "--out", self.out)
        self.assertEqual(r.returncode, 0, r.stderr)
        md = read(os.path.join(self.out, "summary.md"))
        doc = json.loads(read(src))
        self.assertIn("## Toolpaths", md)
        rows = [line for line in md.splitlines() if line.startswith("| two-lobes-g52.ngc |")]
        self.assertEqual(len(rows), len(doc["paths"]))
        for p, row in zip(doc["paths"], rows):
            cells = [c.strip() for c in row.strip("|").split("|")]
            self.assertEqual(cells[4], str(p["segments"]))
            self.assertEqual(cells[5], str(p["steps"]))
            self.assertEqual(cells[7], f"{p['chord_error_max_mm'] * 1e3:.4f}")
            # Steps over the tolerance: bold when any (the 300 mm/s path has some).
            self.assertEqual(cells[9], f"**{p['steps_over_tol']}**" if p["steps_over_tol"] else "0")
        # The totals are the segments': steps summed, the worst chord the segments' worst.
        for p in doc["paths"]:
            segs = [x for x in doc["runs"] if x["feed_mm_s"] == p["feed_mm_s"]]
            self.assertEqual(p["steps"], sum(x["steps"] for x in segs))
            self.assertEqual(p["chord_error_max_mm"], max(x["chord_error_max_mm"] for x in segs))

    def test_a_recorded_stream_shows_beside_the_variants_with_its_contour_error_along_the_arc(self):
        src = os.path.join(INPUTS, "verify-recorded.json")
        r = run("--verify", src, os.path.join(INPUTS, "verify-paper.json"), "--out", self.out)
        self.assertEqual(r.returncode, 0, r.stderr)
        md = read(os.path.join(self.out, "summary.md"))
        rec = json.loads(read(src))["runs"][0]
        row = next(line for line in md.splitlines() if line.startswith("| paper-table1 | recorded |"))
        self.assertIn(f"{rec['chord_error_max_mm'] * 1e3:.4f}", row)  # over 1 um: bold
        self.assertIn(f"| {rec['contour_error_max_mm'] * 1e3:.4g} |", row)  # the max contour column
        self.assertTrue(any(line.startswith("| paper-table1 | chord-limited |") for line in md.splitlines()))
        fig = os.path.join(self.out, "fig5-paper-table1-recorded-100.png")
        self.assertTrue(os.path.getsize(fig) > 20000)
        self.assertIn("chord error, contour error and feed, recorded (own100-stream.csv)", read(os.path.join(
            self.out, "index.html")))
        # The motion figure puts it beside the suite's chord-limited on the same curve and feed.
        self.assertIn("feed, acceleration and jerk against time, recorded at 100 mm/s", read(os.path.join(
            self.out, "index.html")))
        self.assertTrue(os.path.getsize(os.path.join(self.out, "motion-paper-table1-100-recorded.png")) > 20000)
        # Its steps are the trace's rows that carry measures: the first sample has none.
        sys.path.insert(0, os.path.dirname(os.path.realpath(REPORT)))
        from nurbs_report.inputs import trace_of
        rec["_source"] = src
        tr = trace_of(rec)
        self.assertEqual(len(tr["arc"]), rec["steps"])
        self.assertAlmostEqual(max(tr["contour_um"]), rec["contour_error_max_mm"] * 1e3, places=9)

    def test_a_plugin_run_is_named_by_its_digest(self):
        doc = json.loads(read(os.path.join(INPUTS, "verify-paper.json")))
        doc["runs"][1]["variant"] = "c-taylor2"
        doc["runs"][1]["plugin"] = {"file": "/opt/p/libc_taylor2.so", "name": "c-taylor2", "sha256": "ab" * 32,
                                    "step_allocations": 7, "message_count": 3, "printed_lines": 91,
                                    "messages": [{"period": 50, "text": "no tangent at u = 0.25"}],
                                    "printed": ["debug: period 0"]}
        doc["runs"].append(json.loads(json.dumps(doc["runs"][0])))
        doc["runs"][-1]["variant"] = "older"
        doc["runs"][-1]["plugin"] = {"file": "/opt/p/libold.so", "name": "older", "sha256": "cd" * 32}
        for r in doc["runs"]:  # the saved traces and geometry stay where they are
            for key in ("trace_file", "geometry_file", "curve_file"):
                if key in r:
                    r[key] = os.path.join(INPUTS, os.path.basename(r[key]))
        src = os.path.join(self.out, "plugin.json")
        with open(src, "w") as f:
            json.dump(doc, f)
        r = run("--verify", src, "--out", os.path.join(self.out, "report"))
        self.assertEqual(r.returncode, 0, r.stderr)
        md = read(os.path.join(self.out, "report", "summary.md"))
        self.assertIn("## Plug-ins", md)
        steps = doc["runs"][1]["steps"]
        self.assertIn(f"| c-taylor2 | /opt/p/libc_taylor2.so | {'ab' * 32} | 7 in {steps} periods | 3 | 91 |", md)
        self.assertIn(f"| older | /opt/p/libold.so | {'cd' * 32} | not counted | 0 | 0 |", md)  # before the count
        self.assertIn("## Plug-in messages", md)
        self.assertIn("| 50 | message | no tangent at u = 0.25 |", md)
        self.assertIn("| stdout | debug: period 0 |", md)
        self.assertTrue(any(line.startswith("| paper-table1 | c-taylor2 |") for line in md.splitlines()))

    def test_a_real_time_loop_has_its_table_and_histograms(self):
        real = os.path.join(INPUTS, "cyclic-chord-limited.json")
        normal = os.path.join(INPUTS, "cyclic-batched-not-realtime.json")
        r = run("--cyclic", real, normal, "--out", self.out)
        self.assertEqual(r.returncode, 0, r.stderr)
        md = read(os.path.join(self.out, "summary.md"))
        self.assertIn("## Real-time loop (nurbs-cyclic)", md)
        d = json.loads(read(real))
        row = next(line for line in md.splitlines() if line.startswith("| chord-limited | paper-table1 |"))
        self.assertIn(f"| {d['latency_ns']['max'] / 1e3:.3f} |", row)  # µs, from the JSON's ns
        self.assertIn("| SCHED_FIFO 80, CPU 1 |", row)
        # cyclictest's figures and the shares, the last three columns
        ct = d["cyclictest"]
        self.assertTrue(row.endswith(f"| {ct['p99_us']:g} | {d['interpolator_share_ns'] / 1e3:.3f} | "
                                     f"{d['interpolator_share_p99_ns'] / 1e3:.3f} |"), row)
        batched = next(line for line in md.splitlines() if line.startswith("| batched x8 |"))
        self.assertIn("(not real-time)", batched)
        figures = sorted(f for f in os.listdir(self.out) if f.startswith("cyclic-"))
        self.assertEqual(len(figures), 2, figures)
        self.assertIn("not real-time", md)

    def test_page_renders_in_headless_chromium(self):
        """The HTML as a person sees it: screenshot in Debian's Chromium; figures drawn, no console output."""
        chromium = shutil.which("chromium")
        self.assertIsNotNone(chromium, "chromium is not installed (ci/install-deps installs it)")
        r = run("--verify", os.path.join(INPUTS, "verify-paper.json"),
                "--bench", os.path.join(INPUTS, "bench-base.json"),
                "--out", self.out)
        self.assertEqual(r.returncode, 0, r.stderr)
        shot = os.path.join(self.out, "shot.png")
        profile = os.path.join(self.out, "profile")
        c = subprocess.run([chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                            "--no-first-run", "--disable-component-update", "--disable-sync",
                            f"--user-data-dir={profile}",
                            "--enable-logging=stderr", "--v=0", "--window-size=1200,3000", f"--screenshot={shot}",
                            "file://" + os.path.join(os.path.abspath(self.out), "index.html")],
                           capture_output=True, text=True, timeout=120)
        self.assertEqual(c.returncode, 0, c.stderr[-2000:])
        console = [l for l in c.stderr.splitlines() if "CONSOLE(" in l]
        self.assertEqual(console, [], "console messages: " + "\n".join(console))
        import matplotlib.image
        img = matplotlib.image.imread(shot)[:, :, :3]
        colourful = (img.max(axis=2) - img.min(axis=2)) > 0.3  # plot lines and markers, not text or white
        self.assertGreater(int(colourful.sum()), 5000, "the figures did not render")
        # A page whose images are broken shows only text: the same check must fail there.
        broken = os.path.join(self.out, "broken.html")
        with open(broken, "w") as f:
            page = read(os.path.join(self.out, "index.html"))
            f.write(re.sub(r'src="data:image/png;base64,[^"]*"', 'src="missing.png"', page))
        shot2 = os.path.join(self.out, "shot2.png")
        subprocess.run([chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                        "--no-first-run", f"--user-data-dir={profile}", "--window-size=1200,3000",
                        f"--screenshot={shot2}",
                        "file://" + broken], capture_output=True, timeout=120)
        img2 = matplotlib.image.imread(shot2)[:, :, :3]
        self.assertLess(int(((img2.max(axis=2) - img2.min(axis=2)) > 0.3).sum()), int(colourful.sum()) // 4)

    def test_extra_traces_are_plotted(self):
        trace = os.path.join(INPUTS, "trace-paper-table1-taylor2-f200-T0.001-double.csv")
        r = run("--verify", os.path.join(INPUTS, "verify-paper.json"),
                "--trace", trace, os.path.join(INPUTS, "geometry.csv"),
                "--out", self.out)
        self.assertEqual(r.returncode, 2)  # geometry.csv is no trace
        self.assertIn("geometry.csv: not a nurbs-verify trace", r.stderr)
        copy = os.path.join(self.out, "other.csv")
        with open(copy, "w") as f:
            f.write(read(trace))
        r = run("--verify", os.path.join(INPUTS, "verify-paper.json"), "--trace", copy, "--out", self.out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(os.path.isfile(os.path.join(self.out, "traces.png")))

    def test_timing_table_ratios_come_from_the_bench_json(self):
        r = run("--bench", os.path.join(INPUTS, "bench-base.json"), "--out", self.out)
        self.assertEqual(r.returncode, 0, r.stderr)
        md = read(os.path.join(self.out, "summary.md"))
        doc = json.loads(read(os.path.join(INPUTS, "bench-base.json")))
        per = {}
        for b in doc["benchmarks"]:
            if b.get("run_type") == "iteration":
                per.setdefault(b["name"].replace("/manual_time", ""), []).append(b["ns_per_period"])
        med = lambda v: sorted(v)[len(v) // 2] if len(v) % 2 else sum(sorted(v)[len(v) // 2 - 1:len(v) // 2 + 1]) / 2
        ours = med(per["period/chord-limited/double/paper-table1/warm"])
        occt = med(per["peer/occt-adaptor/period/paper-table1"])
        self.assertIn(f"occt-adaptor {occt / ours:.2f}x", md)

    def test_targets_table_puts_an_emulated_aarch64_run_beside_x86_and_labels_it(self):
        x86, arm = os.path.join(INPUTS, "bench-base.json"), os.path.join(INPUTS, "bench-aarch64-qemu.json")
        r = run("--bench", x86, arm, "--out", self.out)
        self.assertEqual(r.returncode, 0, r.stderr)
        md = read(os.path.join(self.out, "summary.md"))
        section = md.split("## Targets", 1)[1]
        header = section.strip().splitlines()[0]
        self.assertIn("x86_64", header)
        self.assertIn("aarch64", header)
        self.assertIn("aarch64 (emulated on", header)
        self.assertIn("not hardware figures", section)
        self.assertIn("emulated: not a hardware figure", md)  # its own timing table says so too

        def median_ns(path, name):
            vals = sorted(b["ns_per_period"] for b in json.loads(read(path))["benchmarks"]
                          if b.get("run_type") == "iteration" and b["name"].replace("/manual_time", "") == name)
            n = len(vals)
            return vals[n // 2] if n % 2 else (vals[n // 2 - 1] + vals[n // 2]) / 2

        name = "period/chord-limited/double/paper-table1/warm"
        row = next(l for l in section.splitlines() if l.startswith(f"| {name} |"))
        cells = [c.strip() for c in row.strip("|").split("|")]
        a, b = median_ns(x86, name), median_ns(arm, name)
        self.assertEqual(cells[1:], [f"{a:.1f}", f"{b:.1f}", f"{b / a:.2f}"])
        # A batched channel exists only on the aarch64 side here (NEON): no ratio, no crash.
        self.assertTrue(any(l.startswith("| batched/NEON") for l in section.splitlines()))

    def test_comparison_flags_the_planted_regression_and_gates_ci(self):
        args = ["--baseline", os.path.join(INPUTS, "bench-base.json"),
                "--bench", os.path.join(INPUTS, "bench-contender.json"), "--out", self.out]
        r = run(*args)
        self.assertEqual(r.returncode, 0, r.stderr)  # no gate asked
        md = read(os.path.join(self.out, "summary.md"))
        row = next(l for l in md.splitlines() if l.startswith("| period/taylor2/double/paper-table1/warm"))
        self.assertIn("+30.0%", row)
        p = float(row.split("|")[5])
        self.assertLess(p, 0.05)  # four repetitions each, all slower: U-test significant
        unchanged = next(l for l in md.splitlines() if l.startswith("| period/chord-limited/double/paper-table1/warm"))
        self.assertIn("+0.0%", unchanged)
        gated = run(*args, "--fail-on-regression", "10")
        self.assertEqual(gated.returncode, 1)
        self.assertIn("regression period/taylor2/double/paper-table1/warm", gated.stderr)
        self.assertEqual(run(*args, "--fail-on-regression", "50").returncode, 0)

    def test_bad_input_is_one_line_and_exit_2(self):
        for args, text in ((["--verify", "/nonexistent.json"], "/nonexistent.json: no such file"),
                           (["--verify", os.path.join(INPUTS, "README.md")], "not readable JSON"),
                           ([], "nothing to report")):
            r = run(*args, "--out", self.out)
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
            self.assertIn(text, r.stderr)

    def test_the_same_run_in_two_inputs_is_one_row_and_runs_that_differ_keep_their_figures(self):
        doc = json.loads(read(os.path.join(INPUTS, "verify-paper.json")))
        twin = write_json(os.path.join(self.out, "twin.json"), doc)  # its files are verify-paper.json's
        for r in doc["runs"]:  # the saved traces and geometry stay where they are
            for key in ("trace_file", "geometry_file"):
                r[key] = os.path.join(INPUTS, os.path.basename(r[key]))
        doc["runs"][1]["chord_error_max_mm"] *= 1.5  # the same settings, measured otherwise
        differs = write_json(os.path.join(self.out, "differs.json"), doc)
        out = os.path.join(self.out, "report")
        r = run("--verify", os.path.join(INPUTS, "verify-paper.json"), twin, differs, "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertNotIn("replaced", r.stderr)  # a new folder: nothing of it existed
        rows = [line for line in read(os.path.join(out, "summary.md")).splitlines()  # the Accuracy table's
                if line.startswith("| paper-table1 |") and line.endswith(".json |")]
        self.assertEqual(len(rows), 3, rows)  # taylor2 once, chord-limited as measured twice
        self.assertEqual(sum("verify-paper.json, twin.json, differs.json" in row for row in rows), 1, rows)
        self.assertEqual(sum("verify-paper.json, twin.json |" in row for row in rows), 1, rows)
        figures = sorted(n for n in os.listdir(out) if n.startswith("fig5-"))
        self.assertEqual(figures, ["fig5-paper-table1-chord-limited-200-differs.png",
                                   "fig5-paper-table1-chord-limited-200.png"])
        self.assertIn("[differs.json]", read(os.path.join(out, "index.html")))


class HostileInputTest(unittest.TestCase):
    """Every bad input is one line on stderr and exit 2, never a traceback."""

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.tmp.cleanup()

    def write(self, name, doc):
        path = os.path.join(self.tmp.name, name)
        with open(path, "w") as f:
            f.write(doc if isinstance(doc, str) else json.dumps(doc))
        return path

    def expect_bad(self, args, part):
        r = run(*args)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertEqual(r.stderr.count("\n"), 1, r.stderr)
        self.assertNotIn("Traceback", r.stderr)
        self.assertIn(part, r.stderr)

    def test_nulls_wrong_types_deep_nesting_and_a_file_as_out(self):
        doc = json.loads(read(os.path.join(INPUTS, "verify-paper.json")))
        out = os.path.join(self.tmp.name, "out")
        doc["runs"][1]["chord_error_max_mm"] = None  # what nurbs-verify writes for a NaN
        self.expect_bad(["--verify", self.write("null.json", doc), "--out", out],
                        "run 1: 'chord_error_max_mm' is null, not a finite number (a failed run")
        doc["runs"][1]["chord_error_max_mm"] = "1.3"
        self.expect_bad(["--verify", self.write("string.json", doc), "--out", out], "is '1.3', not a finite number")
        self.expect_bad(["--verify", self.write("deep.json", "[" * 100000 + "]" * 100000), "--out", out],
                        "deep.json:")
        self.expect_bad(["--verify", os.path.join(INPUTS, "verify-paper.json"), "--out",
                         self.write("a-file", "x")], "--out: ")

    def test_hostile_cyclic_plugin_recorded_and_bench_results_are_one_line(self):
        out = os.path.join(self.tmp.name, "out")
        cyclic = json.loads(read(os.path.join(INPUTS, "cyclic-chord-limited.json")))
        verify = json.loads(read(os.path.join(INPUTS, "verify-paper.json")))
        lookahead = json.loads(read(os.path.join(INPUTS, "verify-lookahead.json")))
        bench = json.loads(read(os.path.join(INPUTS, "bench-base.json")))

        def changed(doc, change):
            d = json.loads(json.dumps(doc))
            change(d)
            return d
        cases = [
            ("--cyclic", [cyclic], "cyclic-list.json: "),  # a top-level list is no result: nothing to report
            ("--cyclic", changed(cyclic, lambda d: d.update(latency_ns={})), "'latency_ns.max' is null"),
            ("--cyclic", changed(cyclic, lambda d: d["total_ns"].update(max=None)), "'total_ns.max' is null"),
            ("--cyclic", changed(cyclic, lambda d: d["total_ns"].update(max="9")), "'total_ns.max' is '9'"),
            ("--cyclic", changed(cyclic, lambda d: d["total_ns"].update(max=float("nan"))),
             "'total_ns.max' is not a finite number (nurbs-cyclic writes none)"),
            ("--cyclic", changed(cyclic, lambda d: d["histogram_us"].update(total=[0] * 100_001)),
             "'histogram_us.total' is '100001 bins', not a list of at most 100000 bins"),
            ("--cyclic", changed(cyclic, lambda d: d.update(load=[1])), "'load' is [1], not an object or null"),
            ("--verify", changed(lookahead, lambda d: [r.update(motion_limits=[1, 2]) for r in d["runs"]]),
             "verify-hostile.json: run 1: TypeError"),
            ("--verify", changed(verify, lambda d: d["runs"][0].update(steps_over_tol=1.5)),
             "run 0: 'steps_over_tol' is 1.5, not a whole number or null"),
            ("--verify", changed(verify, lambda d: d["runs"][0].update(chord_tol_mm="0.001")),
             "run 0: 'chord_tol_mm' is '0.001', not a finite number or null"),
            ("--verify", changed(verify, lambda d: d["runs"][0].update(chord_error_max_mm_lo="0",
                                                                       chord_error_max_mm_hi=1)),
             "run 0: 'chord_error_max_mm_lo' is '0', not a finite number"),
            ("--verify", changed(verify, lambda d: d["runs"][0].update(arc_length_mm_lo=2.0, arc_length_mm_hi=1.0)),
             "run 0: 'arc_length_mm_lo' 2.0 is above 'arc_length_mm_hi' 1.0"),
            ("--verify", changed(verify, lambda d: d["runs"][0].update(steps_undecided=-1)),
             "run 0: 'steps_undecided' is -1, not a whole number or null"),
            ("--verify", changed(verify, lambda d: d["runs"][0].update(reference_tier="mp25")),
             "run 0: 'reference_tier' is 'mp25', not certified or mp50"),
            ("--verify", changed(verify, lambda d: d["runs"][0].update(plugin={"sha256": "x", "messages": 3})),
             "run 0: TypeError"),
            ("--bench", changed(bench, lambda d: d["benchmarks"][0].update(name="period/a/b/warm")),
             "benchmark 0: 'period/a/b/warm' is not period/VARIANT/SCALAR/CURVE/warm"),
            ("--bench", changed(bench, lambda d: d["benchmarks"][0].update(p99_ns="fast")),
             "'p99_ns' is 'fast', not a finite number"),
            ("--bench", changed(bench, lambda d: d.update(benchmarks={})), "'benchmarks' is not a list of objects"),
        ]
        for option, doc, part in cases:
            name = "cyclic-list.json" if isinstance(doc, list) else f"{option[2:]}-hostile.json"
            with self.subTest(part=part):
                self.expect_bad([option, self.write(name, doc), "--out", out], part)

    def test_a_fifo_or_an_oversized_trace_is_refused_not_read(self):
        out = os.path.join(self.tmp.name, "out")
        fifo = os.path.join(self.tmp.name, "fifo.json")
        os.mkfifo(fifo)
        self.expect_bad(["--verify", fifo, "--out", out], "fifo.json: no such file or directory")
        sys.path.insert(0, os.path.dirname(os.path.realpath(REPORT)))
        from nurbs_report import inputs
        big = self.write("big.csv", "k,chord_mm\n0,1\n")
        os.truncate(big, inputs.MAX_CSV_BYTES + 1)  # sparse: no disk spent
        with self.assertRaisesRegex(inputs.BadInput, "big.csv: 2147483649 bytes, over the 2048 MB a trace"):
            inputs.read_columns(big, ("k",))

    def test_the_report_files_get_the_mode_the_umask_gives(self):
        out = os.path.join(self.tmp.name, "out")
        r = subprocess.run(["/bin/sh", "-c", 'umask 022 && exec /usr/bin/python3 "$0" "$@"', REPORT, "--verify",
                            os.path.join(INPUTS, "verify-paper.json"), "--out", out], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        for name in ("index.html", "summary.md"):
            self.assertEqual(os.stat(os.path.join(out, name)).st_mode & 0o777, 0o644, name)

    def test_the_files_a_report_replaces_are_named_and_none_is_left_half_written(self):
        out = os.path.join(self.tmp.name, "out")
        first = run("--verify", os.path.join(INPUTS, "verify-paper.json"), "--out", out)
        self.assertEqual(first.returncode, 0, first.stderr)
        self.assertNotIn("replaced", first.stderr)
        again = run("--verify", os.path.join(INPUTS, "verify-paper.json"), "--out", out)
        self.assertEqual(again.returncode, 0, again.stderr)
        self.assertIn(f"replaced {len(os.listdir(out))} existing file(s) in {out}: ", again.stderr)
        self.assertIn("summary.md", again.stderr)
        self.assertEqual([n for n in os.listdir(out) if n.endswith(".tmp")], [])

    def test_links_to_folders_are_not_followed(self):
        folder = os.path.join(self.tmp.name, "runs")
        os.makedirs(folder)
        shutil.copy(os.path.join(INPUTS, "verify-paper.json"), folder)
        os.symlink(".", os.path.join(folder, "again"))
        os.symlink("..", os.path.join(folder, "up"))
        r = run("--verify", folder, "--out", os.path.join(self.tmp.name, "out"))
        self.assertEqual(r.returncode, 0, r.stderr)
        md = read(os.path.join(self.tmp.name, "out", "summary.md"))
        context_rows = [line for line in md.splitlines() if "verify-paper.json" in line and "paper-table1" not in line]
        self.assertEqual(len(context_rows), 1, context_rows)  # its context row once, not once per link
        self.assertNotIn("verify-paper.json, ", md)  # nor its runs read again through a link
        single = run("--verify", os.path.join(INPUTS, "verify-paper.json"), "--out", os.path.join(self.tmp.name, "one"))
        self.assertEqual(single.returncode, 0, single.stderr)
        rows = [line for line in md.splitlines() if line.startswith("| paper-table1 |")]
        self.assertEqual(rows, [line for line in read(os.path.join(self.tmp.name, "one", "summary.md")).splitlines()
                                if line.startswith("| paper-table1 |")])

    def test_a_curve_name_with_dollars_is_text(self):
        doc = json.loads(read(os.path.join(INPUTS, "verify-paper.json")))
        for r in doc["runs"]:
            r["curve"] = "$x^2$ part"
            r.pop("trace_file", None)
        r = run("--verify", self.write("dollar.json", doc), "--out", os.path.join(self.tmp.name, "out"))
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("$x^2$ part", read(os.path.join(self.tmp.name, "out", "summary.md")))


class FiguresTest(unittest.TestCase):
    """The figures as drawn: mathtext on for the axes, names literal."""

    def test_a_log_axis_draws_its_ticks_as_powers_and_a_dollar_in_a_name_as_itself(self):
        sys.path.insert(0, os.path.join(HERE, ".."))
        from nurbs_report.figures import literal, plt
        fig, ax = plt.subplots()
        ax.semilogy([0, 1, 2], [1e-3, 1e-1, 10])
        ax.set_title(literal("$x^2$ part"))
        fig.canvas.draw()
        renderer = fig.canvas.get_renderer()
        labels = [t for t in ax.get_yticklabels() if t.get_text()]
        self.assertTrue(labels)
        for t in labels:  # "10^-1" drawn as a power is narrow; its source "$\mathdefault{10^{-1}}$" is not
            self.assertLess(t.get_window_extent(renderer).width, 45, t.get_text())
        title = ax.title.get_window_extent(renderer).width
        ax.set_title("x^2 part")
        fig.canvas.draw()
        plain = ax.title.get_window_extent(renderer).width
        self.assertGreater(title, plain)  # the dollars are drawn, not eaten as math delimiters
        plt.close(fig)


if __name__ == "__main__":
    unittest.main()
