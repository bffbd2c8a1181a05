#pragma once
/// @file
/// Discovery of MicroStrain inertial sensors on USB (docs/mip-protocol.md §7), over libusb for the
/// enumeration only: the kernel's cdc_acm driver owns the interface, so I/O goes through the tty found here.
/// Matches vendor 0x199B ("MicroStrain, Inc.", any product; the GX3-35 has been seen as 199b:3d65) and the
/// STMicroelectronics VCP 0483:5740 when its product string is "Lord Inertial Sensor". Each device's tty is
/// found through sysfs (/sys/bus/usb/devices/<bus>-<ports>:<cfg>.<if>/tty/ttyACM*); /dev/serial/by-id names
/// containing "microstrain" are listed too (SDK1's rule) in case sysfs is not mounted.

#include <cstdint>
#include <string>
#include <vector>

namespace irbnav::platform::posix {

inline constexpr std::uint16_t kMicroStrainVendorId = 0x199B;

struct UsbDeviceInfo {
  std::uint16_t vendor_id = 0, product_id = 0;
  std::uint8_t bus = 0, address = 0;
  std::string product;   ///< USB product string (empty if it could not be read: see `note`).
  std::string serial;    ///< USB serial number string.
  std::string tty;       ///< /dev/ttyACM* (empty if not found).
  std::string note;      ///< Why a string is missing (for example no permission to open the device).
};

struct UsbDiscovery {
  std::vector<UsbDeviceInfo> devices;
  std::vector<std::string> by_id;  ///< /dev/serial/by-id entries naming MicroStrain.
  std::string error;               ///< libusb could not start (the list is then empty).
};

/// Enumerates now. Never throws; an unusable libusb is reported in `error`.
UsbDiscovery discoverMicroStrainDevices();

}  // namespace irbnav::platform::posix
