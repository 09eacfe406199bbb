# Sourced by tools/*/setup.sh: pinned PyPI packages in a virtual environment
# under the build folder. Messages go to stderr, stdout stays the caller's.
#
#   pypi_install NAME VENV PIP_ARGS...
# creates VENV unless it exists and pip-installs PIP_ARGS into it; returns 1
# with the reason on stderr ("NAME setup: ...") if either fails.
pypi_install() {
  local name=$1 venv=$2
  shift 2
  echo "$name setup: installing $* into $venv" >&2
  if ! { [ -x "$venv/bin/python" ] || python3 -m venv "$venv" >&2; }; then
    echo "$name setup: cannot create a virtual environment (python3-venv missing?)" >&2
    return 1
  fi
  if ! "$venv/bin/python" -m pip install --disable-pip-version-check -q "$@" >&2; then
    echo "$name setup: pip install $* failed (offline? PyPI unreachable? no wheel for this platform?)" >&2
    return 1
  fi
}
