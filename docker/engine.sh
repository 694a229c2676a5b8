#!/usr/bin/env bash
# Prints the container engine command the image scripts use: podman where it
# is installed (with runc and the limits this kind of machine needs: crun
# cannot set RLIMIT_NPROC in an unprivileged sandbox and does not support
# hybrid cgroups), else docker. ENGINE overrides both.
set -euo pipefail
if [ -n "${ENGINE:-}" ]; then echo "$ENGINE"; exit 0; fi
if command -v podman >/dev/null 2>&1; then
  if command -v runc >/dev/null 2>&1; then echo "podman --runtime runc"; else echo "podman"; fi
elif command -v docker >/dev/null 2>&1; then
  echo "docker"
else
  echo "image: no container engine: install podman and runc (apt-get install podman runc debootstrap) or docker" >&2
  exit 1
fi
