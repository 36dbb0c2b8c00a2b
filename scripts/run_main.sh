#!/usr/bin/env bash
# Sets up, builds and runs the main job: the ephemeris and the sky at the site on the first night of the
# default survey (2025-11-01 start). Later issues make this a default simulation with its summary.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
build/fbsched ephem --mjd 2025-11-02T03:00:00
echo
build/fbsched sky --mjd 2025-11-02T03:00:00 --ra 53.0 --dec -28.1
