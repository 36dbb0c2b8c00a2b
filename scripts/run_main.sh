#!/usr/bin/env bash
# Sets up, builds and runs the main job: the default survey simulation and its summary.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
# The default survey: the LSST configuration, one year from 2025-11-01, seed 1; prints its summary.
build/fbsched simulate --force --out default_survey.db
