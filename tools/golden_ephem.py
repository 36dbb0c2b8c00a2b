#!/usr/bin/env python3
"""Golden values for tests/astro: Sun and Moon positions and night events at the Rubin site from PyEphem
(Debian python3-ephem 4.1, libastro: VSOP87 and ELP2000 theories, independent of ERFA).
Refraction is off (pressure 0); rise/set use the disc centre at -0.8333 deg, twilights the centre.
Run by hand; the output is pasted into tests/astro/test_golden_pyephem.cpp."""
import math
import ephem

obs = ephem.Observer()
obs.lat = str(-30.244628)
obs.lon = str(-70.74941)
obs.elevation = 2650.0
obs.pressure = 0.0
obs.temp = 11.5

def mjd(d):
    return float(d) + 15019.5  # Dublin JD -> MJD

for when in ["2025/11/02 03:00:00", "2026/03/21 01:30:00", "2026/06/21 06:00:00", "2027/01/15 02:15:00",
             "2030/09/10 08:00:00", "2026/12/24 04:00:00"]:
    obs.date = when
    sun = ephem.Sun(obs)
    moon = ephem.Moon(obs)
    print("  {%.8f, %.6f, %.6f, %.6f, %.6f, %.6f, %.6f, %.6f, %.6f, %.5f}," % (
        mjd(obs.date), math.degrees(sun.ra), math.degrees(sun.dec), math.degrees(sun.alt), math.degrees(sun.az),
        math.degrees(moon.ra), math.degrees(moon.dec), math.degrees(moon.alt), math.degrees(moon.az),
        moon.moon_phase))

print("night events")
for noon in ["2025/11/01 17:00:00", "2026/06/20 17:00:00", "2026/03/20 17:00:00", "2027/09/15 17:00:00",
             "2026/12/24 17:00:00"]:
    out = []
    for horizon, body in [("-0:50", ephem.Sun()), ("-12", ephem.Sun()), ("-18", ephem.Sun()), ("-0:50", ephem.Moon())]:
        obs.date = noon
        obs.horizon = horizon
        s = obs.next_setting(body, use_center=True)
        obs.date = noon
        r = obs.next_rising(body, use_center=True)
        out += [mjd(s), mjd(r)]
    print("  {" + ", ".join("%.6f" % x for x in out) + "},")
