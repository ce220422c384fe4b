#include "microsteer/coils/DeviceListing.h"

#include <libusb-1.0/libusb.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>

namespace microsteer::coils {

namespace {

namespace fs = std::filesystem;

std::string readLine(const fs::path& p) {
    std::ifstream in(p);
    std::string s;
    std::getline(in, s);
    return s;
}

// The USB device directory above a tty's interface in sysfs, if it is a USB tty.
std::string usbDescription(const std::string& name) {
    std::error_code ec;
    fs::path dev = fs::canonical(fs::path("/sys/class/tty") / name / "device", ec);
    if (ec)
        return {};
    for (int up = 0; up < 4 && !dev.empty(); ++up, dev = dev.parent_path()) {
        if (fs::exists(dev / "idVendor", ec)) {
            std::string d = "USB " + readLine(dev / "idVendor") + ":" + readLine(dev / "idProduct");
            for (const char* f : {"manufacturer", "product", "serial"}) {
                const std::string v = readLine(dev / f);
                if (!v.empty())
                    d += std::string(" ") + f + "=\"" + v + "\"";
            }
            return d;
        }
    }
    return {};
}

std::string stringDescriptor(libusb_device_handle* h, std::uint8_t index) {
    if (index == 0)
        return {};
    std::array<unsigned char, 256> buf{};
    const int n =
        libusb_get_string_descriptor_ascii(h, index, buf.data(), static_cast<int>(buf.size()));
    return n > 0 ? std::string(reinterpret_cast<char*>(buf.data()), static_cast<std::size_t>(n))
                 : std::string{};
}

bool hasCdcAcm(libusb_device* d) {
    libusb_config_descriptor* config = nullptr;
    if (libusb_get_active_config_descriptor(d, &config) != 0)
        return false;
    bool acm = false;
    for (int i = 0; i < config->bNumInterfaces; ++i) {
        const libusb_interface& iface = config->interface[i];
        for (int a = 0; a < iface.num_altsetting; ++a) {
            acm |= iface.altsetting[a].bInterfaceClass == 0x02 &&
                   iface.altsetting[a].bInterfaceSubClass == 0x02;
        }
    }
    libusb_free_config_descriptor(config);
    return acm;
}

}  // namespace

std::vector<SerialPortInfo> listSerialPorts() {
    std::vector<SerialPortInfo> ports;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator("/dev", ec)) {
        const std::string name = entry.path().filename().string();
        // ttyS* are legacy UARTs that exist whether or not anything is wired to them: only the
        // ones sysfs backs with a real driver other than the generic placeholder are listed.
        const bool usb = name.starts_with("ttyACM") || name.starts_with("ttyUSB");
        const bool other = name.starts_with("ttyAMA") || name.starts_with("rfcomm");
        if (!usb && !other)
            continue;
        ports.push_back({entry.path().string(), usbDescription(name)});
    }
    std::sort(ports.begin(), ports.end(),
              [](const SerialPortInfo& a, const SerialPortInfo& b) { return a.path < b.path; });
    return ports;
}

UsbListing listUsbDevices() {
    UsbListing listing;
    libusb_context* ctx = nullptr;
    if (const int r = libusb_init(&ctx); r != 0) {
        listing.message = std::string("no USB bus here (libusb: ") + libusb_strerror(r) + ")";
        return listing;
    }
    libusb_device** list = nullptr;
    const ssize_t count = libusb_get_device_list(ctx, &list);
    if (count < 0) {
        listing.message = std::string("no USB bus here (libusb: ") +
                          libusb_strerror(static_cast<int>(count)) + ")";
        libusb_exit(ctx);
        return listing;
    }
    listing.bus_available = true;
    for (ssize_t i = 0; i < count; ++i) {
        libusb_device_descriptor desc{};
        if (libusb_get_device_descriptor(list[i], &desc) != 0)
            continue;
        if (desc.bDeviceClass == LIBUSB_CLASS_HUB)
            continue;  // root hubs are not amplifiers
        UsbDeviceInfo info;
        info.vendor_id = desc.idVendor;
        info.product_id = desc.idProduct;
        info.cdc_acm = hasCdcAcm(list[i]);
        libusb_device_handle* h = nullptr;
        if (const int r = libusb_open(list[i], &h); r == 0) {
            info.manufacturer = stringDescriptor(h, desc.iManufacturer);
            info.product = stringDescriptor(h, desc.iProduct);
            info.serial = stringDescriptor(h, desc.iSerialNumber);
            libusb_close(h);
        } else {
            info.note = std::string("strings unreadable: ") + libusb_strerror(r) +
                        " (permissions: see the udev rule in docs/protocol.md)";
        }
        listing.devices.push_back(std::move(info));
    }
    libusb_free_device_list(list, 1);
    libusb_exit(ctx);
    if (listing.devices.empty())
        listing.message = "USB bus present, no devices besides hubs";
    return listing;
}

}  // namespace microsteer::coils
