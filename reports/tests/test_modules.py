"""nurbs_report's modules on saved inputs (inputs/README.md says how each was made): the
table building and the benchmark comparison, imported, without running the command."""
import copy
import json
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
INPUTS = os.path.join(HERE, "inputs")
sys.path.insert(0, os.path.dirname(HERE))

from nurbs_report import compare, render, tables  # noqa: E402
from nurbs_report.inputs import BadInput, verify_runs  # noqa: E402
from nurbs_report.programs import PROGRAM_HEAD, program_docs, program_rows  # noqa: E402


def load(name):
    with open(os.path.join(INPUTS, name)) as f:
        return json.load(f)


def recorded_doc(ratio):
    """A stream's JSON with one corner blended `ratio` times its G64 P off the path."""
    corner = {"segment": 1, "line": 12, "turn_deg": 90.0, "point": [10, 0, 0], "deviation_mm": 0.01 * ratio,
              "closest_mm": 0.014 * ratio, "nearest_sample": 40, "tolerance_mm": 0.01, "ratio": ratio,
              "over": ratio > 1}
    axis = {"axis": "X", "velocity_max_mm_s": 10, "velocity_at_sample": 3, "velocity_limit_mm_s": None,
            "accel_max_mm_s2": 1500.0, "accel_at_sample": 9, "accel_limit_mm_s2": 2000.0, "jerk_max_mm_s3": 1e6,
            "jerk_at_sample": 9, "jerk_limit_mm_s3": None}
    return {"runs": [], "recorded": {
        "stream_file": "s.csv", "samples": 100, "segments_in_program": 2, "contour_error_max_mm": 0.002,
        "failures": ["line 12: ..."] if ratio > 1 else [],
        "program": {"corners": [corner], "axes": [axis], "passes": [{"time_s": 2.2, "bound_s": 2.0}]}}}


class ProgramsTest(unittest.TestCase):
    def test_a_blend_over_its_p_is_flagged_with_its_ratio_and_line(self):
        with tempfile.TemporaryDirectory() as d:
            for ratio in (0.5, 1.25):
                path = os.path.join(d, f"r{ratio}.json")
                with open(path, "w") as f:
                    json.dump(recorded_doc(ratio), f)
                (row,) = program_rows(program_docs([path]))
                self.assertEqual(len(row["cells"]), len(PROGRAM_HEAD))
                self.assertEqual(row["flag"], ratio > 1)
                self.assertIn(f"= {ratio:.3f} (line 12)", row["cells"][5])
                self.assertEqual(row["cells"][6], "1500 / 2000 (X)")
                self.assertEqual(row["cells"][7], "2.200 / 2.000 = 1.100")

    def test_a_program_object_without_its_lists_is_refused(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "bad.json")
            doc = recorded_doc(0.5)
            doc["recorded"]["program"]["corners"] = 3
            with open(path, "w") as f:
                json.dump(doc, f)
            with self.assertRaises(BadInput):
                program_docs([path])


class TablesTest(unittest.TestCase):
    def test_accuracy_rows_carry_the_json_numbers_in_um_and_flag_runs_over_tolerance(self):
        runs, _, _ = verify_runs([os.path.join(INPUTS, "verify-paper.json")])
        rows = tables.accuracy_rows(runs)
        self.assertEqual(len(rows), len(runs))
        for row in rows:
            cells = row["cells"]
            self.assertEqual(len(cells), len(tables.ACCURACY_HEAD))
            run = next(r for r in runs if r["curve"] == cells[0] and r["variant"] == cells[1]
                       and format(r["feed_mm_s"], "g") == cells[3])
            self.assertEqual(cells[6], format(run["chord_error_max_mm"] * 1e3, ".4f"))
            tol = run.get("chord_tol_mm")
            self.assertEqual(row["flag"], tol is not None and run["chord_error_max_mm"] > tol)
        # The saved chord-limited runs exceed 1 um (the paper's Fig. 5): at least one flag.
        self.assertTrue(any(r["flag"] for r in rows))

    def test_path_rows_are_the_totals_of_the_toolpath(self):
        _, _, paths = verify_runs([os.path.join(INPUTS, "verify-toolpath.json")])
        rows = tables.path_rows(paths)
        self.assertEqual(len(rows), len(paths))
        self.assertEqual(rows[0]["cells"][4], str(paths[0]["segments"]))
        self.assertEqual(rows[0]["cells"][5], str(paths[0]["steps"]))

    def test_a_programs_moves_sort_in_program_order(self):
        names = ["part 10", "part 2", "part 1", "part 20", "other", "part 3"]
        self.assertEqual(sorted(names, key=tables.program_order),
                         ["other", "part 1", "part 2", "part 3", "part 10", "part 20"])

    def test_a_run_without_a_required_key_is_bad_input(self):
        doc = load("verify-paper.json")
        del doc["runs"][0]["steps"]
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "broken-verify.json")
            with open(path, "w") as f:
                json.dump(doc, f)
            with self.assertRaises(BadInput):
                verify_runs([path])

    def test_markdown_and_html_render_the_same_cells(self):
        rows = [{"cells": ["a", "1.5"], "flag": True, "flag_cells": (1,)}, ["b", "2"]]
        md = render.md_table(["name", "value"], rows)
        self.assertIn("| a | **1.5** |", md)
        self.assertIn("| b | 2 |", md)
        page = render.html_table(["name", "value"], rows)
        self.assertIn("<td class=\"over\">1.5</td>", page)
        self.assertIn("<td>b</td>", page)


class CompareTest(unittest.TestCase):
    def test_a_run_against_itself_has_no_change_and_no_regression(self):
        base = load("bench-base.json")
        rows, regressions = compare.compare(base, base, 5.0)
        self.assertTrue(rows)
        self.assertEqual(regressions, [])
        for row in rows:
            self.assertEqual(row["cells"][3], "+0.0%")

    def test_a_slowed_benchmark_is_a_regression_with_its_change(self):
        base = load("bench-base.json")
        slow = copy.deepcopy(base)
        name = next(b["name"] for b in slow["benchmarks"] if b["name"].startswith("period/chord-limited/double/"))
        for b in slow["benchmarks"]:
            if b["name"] == name:
                for key in ("ns_per_period", "real_time"):
                    if key in b:
                        b[key] *= 1.5
        rows, regressions = compare.compare(base, slow, 10.0)
        self.assertEqual([n for n, _ in regressions], [name.replace("/manual_time", "").split("/iterations:")[0]])
        self.assertAlmostEqual(regressions[0][1], 50.0, places=6)


class TraceTest(unittest.TestCase):
    def test_a_steps_enclosure_reaches_the_figure_and_the_drawn_line_is_its_upper_end(self):
        from nurbs_report.inputs import trace_of
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "t.csv")
            with open(path, "w") as f:
                f.write("k,u_start,u_end,x,y,z,feed_mm_s,arc_mm,chord_mm,segment,arc_mm_lo,arc_mm_hi,chord_mm_lo,"
                        "chord_mm_hi,tier\n")
                f.write("0,0,0.1,1,0,0,100,0.1,2e-3,1,0.0999,0.1001,1e-3,2e-3,mp50\n")
                f.write("1,0.1,0.2,2,0,0,100,0.1,3e-3,1,0.1,0.1,3e-3,3e-3,certified\n")
            tr = trace_of({"trace_file": path, "_source": path, "period_s": 1e-3})
        self.assertEqual(list(tr["chord_um_lo"]), [1.0, 3.0])
        self.assertEqual(list(tr["chord_um_hi"]), [2.0, 3.0])
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from nurbs_report.figures import enclosed
        fig, ax = plt.subplots()
        enclosed(ax, tr["t"], tr, "chord_um", "C0")
        self.assertEqual(list(ax.lines[0].get_ydata()), [2.0, 3.0])  # the upper end, the gated figure
        self.assertEqual(len(ax.collections), 1)  # the shaded enclosure
        plt.close(fig)


if __name__ == "__main__":
    unittest.main()
