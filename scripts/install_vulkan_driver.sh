#!/usr/bin/env bash
# Install Mesa's Vulkan CPU driver (lavapipe, Mesa >= 23) from bookworm-backports.
# The backports suite reuses the URIs of the machine's existing Debian source; no host is named here.
# Idempotent: does nothing when a Mesa >= 23 lavapipe is already installed.
set -euo pipefail

mesa_major() {
  dpkg-query -W -f='${Version}' mesa-vulkan-drivers 2>/dev/null | sed -E 's/^([0-9]+:)?([0-9]+).*/\2/'
}

major=$(mesa_major || true)
if [[ -n "${major}" && "${major}" -ge 23 ]] && dpkg-query -W -f='${Status}' libvulkan1 2>/dev/null | grep -q "ok installed"; then
  exit 0
fi

if [[ "$(id -u)" -ne 0 ]]; then
  echo "error: installing mesa-vulkan-drivers (Mesa >= 23) needs root; found Mesa '${major:-none}'." >&2
  echo "       Run 'sudo $0' once, or install mesa-vulkan-drivers and libvulkan1 from bookworm-backports." >&2
  exit 1
fi

backports=/etc/apt/sources.list.d/abn-torchrl-backports.sources
if [[ ! -f "${backports}" ]]; then
  uris=""
  if [[ -f /etc/apt/sources.list.d/debian.sources ]]; then
    # The first stanza whose suites are plain bookworm (not -security) carries the main archive URIs.
    uris=$(awk '
      /^URIs:/ {u=$0; sub(/^URIs:[ \t]*/, "", u)}
      /^Suites:/ && $0 ~ /(^|[ \t])bookworm([ \t]|$)/ && u != "" {print u; exit}
    ' /etc/apt/sources.list.d/debian.sources)
  fi
  if [[ -z "${uris}" && -f /etc/apt/sources.list ]]; then
    uris=$(awk '$1 == "deb" && $3 == "bookworm" {print $2; exit}' /etc/apt/sources.list)
  fi
  if [[ -z "${uris}" ]]; then
    echo "error: found no Debian bookworm apt source to reuse for bookworm-backports." >&2
    exit 1
  fi
  cat > "${backports}" <<SRC
Types: deb
URIs: ${uris}
Suites: bookworm-backports
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SRC
fi

export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq -t bookworm-backports mesa-vulkan-drivers libvulkan1 >/dev/null
major=$(mesa_major)
if [[ "${major}" -lt 23 ]]; then
  echo "error: mesa-vulkan-drivers ${major} installed, but SAPIEN needs Mesa >= 23." >&2
  exit 1
fi
