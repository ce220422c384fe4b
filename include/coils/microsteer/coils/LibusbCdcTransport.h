#pragma once
// A CDC-ACM amplifier driven straight through libusb (no kernel tty): find it by VID:PID (and
// serial number), detach the kernel's cdc_acm driver, claim the control and data interfaces,
// send SET_LINE_CODING and SET_CONTROL_LINE_STATE (DTR|RTS), then bulk transfers with
// timeouts. Unplugging is reported as Disconnected (from the transfer status, and from a
// hotplug callback where libusb supports hotplug).

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "microsteer/coils/ByteTransport.h"

struct libusb_context;
struct libusb_device_handle;

namespace microsteer::coils {

struct UsbDeviceId {
    std::uint16_t vendor_id{0};
    std::uint16_t product_id{0};
    std::optional<std::string> serial;
    // "1234:5678" or "1234:5678:SERIAL" (hex ids).
    static Result<UsbDeviceId> parse(const std::string& text);
    std::string describe() const;
};

class LibusbCdcTransport final : public ByteTransport {
  public:
    static Result<std::unique_ptr<LibusbCdcTransport>> open(const UsbDeviceId& id,
                                                            std::uint32_t baud);
    LibusbCdcTransport();
    ~LibusbCdcTransport() override;

    Result<void> write(std::span<const std::uint8_t> bytes,
                       std::chrono::milliseconds timeout) override;
    Result<std::size_t> read(std::span<std::uint8_t> out,
                             std::chrono::milliseconds timeout) override;
    std::string describe() const override;
    // Called from libusb's hotplug callback (on this transport's thread, inside read()).
    void markUnplugged() { unplugged_.store(true); }

  private:
    Error transferError(const char* what, int code, std::uint8_t endpoint);
    // The steps of open(), in order; each fails with what it could not do.
    Result<void> openMatchingDevice();
    Result<void> findCdcInterfaces();
    Result<void> claimInterfaces();
    Result<void> setLineCodingAndDtr();
    void watchForUnplug();

    libusb_context* context_{nullptr};
    libusb_device_handle* handle_{nullptr};
    int control_interface_{-1};
    int data_interface_{-1};
    bool control_detached_{false};
    bool data_detached_{false};
    std::uint8_t endpoint_in_{0};
    std::uint8_t endpoint_out_{0};
    std::uint16_t in_packet_size_{64};
    int hotplug_handle_{0};
    bool hotplug_registered_{false};
    std::atomic<bool> unplugged_{false};
    std::vector<std::uint8_t> pending_;  // bulk IN bytes not yet handed out
    UsbDeviceId id_;
    std::uint32_t baud_{0};
};

}  // namespace microsteer::coils
