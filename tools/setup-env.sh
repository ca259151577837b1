#!/usr/bin/env bash
# Create .venv (if missing) and install the pinned dependencies and cloudsig itself.
# open3d needs Debian's libusb-1.0-0: installed here when running as root, otherwise we stop
# with the command to run.
set -euo pipefail
VENV=${VENV:-.venv}
PYTHON=${PYTHON:-python3}

if [ "$(uname -s)" = "Linux" ] && command -v dpkg >/dev/null 2>&1; then
  if ! dpkg -s libusb-1.0-0 >/dev/null 2>&1; then
    if [ "$(id -u)" = "0" ]; then
      echo "setup: installing Debian package libusb-1.0-0 (needed by open3d)"
      apt-get update -qq >/dev/null && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libusb-1.0-0 >/dev/null
    else
      echo "setup: open3d needs the system library libusb-1.0-0, which is missing." >&2
      echo "       install it with:  sudo apt-get install libusb-1.0-0   and run make again." >&2
      exit 1
    fi
  fi
fi

# Weka (Debian's weka 3.6 and a Java runtime): the parity harness and the test that Weka trains
# on the exported ARFF. Optional: without it that test skips and says what to install.
if [ "$(uname -s)" = "Linux" ] && command -v dpkg >/dev/null 2>&1 && ! dpkg -s weka >/dev/null 2>&1; then
  if [ "$(id -u)" = "0" ]; then
    echo "setup: installing Debian packages default-jre-headless and weka (Weka parity checks)"
    (apt-get update -qq >/dev/null && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq \
      default-jre-headless weka >/dev/null) || echo "setup: could not install weka; its checks will skip" >&2
  else
    echo "setup: optional: sudo apt-get install default-jre-headless weka  (Weka parity checks)" >&2
  fi
fi

if [ ! -x "$VENV/bin/python" ]; then
  echo "setup: creating $VENV"
  "$PYTHON" -m venv "$VENV"
fi
"$VENV/bin/python" -m pip install -q --disable-pip-version-check --upgrade pip 2>&1 | grep -v "^WARNING: Location" || true
"$VENV/bin/python" -m pip install -q --disable-pip-version-check -r requirements.txt 2>&1 | grep -v "^WARNING: Location" || true
"$VENV/bin/python" -m pip install -q --disable-pip-version-check --no-deps -e . 2>&1 | grep -v "^WARNING: Location" || true
"$VENV/bin/python" -c "import cloudsig, numpy, scipy, sklearn, open3d, snakemake" \
  || { echo "setup: the environment in $VENV is incomplete" >&2; exit 1; }
echo "setup: $VENV ready"
