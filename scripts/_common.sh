# Shared by scripts/test and scripts/demo (source it): Debian packages and an isolated QGIS setup.
# shellcheck shell=bash

UAVMOSAIC_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
QGIS_PROCESS=/usr/bin/qgis_process.bin
DEBIAN_PACKAGES=(qgis python3-qgis qgis-providers python3-opencv python3-rasterio python3-shapely
  python3-geopandas python3-pyproj python3-pil python3-scipy python3-threadpoolctl python3-matplotlib python3-dask python3-distributed python3-pytest xvfb
  qttools5-dev-tools pyqt5-dev-tools)

log() { printf '[uavmosaic] %s\n' "$*" >&2; }

# ensure_debian_packages [extra packages...]: apt-get install what is missing (apt-get update only then).
ensure_debian_packages() {
  local wanted=("${DEBIAN_PACKAGES[@]}" "$@") missing=() pkg
  for pkg in "${wanted[@]}"; do
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q 'install ok installed' || missing+=("$pkg")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  local sudo=()
  [ "$(id -u)" -eq 0 ] || sudo=(sudo)
  log "installing Debian packages: ${missing[*]}"
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

# setup_qgis_env DIR: isolated QGIS profile and plugin path under DIR, uavmosaic plugin enabled.
# Never use /usr/bin/qgis_process: Debian's wrapper adds --noversioncheck, which 3.22 rejects.
setup_qgis_env() {
  local dir=$1
  mkdir -p "$dir/plugins" "$dir/profile" "$dir/runtime"
  chmod 700 "$dir/runtime"
  ln -sfn "$UAVMOSAIC_ROOT" "$dir/plugins/uavmosaic"
  export QGIS_PLUGINPATH="$dir/plugins" QGIS_CUSTOM_CONFIG_PATH="$dir/profile"
  export XDG_RUNTIME_DIR="$dir/runtime" QT_QPA_PLATFORM=offscreen PYTHONNOUSERSITE=1
  "$QGIS_PROCESS" plugins enable uavmosaic >/dev/null 2>"$dir/enable.log" || {
    cat "$dir/enable.log" >&2
    return 1
  }
}
