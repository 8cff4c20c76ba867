#!/usr/bin/env bash
# Makes `debian:bookworm-slim` available to the local Docker engine: as it is, pulled from a
# registry, or, where no registry answers, built here from Debian's packages
# (debootstrap --variant=minbase bookworm, trimmed the way the slim image is, then docker import),
# so that the same Dockerfile builds with a registry or without one.
#
# DRM1_BASE_IMAGE (default debian:bookworm-slim) names the image; DRM1_DEBIAN_MIRROR (default:
# the first Debian mirror this machine's apt uses, else http://deb.debian.org/debian) is where
# debootstrap fetches from.
set -euo pipefail

image=${DRM1_BASE_IMAGE:-debian:bookworm-slim}
sudo=""
[ "$(id -u)" = 0 ] || sudo=sudo

if docker image inspect "$image" >/dev/null 2>&1; then
  echo "bootstrap-base-image: $image is already here"
  exit 0
fi
if timeout 60 docker pull -q "$image" >/dev/null 2>&1; then
  echo "bootstrap-base-image: pulled $image"
  exit 0
fi
echo "bootstrap-base-image: $image cannot be pulled; building it with debootstrap"

if ! command -v debootstrap >/dev/null; then
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq debootstrap >/dev/null
fi

mirror=${DRM1_DEBIAN_MIRROR:-}
if [ -z "$mirror" ]; then
  mirror=$(sed -n 's/^URIs:[[:space:]]*\([^[:space:]]*\/debian\/\{0,1\}\)$/\1/p' \
             /etc/apt/sources.list.d/*.sources 2>/dev/null | head -1)
fi
if [ -z "$mirror" ]; then
  mirror=$(awk '$1 == "deb" && $3 == "bookworm" { print $2; exit }' /etc/apt/sources.list 2>/dev/null || true)
fi
mirror=${mirror:-http://deb.debian.org/debian}
security=${mirror%/debian}/debian-security
[ "$security" != "$mirror" ] || security=http://deb.debian.org/debian-security

root=$(mktemp -d /var/tmp/drm1-bookworm.XXXXXX)
trap '$sudo rm -rf "$root"' EXIT

$sudo debootstrap --variant=minbase bookworm "$root" "$mirror" >/dev/null

# What the slim image does: no documentation, manual pages or translations in installed packages,
# no package caches or lists left behind.
$sudo tee "$root/etc/dpkg/dpkg.cfg.d/docker" >/dev/null <<'CFG'
path-exclude /usr/share/doc/*
path-include /usr/share/doc/*/copyright
path-exclude /usr/share/man/*
path-exclude /usr/share/groff/*
path-exclude /usr/share/info/*
path-exclude /usr/share/lintian/*
path-exclude /usr/share/linda/*
path-exclude /usr/share/locale/*
CFG
$sudo tee "$root/etc/apt/apt.conf.d/docker-clean" >/dev/null <<'CFG'
DPkg::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };
APT::Update::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };
Dir::Cache::pkgcache "";
Dir::Cache::srcpkgcache "";
CFG
$sudo tee "$root/etc/apt/apt.conf.d/docker-no-recommends" >/dev/null <<'CFG'
APT::Install-Recommends "false";
APT::Install-Suggests "false";
CFG
$sudo rm -f "$root/etc/apt/sources.list"
$sudo tee "$root/etc/apt/sources.list.d/debian.sources" >/dev/null <<SRC
Types: deb
URIs: $mirror
Suites: bookworm bookworm-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg

Types: deb
URIs: $security
Suites: bookworm-security
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SRC
$sudo find "$root/usr/share/doc" -mindepth 2 ! -name copyright -delete 2>/dev/null || true
$sudo rm -rf "$root"/usr/share/man/* "$root"/usr/share/info/* "$root"/usr/share/locale/* \
  "$root"/var/lib/apt/lists/* "$root"/var/cache/apt/* "$root"/var/log/* "$root"/tmp/*
echo bookworm-slim | $sudo tee "$root/etc/hostname" >/dev/null

$sudo tar --numeric-owner --xattrs -C "$root" -c . |
  docker import \
    --change 'ENV PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin' \
    --change 'CMD ["bash"]' \
    --message "debootstrap --variant=minbase bookworm from $mirror" - "$image" >/dev/null
echo "bootstrap-base-image: built $image from $mirror ($(docker image inspect -f '{{.Size}}' "$image" | awk '{ printf "%.0f MB", $1 / 1e6 }'))"
