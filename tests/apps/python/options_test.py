"""dualheading.PipelineOptions (apps/python/options.cpp): the C++ defaults
(those of `dualheading solve`), nested options changed in place, copies,
validation with the C++ message."""

import copy
import unittest

import dualheading


class OptionsTest(unittest.TestCase):
    def test_defaults_are_the_cli_defaults(self):
        o = dualheading.PipelineOptions()
        self.assertEqual(o.mode, dualheading.HeadingMode.CONTINUOUS)
        self.assertEqual(o.dd.systems, "GECJ")
        self.assertEqual(o.spp.systems, "GECJ")
        self.assertEqual(o.dd.bands, {})  # --frequencies all
        self.assertEqual(o.dd.elevation_mask_deg, 10.0)
        self.assertEqual(o.dd.phase_sigma_m, 0.003)
        self.assertEqual(o.heading.ratio_threshold, 2.0)
        self.assertEqual(o.heading.pitch_min_deg, -30.0)
        self.assertEqual(o.heading.pitch_max_deg, 30.0)
        self.assertEqual(o.heading.search, dualheading.SearchMethod.GRID)
        self.assertEqual(o.heading.baseline_length_m, 0.0)  # required
        self.assertEqual(o.heading.grid.spacing_factor, 0.5)
        self.assertTrue(o.variance_factor.enabled)
        self.assertTrue(o.probe_length)
        self.assertIsNone(o.base_position_ecef_m)

    def test_nested_options_change_in_place(self):
        o = dualheading.PipelineOptions()
        o.heading.baseline_length_m = 1.25
        o.heading.grid.max_seeds = 3
        o.tracker.max_gap_factor = 2.5
        o.dd.bands = {"G": "1", "C": "2"}
        o.base_position_ecef_m = [4e6, 1e6, 4.8e6]
        self.assertEqual(o.heading.baseline_length_m, 1.25)
        self.assertEqual(o.heading.grid.max_seeds, 3)
        self.assertEqual(o.tracker.max_gap_factor, 2.5)
        self.assertEqual(o.dd.bands, {"G": "1", "C": "2"})
        self.assertEqual(list(o.base_position_ecef_m), [4e6, 1e6, 4.8e6])

    def test_copies_are_independent(self):
        o = dualheading.PipelineOptions()
        o.heading.baseline_length_m = 2.0
        for c in (o.copy(), copy.copy(o), copy.deepcopy(o)):
            c.heading.baseline_length_m = 3.0
            c.dd.systems = "G"
            self.assertEqual(o.heading.baseline_length_m, 2.0)
            self.assertEqual(o.dd.systems, "GECJ")

    def test_check_names_the_invalid_field(self):
        o = dualheading.PipelineOptions()
        with self.assertRaisesRegex(ValueError, "^heading: baseline_length_m must be > 0$"):
            o.check()
        o.heading.baseline_length_m = 1.0
        o.check()
        o.tracker.min_held_rows = 1
        with self.assertRaisesRegex(ValueError, "^tracker: min_held_rows must be >= 3$"):
            o.check()
        o.tracker.min_held_rows = 4
        o.tracker.noise.max_scale = 0.5
        with self.assertRaisesRegex(ValueError, "^tracker: noise: max_scale must be in"):
            o.check()
        o.tracker.noise.max_scale = 9.0
        o.variance_factor.confidence_quantile = 0.7
        with self.assertRaisesRegex(ValueError, "^variance_factor: confidence_quantile"):
            o.check()
        o.variance_factor.confidence_quantile = 0.1
        o.heading.pitch_min_deg = 40.0
        with self.assertRaisesRegex(ValueError, "^heading: need -90 <= pitch_min_deg"):
            o.check()

    def test_bad_values_raise(self):
        o = dualheading.PipelineOptions()
        with self.assertRaisesRegex(ValueError, "letters of G E C J R.*'GX'"):
            o.dd.systems = "GX"
        with self.assertRaises(ValueError):
            o.dd.bands = {"GE": "1"}
        with self.assertRaises(TypeError):
            o.heading.baseline_length_m = "one metre"
        self.assertEqual(o.dd.systems, "GECJ")


if __name__ == "__main__":
    unittest.main()
