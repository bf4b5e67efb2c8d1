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
mapfile -t paths < <(awk '$2 == "=>" && $3 ~ /^\// {print $3} $1 ~ /^\// && $2 ~ /^\(0x/ {print $1}' <<<"$libs" | sort -u)
# dpkg records some libraries under /lib, others under /usr/lib (merged /usr), some by the name
# of the symlink, some by its target: every spelling, in one dpkg -S.
candidates() { local p="$1" r; r="$(realpath "$p")"; printf '%s\n' "$p" "$r" "${p#/usr}" "/usr${p#/usr}" "${r#/usr}" "/usr${r#/usr}"; }
declare -A owner
while IFS= read -r line; do
  owner["${line#*: }"]="${line%%: *}"
done < <(for p in "${paths[@]}"; do candidates "$p"; done | sort -u | xargs dpkg -S 2>/dev/null || true)
pkgs=()
for p in "${paths[@]}"; do
  found=""
  while IFS= read -r c; do
    if [ -n "${owner[$c]:-}" ]; then found="${owner[$c]}"; break; fi
  done < <(candidates "$p")
  [ -n "$found" ] || { echo "runtime-packages: no Debian package owns $p" >&2; exit 1; }
  pkgs+=("${found%%:*}")
done
list="$(printf '%s\n' "${pkgs[@]}" | sed 's/, .*//' | sort -u)"
if bad="$(grep -E -e '-dev$' -e '^(gcc|g\+\+|cpp|clang|llvm|openjdk|default-j)' <<<"$list")"; then
  echo "runtime-packages: a build-only package owns a library the executables load: $bad" >&2
  exit 1
fi
echo "$list"
