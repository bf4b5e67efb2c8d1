#!/usr/bin/env bash
# Imports run one way (DESIGN §6): services/ (the ground) <- controller/, collision_server/,
# robot_bridge/ <- apps/. Lists every #include that points up or sideways, and fails if any.
#   scripts/check_layering.sh [SOURCE_ROOT]
set -euo pipefail
root="${1:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}"
cd "$root"
# folder -> the project folders its code may include (besides itself and the generated idl/).
declare -A allowed=(
  [services]="services"
  [controller]="services"
  [collision_server]="services"
  [robot_bridge]="services"
  [apps]="services controller collision_server robot_bridge apps"
)
bad=0
for layer in services controller collision_server robot_bridge apps; do
  # file:line:#include "top/..." -> "file top" for every include of a project folder.
  while read -r file target; do
    case " idl $layer ${allowed[$layer]} " in
      *" $target "*) ;;
      *) echo "layering: $file includes $target/ (a $layer/ file may include only: ${allowed[$layer]})"; bad=1 ;;
    esac
  done < <(grep -rnE '^\s*#\s*include\s+"[a-z_]+/' "$layer" --include='*.cpp' --include='*.hpp' |
           sed -E 's/^([^:]+):[0-9]+:.*#\s*include\s+"([a-z_]+)\/.*/\1 \2/')
done
if [ "$bad" -ne 0 ]; then exit 1; fi
echo "layering: every include runs downward (services <- controller, collision_server, robot_bridge <- apps)"
