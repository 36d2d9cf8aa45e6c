#!/usr/bin/env python3
"""The field maps' colour scales (tools/plot_common.py field_norm, symlog_ticks): linear while the
values span few decades, logarithmic once a collapse throws grains out."""
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools"))
from plot_common import field_norm, percentile_bound, symlog_ticks  # noqa: E402
from matplotlib.colors import LogNorm, Normalize, SymLogNorm  # noqa: E402


class FieldNorm(unittest.TestCase):
    def test_a_field_of_one_decade_stays_linear_from_zero(self):
        values = [0.01 + 0.0001 * k for k in range(100)]
        norm, scale = field_norm(values, signed=False)
        self.assertEqual(scale, "")
        self.assertNotIsInstance(norm, LogNorm)
        self.assertEqual((norm.vmin, norm.vmax), (0.0, percentile_bound(values)))

    def test_thrown_grains_make_the_unsigned_scale_logarithmic(self):
        bulk = [0.01 + 0.0001 * k for k in range(1000)]  # 1000 grains of the intact block
        thrown = [5.0 + k for k in range(50)]  # 50 thrown out, strains of tens
        norm, scale = field_norm(bulk + thrown + [0.0], signed=False)
        self.assertEqual(scale, "log scale")
        self.assertIsInstance(norm, LogNorm)
        # From the 1st percentile of the positive values to the largest.
        self.assertAlmostEqual(norm.vmin, 0.01 + 0.0001 * 10)
        self.assertEqual(norm.vmax, 54.0)

    def test_a_signed_field_is_symmetric_and_symlog_past_the_threshold(self):
        narrow = [(-1) ** k * (1e-3 + 1e-5 * k) for k in range(200)]
        norm, scale = field_norm(narrow, signed=True)
        self.assertEqual(scale, "")
        self.assertIsInstance(norm, Normalize)
        self.assertEqual(norm.vmin, -norm.vmax)
        spun = narrow + [300.0, -120.0]
        norm, scale = field_norm(spun, signed=True)
        self.assertIsInstance(norm, SymLogNorm)
        self.assertEqual((norm.vmin, norm.vmax), (-300.0, 300.0))
        median = sorted(abs(v) for v in spun)[(len(spun) - 1) // 2]
        self.assertEqual(norm.linthresh, median)
        self.assertIn(f"linear within +-{median:.2g}", scale)

    def test_all_zero_fields_get_a_nonempty_range(self):
        for signed in (False, True):
            norm, _ = field_norm([0.0] * 10, signed=signed)
            self.assertLess(norm.vmin, norm.vmax)


class SymlogTicks(unittest.TestCase):
    def test_whole_decades_both_ways_and_zero(self):
        norm = SymLogNorm(linthresh=7.5e-4, vmin=-300.0, vmax=300.0)
        ticks = symlog_ticks(norm)
        self.assertLessEqual(len(ticks), 9)
        self.assertIn(0.0, ticks)
        self.assertEqual(ticks, sorted(ticks))
        self.assertEqual(ticks, [-t for t in reversed(ticks)])
        self.assertEqual(max(ticks), 100.0)  # the top decade under 300
        self.assertGreaterEqual(min(t for t in ticks if t > 0), 1e-3)  # none inside +-linthresh

    def test_few_decades_each_one(self):
        norm = SymLogNorm(linthresh=0.01, vmin=-5.0, vmax=5.0)
        self.assertEqual(symlog_ticks(norm), [-1.0, -0.1, -0.01, 0.0, 0.01, 0.1, 1.0])


if __name__ == "__main__":
    unittest.main()
