#!/usr/bin/python3
"""lab.report: the study report with a real study beside it (make_report.py STUDY --lab LAB): the
fixture simulated study (tests/study/data/report_study, 4 participants) and a fixture of what
`ersa lab` writes (tests/lab/data/lab_study: 2 participants with SUS and raw TLX scores). The
side-by-side table's numbers are computed by hand here from the two CSVs.
Usage: report_lab_test.py SOURCE_DIR"""
import os
import re
import shutil
import sys
import tempfile
import unittest

SRC = os.path.abspath(sys.argv.pop(1))
sys.path.insert(0, os.path.join(SRC, "study", "report"))
import make_report as report  # noqa: E402

SIM = os.path.join(SRC, "tests", "study", "data", "report_study")
LAB = os.path.join(SRC, "tests", "lab", "data", "lab_study")


class LabReport(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp()
        cls.dir = os.path.join(cls.tmp, "sim")
        shutil.copytree(SIM, cls.dir)
        path = os.path.join(cls.dir, "study.yaml")
        with open(path) as f:
            text = f.read()
        text = re.sub(r"(?m)^(scenario|rubric): (\.\./\S+)$",
                      lambda m: m.group(1) + ": " + os.path.normpath(os.path.join(SIM, m.group(2))), text)
        with open(path, "w") as f:
            f.write(text)
        assert report.main(["make_report.py", cls.dir, "--no-diagrams", "--lab", LAB]) == 0
        with open(os.path.join(cls.dir, "report.html")) as f:
            cls.html = f.read()

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def row(self, attr, name):
        m = re.search(rf"<tr class='[^']*' {attr}='{name}'>(.*?)</tr>", self.html, re.S)
        self.assertIsNotNone(m, f"no row {name}")
        return re.findall(r"<td>(.*?)</td>", m.group(1))

    def test_levels_side_by_side(self):
        # Simulated levels 5, 5, 5, 1: mean 4.00, sd 2.00, median 5.00; lab 4 and 1: mean 2.50, sd 2.12, median 2.50.
        cells = self.row("data-measure", "pacu_level")
        self.assertEqual(cells[0], "PAC-U-style level")
        self.assertEqual(cells[1:5], ["4", "4.00", "2.00", "5.00"])
        self.assertEqual(cells[5:], ["2", "2.50", "2.12", "2.50"])

    def test_hints_of_the_researcher(self):
        self.assertEqual(self.row("data-measure", "hints")[5:], ["2", "2.00", "1.41", "2.00"])

    def test_questionnaires(self):
        self.assertEqual(self.row("data-score", "sus")[1:], ["2", "63.75", "15.91", "63.75"])  # (75 + 52.5) / 2
        self.assertEqual(self.row("data-score", "nasa_tlx")[1:], ["1", "45.00", "–", "45.00"])  # the second has no total
        self.assertEqual(self.row("data-score", "nasa_tlx_mental")[1:], ["2", "65.00", "21.21", "65.00"])

    def test_figure_and_rows(self):
        self.assertTrue(os.path.exists(os.path.join(self.dir, "figures", "lab_vs_simulated.svg")))
        self.assertEqual(len(re.findall(r"<tr class='lab-row'>", self.html)), 2)
        self.assertIn("Real participants beside the simulated ones", self.html)

    def test_not_a_lab_directory(self):
        self.assertEqual(report.main(["make_report.py", self.dir, "--no-diagrams", "--lab", os.path.join(self.tmp, "none")]), 2)


if __name__ == "__main__":
    unittest.main(verbosity=2)
