#include "microsteer/coils/LibusbCdcTransport.h"

#include <libusb-1.0/libusb.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cstdio>

namespace microsteer::coils {

namespace {

constexpr std::uint8_t kClassComm = 0x02;
constexpr std::uint8_t kSubclassAcm = 0x02;
constexpr std::uint8_t kClassData = 0x0A;
constexpr std::uint8_t kSetLineCoding = 0x20;
constexpr std::uint8_t kSetControlLineState = 0x22;
constexpr std::uint8_t kClassInterfaceOut = 0x21;  // host-to-device, class, interface

std::optional<std::uint16_t> parseHex16(std::string_view s) {
    std::uint16_t v = 0;
    if (s.empty() || s.size() > 4)
        return std::nullopt;
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v, 16);
    if (ec != std::errc{} || p != s.data() + s.size())
        return std::nullopt;
    return v;
}

std::string hex4(std::uint16_t v) {
    std::array<char, 8> buf{};
    std::snprintf(buf.data(), buf.size(), "%04x", v);
    return buf.data();
}

int LIBUSB_CALL hotplugLeft(libusb_context*, libusb_device*, libusb_hotplug_event, void* user) {
    static_cast<LibusbCdcTransport*>(user)->markUnplugged();
    return 0;  // stay registered; deregistered in the destructor
}

}  // namespace

Result<UsbDeviceId> UsbDeviceId::parse(const std::string& text) {
    const std::size_t c1 = text.find(':');
    const std::size_t c2 = c1 == std::string::npos ? std::string::npos : text.find(':', c1 + 1);
    const auto vid = parseHex16(std::string_view(text).substr(0, c1));
    const auto pid = c1 == std::string::npos
                         ? std::nullopt
                         : parseHex16(std::string_view(text).substr(c1 + 1, c2 - c1 - 1));
    if (!vid || !pid) {
        return makeError(ErrorCategory::InvalidArgument,
                         "bad USB id '" + text +
                             "': expected VID:PID[:serial] in hex, e.g. "
                             "2341:0043 (microsteer-cli list-devices shows them)");
    }
    UsbDeviceId id{*vid, *pid, std::nullopt};
    if (c2 != std::string::npos && c2 + 1 < text.size())
        id.serial = text.substr(c2 + 1);
    return id;
}

std::string UsbDeviceId::describe() const {
    return hex4(vendor_id) + ":" + hex4(product_id) + (serial ? ":" + *serial : "");
}

LibusbCdcTransport::LibusbCdcTransport() = default;

LibusbCdcTransport::~LibusbCdcTransport() {
    if (hotplug_registered_)
        libusb_hotplug_deregister_callback(context_, hotplug_handle_);
    if (handle_ != nullptr) {
        for (const auto& [iface, detached] : {std::pair{data_interface_, data_detached_},
                                              std::pair{control_interface_, control_detached_}}) {
            if (iface < 0)
                continue;
            libusb_release_interface(handle_, iface);
            if (detached)
                libusb_attach_kernel_driver(handle_, iface);
        }
        libusb_close(handle_);
    }
    if (context_ != nullptr)
        libusb_exit(context_);
}

Result<std::unique_ptr<LibusbCdcTransport>> LibusbCdcTransport::open(const UsbDeviceId& id,
                                                                     std::uint32_t baud) {
    auto t = std::make_unique<LibusbCdcTransport>();
    t->id_ = id;
    t->baud_ = baud;
    if (const int r = libusb_init(&t->context_); r != 0) {
        t->context_ = nullptr;
        return makeError(ErrorCategory::Disconnected,
                         std::string("libusb cannot start (no USB bus on this machine?): ") +
                             libusb_strerror(r));
    }
    // On a failure `t` goes, and its destructor releases what was claimed so far.
    if (Result<void> r = t->openMatchingDevice(); !r)
        return r.error();
    if (Result<void> r = t->findCdcInterfaces(); !r)
        return r.error();
    if (Result<void> r = t->claimInterfaces(); !r)
        return r.error();
    if (Result<void> r = t->setLineCodingAndDtr(); !r)
        return r.error();
    t->watchForUnplug();
    return t;
}

// The first device with the id's vendor, product (and serial, if given) that opens.
Result<void> LibusbCdcTransport::openMatchingDevice() {
    const UsbDeviceId& id = id_;
    libusb_device** list = nullptr;
    const ssize_t count = libusb_get_device_list(context_, &list);
    std::string seen;
    for (ssize_t i = 0; i < count && handle_ == nullptr; ++i) {
        libusb_device_descriptor desc{};
        if (libusb_get_device_descriptor(list[i], &desc) != 0)
            continue;
        if (desc.idVendor != id.vendor_id || desc.idProduct != id.product_id)
            continue;
        libusb_device_handle* h = nullptr;
        if (const int r = libusb_open(list[i], &h); r != 0) {
            seen = std::string(" (found it but cannot open it: ") + libusb_strerror(r) +
                   "; check the udev rules / permissions)";
            continue;
        }
        if (id.serial) {
            std::array<unsigned char, 256> s{};
            const int n = desc.iSerialNumber == 0
                              ? -1
                              : libusb_get_string_descriptor_ascii(h, desc.iSerialNumber, s.data(),
                                                                   static_cast<int>(s.size()));
            if (n < 0 || std::string(reinterpret_cast<char*>(s.data()),
                                     static_cast<std::size_t>(n)) != *id.serial) {
                libusb_close(h);
                continue;
            }
        }
        handle_ = h;
    }
    if (count >= 0)
        libusb_free_device_list(list, 1);
    if (handle_ == nullptr) {
        return makeError(ErrorCategory::Disconnected,
                         "no USB device " + id.describe() + seen +
                             " (microsteer-cli list-devices shows what is plugged in)");
    }
    return {};
}

// Finds the CDC control interface and its data interface with the two bulk endpoints.
Result<void> LibusbCdcTransport::findCdcInterfaces() {
    libusb_config_descriptor* config = nullptr;
    if (const int r = libusb_get_active_config_descriptor(libusb_get_device(handle_), &config);
        r != 0) {
        return makeError(ErrorCategory::Fatal,
                         std::string("cannot read the USB configuration of ") + id_.describe() +
                             ": " + libusb_strerror(r));
    }
    for (int i = 0; i < config->bNumInterfaces; ++i) {
        const libusb_interface& iface = config->interface[i];
        if (iface.num_altsetting < 1)
            continue;
        const libusb_interface_descriptor& alt = iface.altsetting[0];
        if (alt.bInterfaceClass == kClassComm && alt.bInterfaceSubClass == kSubclassAcm) {
            control_interface_ = alt.bInterfaceNumber;
        }
        if (alt.bInterfaceClass == kClassData) {
            for (int e = 0; e < alt.bNumEndpoints; ++e) {
                const libusb_endpoint_descriptor& ep = alt.endpoint[e];
                if ((ep.bmAttributes & 0x03) != LIBUSB_TRANSFER_TYPE_BULK)
                    continue;
                if (ep.bEndpointAddress & LIBUSB_ENDPOINT_IN) {
                    endpoint_in_ = ep.bEndpointAddress;
                    in_packet_size_ = std::max<std::uint16_t>(ep.wMaxPacketSize, 8);
                } else {
                    endpoint_out_ = ep.bEndpointAddress;
                }
            }
            data_interface_ = alt.bInterfaceNumber;
        }
    }
    libusb_free_config_descriptor(config);
    if (control_interface_ < 0 || data_interface_ < 0 || endpoint_in_ == 0 || endpoint_out_ == 0) {
        return makeError(ErrorCategory::InvalidArgument,
                         "USB device " + id_.describe() +
                             " is not a CDC-ACM device (no ACM control + bulk data interface); "
                             "if it shows up as /dev/ttyUSB*, open it with tty: instead");
    }
    return {};
}

// Both interfaces, from the kernel's cdc_acm if it holds them (given back on close).
Result<void> LibusbCdcTransport::claimInterfaces() {
    for (auto [iface, detached] : {std::pair{control_interface_, &control_detached_},
                                   std::pair{data_interface_, &data_detached_}}) {
        if (libusb_kernel_driver_active(handle_, iface) == 1) {
            if (const int r = libusb_detach_kernel_driver(handle_, iface); r != 0) {
                return makeError(ErrorCategory::Fatal,
                                 std::string("cannot detach the kernel driver from ") +
                                     id_.describe() + ": " + libusb_strerror(r));
            }
            *detached = true;
        }
        if (const int r = libusb_claim_interface(handle_, iface); r != 0) {
            return makeError(ErrorCategory::Fatal, std::string("cannot claim interface ") +
                                                       std::to_string(iface) + " of " +
                                                       id_.describe() + ": " + libusb_strerror(r) +
                                                       " (another program uses it?)");
        }
    }
    return {};
}

Result<void> LibusbCdcTransport::setLineCodingAndDtr() {
    const std::uint32_t baud = baud_;
    // SET_LINE_CODING: dwDTERate (LE u32), 1 stop bit, no parity, 8 data bits.
    std::array<unsigned char, 7> coding{static_cast<unsigned char>(baud & 0xFF),
                                        static_cast<unsigned char>((baud >> 8) & 0xFF),
                                        static_cast<unsigned char>((baud >> 16) & 0xFF),
                                        static_cast<unsigned char>((baud >> 24) & 0xFF),
                                        0,
                                        0,
                                        8};
    const auto wIndex = static_cast<std::uint16_t>(control_interface_);
    if (const int r = libusb_control_transfer(handle_, kClassInterfaceOut, kSetLineCoding, 0,
                                              wIndex, coding.data(), coding.size(), 1000);
        r < 0) {
        return makeError(ErrorCategory::Fatal, std::string("SET_LINE_CODING refused by ") +
                                                   id_.describe() + ": " + libusb_strerror(r));
    }
    // DTR|RTS: many Arduino-style boards only send once DTR is asserted.
    if (const int r = libusb_control_transfer(handle_, kClassInterfaceOut, kSetControlLineState,
                                              0x0003, wIndex, nullptr, 0, 1000);
        r < 0) {
        return makeError(ErrorCategory::Fatal, std::string("SET_CONTROL_LINE_STATE refused by ") +
                                                   id_.describe() + ": " + libusb_strerror(r));
    }
    return {};
}

// Where libusb can tell, an unplug is noticed at once instead of at the next transfer.
void LibusbCdcTransport::watchForUnplug() {
    if (libusb_has_capability(LIBUSB_CAP_HAS_HOTPLUG) != 0) {
        const int r = libusb_hotplug_register_callback(
            context_, LIBUSB_HOTPLUG_EVENT_DEVICE_LEFT, LIBUSB_HOTPLUG_NO_FLAGS, id_.vendor_id,
            id_.product_id, LIBUSB_HOTPLUG_MATCH_ANY, hotplugLeft, this, &hotplug_handle_);
        hotplug_registered_ = r == LIBUSB_SUCCESS;
    }
}

std::string LibusbCdcTransport::describe() const {
    return "usb " + id_.describe() + " @ " + std::to_string(baud_) + " baud";
}

Error LibusbCdcTransport::transferError(const char* what, int code, std::uint8_t endpoint) {
    if (code == LIBUSB_ERROR_NO_DEVICE || code == LIBUSB_ERROR_IO) {
        unplugged_.store(true);
        return makeError(ErrorCategory::Disconnected, "USB device " + id_.describe() + " " + what +
                                                          ": " + libusb_strerror(code) +
                                                          " (unplugged? reconnect and reopen)");
    }
    if (code == LIBUSB_ERROR_PIPE) {
        libusb_clear_halt(handle_, endpoint);
    }
    return makeError(ErrorCategory::Transient,
                     "USB device " + id_.describe() + " " + what + ": " + libusb_strerror(code));
}

Result<void> LibusbCdcTransport::write(std::span<const std::uint8_t> bytes,
                                       std::chrono::milliseconds timeout) {
    if (unplugged_.load())
        return transferError("write", LIBUSB_ERROR_NO_DEVICE, endpoint_out_);
    std::vector<unsigned char> copy(bytes.begin(), bytes.end());
    int sent = 0;
    const int r =
        libusb_bulk_transfer(handle_, endpoint_out_, copy.data(), static_cast<int>(copy.size()),
                             &sent, static_cast<unsigned>(timeout.count()));
    if (r == LIBUSB_ERROR_TIMEOUT || (r == 0 && sent < static_cast<int>(copy.size()))) {
        return makeError(ErrorCategory::Timeout, "USB device " + id_.describe() +
                                                     " did not take the bytes in " +
                                                     std::to_string(timeout.count()) + " ms");
    }
    if (r != 0)
        return transferError("write", r, endpoint_out_);
    return {};
}

Result<std::size_t> LibusbCdcTransport::read(std::span<std::uint8_t> out,
                                             std::chrono::milliseconds timeout) {
    if (hotplug_registered_) {
        timeval zero{0, 0};
        libusb_handle_events_timeout_completed(context_, &zero, nullptr);
    }
    if (unplugged_.load())
        return transferError("read", LIBUSB_ERROR_NO_DEVICE, endpoint_in_);
    if (pending_.empty()) {
        // Whole packets only: a shorter buffer would overflow when the device sends a full one.
        std::vector<unsigned char> buf(in_packet_size_ * 8u);
        int got = 0;
        const int r =
            libusb_bulk_transfer(handle_, endpoint_in_, buf.data(), static_cast<int>(buf.size()),
                                 &got, static_cast<unsigned>(std::max<long>(timeout.count(), 1)));
        if (r != 0 && r != LIBUSB_ERROR_TIMEOUT)
            return transferError("read", r, endpoint_in_);
        pending_.assign(buf.begin(), buf.begin() + got);
    }
    const std::size_t n = std::min(out.size(), pending_.size());
    std::copy_n(pending_.begin(), n, out.begin());
    pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(n));
    return n;
}

}  // namespace microsteer::coils
