"""dualheading.OnlineHeadingFilter (apps/python/fusion.cpp): the live chain's
causal filter from Python. A standing vehicle (100 Hz gyro with a 0.01 deg/s
bias, wheels that do not turn, 1 Hz fixes sharing one error): the heading is
the fixes', its sigma one fix's (a standstill's fixes count as one), the bias
is learnt; a GNSS that goes quiet stops being waited for; a turn while driving
is carried by the gyro; bad options and statuses raise ValueError."""

import math
import unittest

import numpy as np

import dualheading


def standing_run(f, seconds, heading_deg=193.05, sigma_deg=0.05, shared_deg=0.03, seed=3):
    rng = np.random.default_rng(seed)
    bias_radps = math.radians(0.01)
    noise = math.radians(1.54e-3) * math.sqrt(100.0)
    for i in range(int(seconds * 100) + 1):
        t = 100.0 + i / 100.0
        f.add_imu(t, (0.0, 0.0, bias_radps + noise * rng.standard_normal()))
        if i % 2 == 0:
            f.add_wheel(t, 5000, 5000)
        if i % 100 == 0 and i > 0:
            f.add_heading(t, heading_deg + shared_deg + 0.005 * rng.standard_normal(), sigma_deg)


class OnlineHeadingFilterTest(unittest.TestCase):
    def options(self):
        o = dualheading.OnlineFilterOptions()
        o.use_wheels = True
        o.fix_delay_s = 0.0
        return o

    def test_standing_vehicle(self):
        f = dualheading.OnlineHeadingFilter(self.options())
        standing_run(f, 60.0)
        f.end_all()
        states = f.pop()
        self.assertEqual(len(states), 6000)  # a state per IMU sample after the first
        last = states[-1]
        self.assertTrue(last.aligned)
        self.assertTrue(last.standstill)
        self.assertAlmostEqual(last.heading_deg, 193.08, delta=0.01)
        # The 60 fixes share one error: sigma stays one fix's 0.05 deg.
        self.assertAlmostEqual(last.sigma_heading_deg, 0.05, delta=0.005)
        self.assertAlmostEqual(last.gyro_bias_dps, 0.01, delta=0.002)
        s = f.summary
        self.assertEqual(s.heading_fixes_used, 60)
        self.assertEqual(s.heading_fixes_rejected, 0)
        self.assertIn("online filter:", s.brief_report())
        self.assertEqual(s.diagnose(), [])

        o = self.options()
        o.standstill_fixes_share_error = False  # as if independent: ~0.05 / sqrt(60)
        g = dualheading.OnlineHeadingFilter(o)
        standing_run(g, 60.0)
        g.end_all()
        self.assertLess(g.pop()[-1].sigma_heading_deg, 0.01)

    def test_quiet_gnss_and_a_turn(self):
        f = dualheading.OnlineHeadingFilter(self.options())
        f.add_heading(100.0, 90.0, 0.05)
        rate_radps = math.radians(10.0)  # z up: +z turns left, the heading falls
        for i in range(1001):
            t = 100.0 + i / 100.0
            f.add_imu(t, (0.0, 0.0, rate_radps if t > 102.0 else 0.0))
            f.add_wheel(t, 10 * i, 10 * i)  # driving: no standstill
        # No fix after 100 s: the rows wait for the GNSS until it is declared quiet.
        self.assertEqual(f.pop(), [])
        f.headings_silent_until(110.0)
        states = f.pop()
        self.assertEqual(len(states), 1000)
        self.assertAlmostEqual(states[-1].time_s, 110.0)
        self.assertAlmostEqual(states[-1].heading_deg, 90.0 - 80.0, delta=0.2)
        self.assertAlmostEqual(states[-1].since_fix_s, 10.0)
        f.add_heading(105.0, 40.0, 0.05)  # too late for rows already out
        self.assertEqual(f.summary.heading_fixes_late, 1)

    def test_bad_options_and_status(self):
        o = dualheading.OnlineFilterOptions()
        o.fix_delay_s = -1.0
        with self.assertRaises(ValueError):
            o.check()
        with self.assertRaises(ValueError):
            dualheading.OnlineHeadingFilter(o)
        g = dualheading.GyroModel()
        with self.assertRaises(ValueError):
            g.stamp = "sometime"
        g.stamp = "middle"
        self.assertEqual(g.stamp, "middle")
        f = dualheading.OnlineHeadingFilter()
        with self.assertRaises(ValueError):
            f.add_heading(1.0, 10.0, 0.1, status="certain")


if __name__ == "__main__":
    unittest.main()
