# Finds the Debian-packaged dependencies. Each is found once here and linked per target (no global include
# directories), so a layer sees only what it links (docs/architecture.md).
if(IRBNAV_BARE_METAL)
  # find_package cannot search the host in the bare-metal toolchain's ONLY mode; Eigen is header-only and
  # architecture-independent, so its host headers serve the firmware too.
  if(NOT EXISTS /usr/include/eigen3/Eigen/Core)
    message(FATAL_ERROR "Eigen 3 headers not found in /usr/include/eigen3: run scripts/install-deps.sh")
  endif()
  add_library(Eigen3::Eigen INTERFACE IMPORTED)
  set_target_properties(Eigen3::Eigen PROPERTIES INTERFACE_INCLUDE_DIRECTORIES /usr/include/eigen3)
  # Mark it SYSTEM so that Eigen's own warnings do not trip -Werror.
  set_target_properties(Eigen3::Eigen PROPERTIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES /usr/include/eigen3)
  return()
endif()

find_package(Eigen3 3.3 REQUIRED CONFIG)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SERIALPORT REQUIRED IMPORTED_TARGET libserialport)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)
# HMAC-SHA256 of the fix link (platform/posix only).
pkg_check_modules(NETTLE REQUIRED IMPORTED_TARGET nettle)
find_package(CLI11 CONFIG REQUIRED)
find_package(fmt CONFIG REQUIRED)
find_package(nlohmann_json 3.10 CONFIG REQUIRED)
if(IRBNAV_BUILD_TESTS)
  # Debian 12's CppUTestConfig.cmake computes a wrong prefix (/usr/lib/include): use its pkg-config file.
  pkg_check_modules(CPPUTEST REQUIRED IMPORTED_TARGET cpputest)
endif()
if(IRBNAV_BUILD_BENCH)
  find_package(benchmark CONFIG REQUIRED)
endif()
