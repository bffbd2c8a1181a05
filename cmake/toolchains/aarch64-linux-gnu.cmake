# Cross build for the rig's aarch64 Linux board (Debian's g++-aarch64-linux-gnu + arm64 multiarch libraries).
# Tests run under qemu-aarch64 user mode through CMAKE_CROSSCOMPILING_EMULATOR (binfmt_misc is not mounted
# on the build machines, so an aarch64 binary cannot be executed directly). See docs/presets.md.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
# Debian 12 ships no aarch64-linux-gnu-pkg-config wrapper: point pkg-config at the multiarch .pc files.
set(ENV{PKG_CONFIG_LIBDIR} "/usr/lib/aarch64-linux-gnu/pkgconfig:/usr/share/pkgconfig")
# No `-L /usr/aarch64-linux-gnu`: that sysroot's libc (libc6-arm64-cross 2.36-8cross1) differs from the
# multiarch libc6:arm64 (2.36-9+deb12u*) the binaries link against, and with it every program that starts a
# thread hangs before main. Without -L, qemu resolves the multiarch /lib/aarch64-linux-gnu (installed by
# scripts/install-deps.sh).
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64)
