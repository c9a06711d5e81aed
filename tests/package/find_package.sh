#!/usr/bin/env bash
# The installable CMake package: installs the build into a scratch prefix, then configures,
# builds and runs a program out of the tree with find_package(cell) (consumer/). Checks that
# the installed package names no path of the build or source tree. Then configures the
# cell without MuJoCo (CELL_WITH_MUJOCO=OFF) and builds its driver factory there: a real
# driver's machine builds without the simulator.
#   find_package.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build_dir="$1" source_dir="$2"
scratch="$(mktemp -d /tmp/cell-package.XXXXXX)"
trap 'rm -rf "$scratch"' EXIT
prefix="$scratch/prefix"

cmake --install "$build_dir" --prefix "$prefix" > "$scratch/install.log"
config="$prefix/lib/cmake/cell/cellConfig.cmake"
for f in "$config" "$prefix/lib/cmake/cell/cellConfigVersion.cmake" "$prefix/lib/cmake/cell/cellTargets.cmake" \
         "$prefix/include/cell/control/c_surface.hpp" "$prefix/include/cell/msg/cell.h"; do
  [[ -f $f ]] || { echo "find_package.sh: not installed: ${f#$prefix/}"; exit 1; }
done
if grep -rlF -e "$build_dir" -e "$source_dir" "$prefix/lib/cmake/cell"; then
  echo "find_package.sh: the installed package names the build or source tree (files above)"
  exit 1
fi

cmake -S "$source_dir/tests/package/consumer" -B "$scratch/consumer" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" \
      > "$scratch/consumer.log" 2>&1 || { cat "$scratch/consumer.log"; echo "find_package.sh: find_package(cell) failed"; exit 1; }
cmake --build "$scratch/consumer" > "$scratch/consumer-build.log" 2>&1 \
  || { cat "$scratch/consumer-build.log"; echo "find_package.sh: the consumer did not build"; exit 1; }
"$scratch/consumer/c_surface_step"

# a version the package does not offer is refused
mkdir -p "$scratch/newer"
sed 's/find_package(cell 0.1 REQUIRED)/find_package(cell 9.0 REQUIRED)/' "$source_dir/tests/package/consumer/CMakeLists.txt" \
  > "$scratch/newer/CMakeLists.txt"
cp "$source_dir/tests/package/consumer/c_surface_step.cpp" "$scratch/newer/"
if cmake -S "$scratch/newer" -B "$scratch/newer/build" -DCMAKE_PREFIX_PATH="$prefix" > "$scratch/newer.log" 2>&1; then
  echo "find_package.sh: find_package(cell 9.0) succeeded against version 0.1"
  exit 1
fi

# without the simulator
cmake -S "$source_dir" -B "$scratch/no-mujoco" -G Ninja -DCELL_WITH_MUJOCO=OFF > "$scratch/no-mujoco.log" 2>&1 \
  || { cat "$scratch/no-mujoco.log"; echo "find_package.sh: CELL_WITH_MUJOCO=OFF does not configure"; exit 1; }
if grep -q "mujoco" "$scratch/no-mujoco/CMakeCache.txt" && grep -q "^mujoco_DIR:PATH=/" "$scratch/no-mujoco/CMakeCache.txt"; then
  echo "find_package.sh: CELL_WITH_MUJOCO=OFF still looked for MuJoCo"
  exit 1
fi
if ninja -C "$scratch/no-mujoco" -t targets all | grep -q "^services/cell-sim:"; then
  echo "find_package.sh: CELL_WITH_MUJOCO=OFF still builds cell-sim"
  exit 1
fi
cmake --build "$scratch/no-mujoco" --target cell_driver_factory > "$scratch/no-mujoco-build.log" 2>&1 \
  || { tail -30 "$scratch/no-mujoco-build.log"; echo "find_package.sh: the driver factory does not build without MuJoCo"; exit 1; }
echo "find_package.sh: installed, found, built and ran the consumer; CELL_WITH_MUJOCO=OFF builds the drivers"
