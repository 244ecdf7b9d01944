#!/usr/bin/env bash
# Builds redmill and runs every test: the Release suite (warnings as errors), the unit suite under
# AddressSanitizer + UndefinedBehaviorSanitizer, the fuzz targets for a fixed number of runs, a
# consumer of the installed package, and the format check. Installs the Debian packages it needs
# first. Usage: bash scripts/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
jobs=${REDMILL_JOBS:-$(nproc)}
step() { printf '\n== %s (%ss)\n' "$1" "$SECONDS"; }

step "install Debian packages"
bash scripts/install-deps.sh

step "Release build (-Werror)"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DREDMILL_WERROR=ON
cmake --build build -j "$jobs"

step "Release tests"
(cd build && ctest -j "$jobs" --output-on-failure --timeout 900)

step "the README's demo command, twice (the second run replaces the first's results)"
bash scripts/demo.sh build/demo-out > build/demo-run1.log
bash scripts/demo.sh build/demo-out > build/demo-run2.log
test -s build/demo-out/plan.csv && test -s build/demo-out/summary.json

step "AddressSanitizer + UndefinedBehaviorSanitizer build"
# Without MPI (docs/mpi.md): OpenMPI's own start-up allocations are LeakSanitizer noise, the runs
# over ranks are slow tests (not built here), the planner's sharing is tested without MPI
# (tests/planner/process_group_test.cpp), and this tree runs the no-MPI build's refusal test.
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DREDMILL_WERROR=ON \
  -DREDMILL_SANITIZE=ON -DREDMILL_BUILD_BENCHMARKS=OFF -DREDMILL_BUILD_SLOW_TESTS=OFF -DREDMILL_MPI=OFF \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG"
cmake --build build-asan -j "$jobs"

step "unit tests under the sanitizers"
# urdfdom (not redmill) leaks the links of a malformed URDF whose parents form a loop (a
# regression test reads one): suppressed as in the fuzz runs (fuzz/lsan.supp, docs/reliability.md).
(cd build-asan && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
  LSAN_OPTIONS=suppressions="$root/fuzz/lsan.supp":print_suppressions=0 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 REDMILL_TEST_COUNT=${REDMILL_ASAN_TEST_COUNT:-20} \
  ctest -j "$jobs" -L unit --output-on-failure --timeout 900)

step "fuzz targets, a fixed number of runs each (clang-14, ASan + UBSan; scripts/fuzz.sh)"
REDMILL_JOBS="$jobs" REDMILL_FUZZ_BUILD="$root/build/fuzz-ci" REDMILL_FUZZ_FLAGS="-O0" \
  bash scripts/fuzz.sh --runs "${REDMILL_FUZZ_RUNS:-3000}" --hdf5-runs "${REDMILL_FUZZ_HDF5_RUNS:-400}"

step "install, move the installed tree (relocatable), build a consumer against it"
staged="$root/build/install-staged"
prefix="$root/build/install-moved"
rm -rf "$staged" "$prefix" build/consumer
cmake --install build --prefix "$staged" > /dev/null
mv "$staged" "$prefix"
"$prefix/bin/redmill" --version
cmake -S tests/consumer -B build/consumer -G Ninja -DCMAKE_PREFIX_PATH="$prefix"
cmake --build build/consumer
./build/consumer/redmill_consumer

step "clang-format check"
git ls-files '*.cpp' '*.hpp' | xargs clang-format --dry-run --Werror

step "all tests passed"
