# Cross build for 64-bit ARM Linux (controller boards, Raspberry Pi 4/5, Jetson, i.MX8) with
# Debian's cross compiler and Debian multiarch: the target's libraries are the arm64 builds
# of the same packages, installed beside the host's (ci/install-deps --aarch64):
#   dpkg --add-architecture arm64 && apt-get install g++-aarch64-linux-gnu libhwy-dev:arm64 ...
# Of the header-only ones, Boost and CGAL come as arm64 packages too (their CMake
# configurations live in lib/aarch64-linux-gnu); Eigen, nlohmann-json and CLI11 are found
# through their architecture-independent configurations (share/).
# Used by the 'aarch64' presets (CMakePresets.json).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)

set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)

# Tests and test discovery run the target's binaries under user-mode emulation: ctest works
# unchanged. The emulated loader and glibc are the multiarch libc6:arm64 at their own paths
# (/lib/ld-linux-aarch64.so.1, /lib/aarch64-linux-gnu). Not "-L /usr/aarch64-linux-gnu":
# that mixes the cross toolchain's glibc with the multiarch libraries, and the first thread
# a program starts never runs (seen with qemu 7.2 and glibc 2.36).
find_program(NURBS_QEMU_AARCH64 qemu-aarch64)
if(NURBS_QEMU_AARCH64)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${NURBS_QEMU_AARCH64})
endif()

# Libraries and package configurations are searched in lib/aarch64-linux-gnu (the library
# architecture above) before lib/; programs (qemu, objdump) are the host's.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
# pkg-config (FindOpenSSL asks it first) reads the target's .pc files, not the host's: else
# it hands the x86-64 libcrypto to the arm64 link.
set(ENV{PKG_CONFIG_LIBDIR} "/usr/lib/aarch64-linux-gnu/pkgconfig:/usr/share/pkgconfig")

# install(RUNTIME_DEPENDENCY_SET) (the bundle target, cmake/bundle.cmake) reads the target's
# ELF files with the target's objdump.
set(CMAKE_GET_RUNTIME_DEPENDENCIES_PLATFORM "linux+elf")
set(CMAKE_GET_RUNTIME_DEPENDENCIES_TOOL "objdump")
set(CMAKE_GET_RUNTIME_DEPENDENCIES_COMMAND "aarch64-linux-gnu-objdump")
