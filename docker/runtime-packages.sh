#!/usr/bin/env bash
# Prints the Debian packages that own the shared libraries the given executables load (ldd), one
# a line: what the runtime images install (docker/Dockerfile). Fails, naming it, on a library
# that is not found or that no package owns, and on a package that is a compiler, a -dev package
# or Java: a runtime image holds none of these.
#   docker/runtime-packages.sh EXECUTABLE...
set -euo pipefail
[ $# -gt 0 ] || { echo "usage: docker/runtime-packages.sh EXECUTABLE..." >&2; exit 2; }
libs="$(ldd "$@")"
if grep -q 'not found' <<<"$libs"; then
  echo "runtime-packages: a library is missing:" >&2
  grep 'not found' <<<"$libs" >&2
  exit 1
fi
owner() { # path -> package (dpkg records some libraries under /lib, others under /usr/lib)
  local p="$1" real
  real="$(realpath "$p")"
  for c in "$p" "$real" "${p#/usr}" "/usr${p#/usr}" "${real#/usr}" "/usr${real#/usr}"; do
    if out="$(dpkg -S "$c" 2>/dev/null)"; then echo "${out%%:*}"; return 0; fi
  done
  echo "runtime-packages: no Debian package owns $p" >&2
  return 1
}
pkgs=()
while read -r lib; do
  pkgs+=("$(owner "$lib")")
done < <(awk '$2 == "=>" && $3 ~ /^\// {print $3} $1 ~ /^\// {print $1}' <<<"$libs" | sort -u)
printf '%s\n' "${pkgs[@]}" | sed 's/:amd64$//;s/, .*//' | sort -u > /tmp/runtime-packages.$$
if bad="$(grep -E -e '-dev$' -e '^(gcc|g\+\+|cpp|clang|llvm|openjdk|default-j)' /tmp/runtime-packages.$$)"; then
  echo "runtime-packages: a build-only package owns a library the executables load: $bad" >&2
  rm -f /tmp/runtime-packages.$$
  exit 1
fi
cat /tmp/runtime-packages.$$
rm -f /tmp/runtime-packages.$$
