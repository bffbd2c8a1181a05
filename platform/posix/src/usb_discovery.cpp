#include "irbnav/platform/posix/usb_discovery.hpp"

#include <dirent.h>

#include <cstring>

#include <libusb.h>

namespace irbnav::platform::posix {

namespace {

std::vector<std::string> listDir(const std::string& dir) {
  std::vector<std::string> out;
  DIR* d = ::opendir(dir.c_str());
  if (d == nullptr) return out;
  while (dirent* e = ::readdir(d)) {
    if (e->d_name[0] != '.') out.emplace_back(e->d_name);
  }
  ::closedir(d);
  return out;
}

// /sys/bus/usb/devices/<bus>-<p1>.<p2>...:<cfg>.<iface>/tty/<ttyACMn>
std::string ttyOf(libusb_device* dev) {
  std::uint8_t ports[8];
  const int n = libusb_get_port_numbers(dev, ports, sizeof ports);
  if (n <= 0) return {};
  std::string name = std::to_string(libusb_get_bus_number(dev)) + "-";
  for (int i = 0; i < n; ++i) name += (i ? "." : "") + std::to_string(ports[i]);
  for (const std::string& entry : listDir("/sys/bus/usb/devices")) {
    if (entry.rfind(name + ":", 0) != 0) continue;
    for (const std::string& tty : listDir("/sys/bus/usb/devices/" + entry + "/tty")) return "/dev/" + tty;
  }
  return {};
}

std::string stringDescriptor(libusb_device_handle* h, std::uint8_t index) {
  if (h == nullptr || index == 0) return {};
  unsigned char buf[256] = {};
  const int n = libusb_get_string_descriptor_ascii(h, index, buf, sizeof buf);
  return n > 0 ? std::string(reinterpret_cast<char*>(buf), static_cast<std::size_t>(n)) : std::string();
}

}  // namespace

UsbDiscovery discoverMicroStrainDevices() {
  UsbDiscovery out;
  for (const std::string& e : listDir("/dev/serial/by-id")) {
    std::string lower = e;
    for (char& c : lower) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
    if (lower.find("microstrain") != std::string::npos) out.by_id.push_back("/dev/serial/by-id/" + e);
  }
  libusb_context* ctx = nullptr;
  const int rc = libusb_init(&ctx);
  if (rc != 0) {
    out.error = std::string("libusb_init failed: ") + libusb_error_name(rc);
    return out;
  }
  libusb_device** list = nullptr;
  const ssize_t count = libusb_get_device_list(ctx, &list);
  for (ssize_t i = 0; i < count; ++i) {
    libusb_device* dev = list[i];
    libusb_device_descriptor desc{};
    if (libusb_get_device_descriptor(dev, &desc) != 0) continue;
    const bool microstrain = desc.idVendor == kMicroStrainVendorId;
    const bool st_vcp = desc.idVendor == 0x0483 && desc.idProduct == 0x5740;
    if (!microstrain && !st_vcp) continue;
    UsbDeviceInfo info;
    info.vendor_id = desc.idVendor;
    info.product_id = desc.idProduct;
    info.bus = libusb_get_bus_number(dev);
    info.address = libusb_get_device_address(dev);
    libusb_device_handle* h = nullptr;
    const int open_rc = libusb_open(dev, &h);
    if (open_rc == 0) {
      info.product = stringDescriptor(h, desc.iProduct);
      info.serial = stringDescriptor(h, desc.iSerialNumber);
      libusb_close(h);
      if (info.product.empty() && desc.iProduct != 0) info.note = "strings not readable (control transfer failed)";
    } else {
      info.note = std::string("strings not readable: ") + libusb_error_name(open_rc) +
                  (open_rc == LIBUSB_ERROR_ACCESS ? " (a udev rule granting access to 199b:* fixes this)" : "");
    }
    // The ST VCP is shared by many products: only the one naming itself a Lord sensor is ours (docs/mip-protocol.md §7).
    if (st_vcp && info.product != "Lord Inertial Sensor") continue;
    info.tty = ttyOf(dev);
    out.devices.push_back(info);
  }
  if (list != nullptr) libusb_free_device_list(list, 1);
  libusb_exit(ctx);
  return out;
}

}  // namespace irbnav::platform::posix
