# Cross build for a 64-bit ARM robot PC (Debian arm64) with Debian's cross toolchain:
#   ./scripts/dev cross aarch64        (installs the compiler, qemu-user and the :arm64 packages)
#   cmake -S . -B build-aarch64 -G Ninja -DCMAKE_TOOLCHAIN_FILE=toolchains/aarch64-linux-gnu.cmake
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(ROBOT_CROSS_TRIPLET aarch64-linux-gnu)
set(ROBOT_CROSS_DEB_ARCH arm64)
set(ROBOT_CROSS_QEMU qemu-aarch64)
# Debian arm64's baseline (ARMv8.0-A: Raspberry Pi 3/4, Jetson, i.MX8 and newer all run it).
set(ROBOT_CROSS_ARCH_FLAGS "-march=armv8-a")
include(${CMAKE_CURRENT_LIST_DIR}/debian-cross.cmake)
