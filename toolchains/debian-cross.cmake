# Shared part of the Debian cross toolchain files (aarch64-linux-gnu.cmake, arm-linux-gnueabihf.cmake):
# Debian's cross compiler g++-<triplet>, the target's libraries from Debian's multiarch
# (`dpkg --add-architecture <deb-arch>`, the :<deb-arch> -dev packages in /usr/lib/<triplet>), and
# qemu-user to run the tests. `scripts/dev cross <arch>` installs all of it (scripts/packages-cross.txt).
#
# In: ROBOT_CROSS_TRIPLET (aarch64-linux-gnu), ROBOT_CROSS_DEB_ARCH (arm64), ROBOT_CROSS_QEMU
# (qemu-aarch64), ROBOT_CROSS_ARCH_FLAGS (the one set of architecture flags of the build).
# Optional cache variable ROBOT_CROSS_SYSROOT: a directory with the files of the :<deb-arch> packages
# that cannot be installed beside the host's (scripts/dev unpacks them there), searched like /.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_C_COMPILER ${ROBOT_CROSS_TRIPLET}-gcc)
set(CMAKE_CXX_COMPILER ${ROBOT_CROSS_TRIPLET}-g++)
set(CMAKE_LIBRARY_ARCHITECTURE ${ROBOT_CROSS_TRIPLET})

# The architecture flags, here and nowhere else (no component sets -march; every library and the
# test binaries get the same ones).
set(CMAKE_C_FLAGS_INIT "${ROBOT_CROSS_ARCH_FLAGS}")
set(CMAKE_CXX_FLAGS_INIT "${ROBOT_CROSS_ARCH_FLAGS}")

# Find the target's libraries only: Debian's cross libc (/usr/<triplet>), the multiarch packages
# (/usr/lib/<triplet>, headers in /usr/include), then the unpacked ones. Programs (ccache, the
# fake GigE camera, node) are the host's.
set(CMAKE_FIND_ROOT_PATH /usr/${ROBOT_CROSS_TRIPLET} /)
if(ROBOT_CROSS_SYSROOT)
  list(PREPEND CMAKE_FIND_ROOT_PATH "${ROBOT_CROSS_SYSROOT}")  # their CMake configs name their headers
endif()
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES ROBOT_CROSS_SYSROOT ROBOT_CROSS_TRIPLET ROBOT_CROSS_DEB_ARCH
  ROBOT_CROSS_QEMU ROBOT_CROSS_ARCH_FLAGS)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# pkg-config: the target's .pc files only (aravis-0.8, libgpiod, libusb-1.0, ...).
set(_pc /usr/lib/${ROBOT_CROSS_TRIPLET}/pkgconfig /usr/share/pkgconfig)
if(ROBOT_CROSS_SYSROOT)
  list(PREPEND _pc "${ROBOT_CROSS_SYSROOT}/usr/lib/${ROBOT_CROSS_TRIPLET}/pkgconfig")
endif()
string(REPLACE ";" ":" _pc "${_pc}")
set(ENV{PKG_CONFIG_LIBDIR} "${_pc}")
unset(ENV{PKG_CONFIG_PATH})

# Test binaries (and gtest_discover_tests at build time) run under qemu-user on the target's own
# runtime from Debian's multiarch packages: the dynamic loader, libc6, libstdc++6 and libgcc-s1 of
# <deb-arch> in /lib/<triplet> (scripts/packages-cross.txt), which is what a Debian robot runs, one
# glibc with the :<deb-arch> libraries. Not `-L /usr/<triplet>`: that takes the loader from the cross
# toolchain's libc6-<arch>-cross (2.36-8cross1) while libc.so.6 is still found in /lib/<triplet>
# (libc6:<deb-arch>, 2.36-9+deb12uN, pulled in by the -dev packages); the two halves of a mismatched
# glibc share private structures, and every pthread_create spun forever in the stack cache list
# (robotd right after blocking its signals, any test that starts a thread).
find_program(ROBOT_CROSS_QEMU_PROGRAM ${ROBOT_CROSS_QEMU})
if(ROBOT_CROSS_QEMU_PROGRAM)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${ROBOT_CROSS_QEMU_PROGRAM} -L /)
endif()

# CPack: the Debian architecture of the package (dpkg --print-architecture would say the host's).
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${ROBOT_CROSS_DEB_ARCH})
