#!/usr/bin/env bash
# Makes the Debian base images docker/Dockerfile starts from, debian:bookworm
# and debian:bookworm-slim, when the engine has neither and so would pull them
# from a registry (none is reachable on the machines we build on; Debian's
# archive is). One `debootstrap --variant=minbase` is imported as bookworm; the
# same tree without documentation, manual pages, locales and apt's lists, and
# told by dpkg to install none of them later (as Debian's own -slim images
# are), as bookworm-slim.
#   usage: docker/base-images.sh    (DEBIAN_MIRROR overrides the archive)
set -euo pipefail
engine=$("$(dirname "$0")/engine.sh")
mirror=${DEBIAN_MIRROR:-http://deb.debian.org/debian}
have() { $engine image inspect "$1" >/dev/null 2>&1; }
if have debian:bookworm && have debian:bookworm-slim; then
  echo "image: debian:bookworm and debian:bookworm-slim are present"
  exit 0
fi
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
if ! command -v debootstrap >/dev/null 2>&1; then
  echo "image: installing debootstrap"
  $sudo apt-get install -y -qq --no-install-recommends debootstrap
fi
work=$(mktemp -d)
trap '$sudo rm -rf "$work"' EXIT
echo "image: debootstrap --variant=minbase bookworm from $mirror (about a minute)"
$sudo debootstrap --variant=minbase bookworm "$work/rootfs" "$mirror" >"$work/debootstrap.log" 2>&1 ||
  { tail -20 "$work/debootstrap.log" >&2; exit 1; }
$sudo rm -rf "$work/rootfs/var/cache/apt/archives/"*.deb
$sudo tar -C "$work/rootfs" -c . | $engine import - debian:bookworm >/dev/null
echo "image: imported debian:bookworm"
$sudo tee "$work/rootfs/etc/dpkg/dpkg.cfg.d/slim" >/dev/null <<'CFG'
path-exclude /usr/share/doc/*
path-exclude /usr/share/man/*
path-exclude /usr/share/info/*
path-exclude /usr/share/locale/*
path-include /usr/share/locale/locale.alias
CFG
$sudo sh -c "cd '$work/rootfs' && rm -rf usr/share/doc/* usr/share/man/* usr/share/info/* var/lib/apt/lists/* var/cache/apt/*.bin var/log/*.log && find usr/share/locale -mindepth 1 -maxdepth 1 ! -name locale.alias -exec rm -rf {} +"
$sudo tar -C "$work/rootfs" -c . | $engine import - debian:bookworm-slim >/dev/null
echo "image: imported debian:bookworm-slim"
