# Cross build for a 32-bit ARM robot PC (Debian armhf) with Debian's cross toolchain:
#   ./scripts/dev cross armhf          (installs the compiler, qemu-user and the :armhf packages)
set(CMAKE_SYSTEM_PROCESSOR armv7l)
set(ROBOT_CROSS_TRIPLET arm-linux-gnueabihf)
set(ROBOT_CROSS_DEB_ARCH armhf)
set(ROBOT_CROSS_QEMU qemu-arm)
# Debian armhf's baseline: ARMv7-A, Thumb-2, VFPv3-D16, hard-float ABI.
set(ROBOT_CROSS_ARCH_FLAGS "-march=armv7-a -mthumb -mfpu=vfpv3-d16 -mfloat-abi=hard")
include(${CMAKE_CURRENT_LIST_DIR}/debian-cross.cmake)
