#include "microsteer/coils/OpenAmplifier.h"

#include "microsteer/coils/LibusbCdcTransport.h"
#include "microsteer/coils/PosixSerialTransport.h"

namespace microsteer::coils {

Result<AmplifierSpec> AmplifierSpec::fromStrings(const std::string& device,
                                                 const std::string& protocol, std::uint32_t baud,
                                                 const std::string& layout) {
    AmplifierSpec spec;
    spec.device = device;
    auto p = parseWireProtocol(protocol);
    if (!p.ok())
        return p.error();
    spec.protocol = *p;
    spec.baud = baud;
    if (!layout.empty()) {
        auto l = serialtransfer::Layout::parse(layout);
        if (!l.ok())
            return l.error();
        spec.layout = *l;
    }
    if (!device.starts_with("tty:") && !device.starts_with("usb:")) {
        return makeError(ErrorCategory::InvalidArgument,
                         "bad coil device '" + device +
                             "': use tty:/dev/ttyACM0 or usb:VID:PID[:serial] (or sim)");
    }
    // The whole spec is checked here, before anything opens: a malformed one is the user's
    // typo, not a device that failed.
    if (device == "tty:") {
        return makeError(ErrorCategory::InvalidArgument,
                         "bad coil device 'tty:': it needs a path, e.g. tty:/dev/ttyACM0");
    }
    if (device.starts_with("usb:")) {
        if (Result<UsbDeviceId> id = UsbDeviceId::parse(device.substr(4)); !id)
            return makeError(ErrorCategory::InvalidArgument,
                             "bad coil device '" + device + "': " + id.error().message);
    }
    return spec;
}

std::uint32_t effectiveBaud(const AmplifierSpec& spec) {
    if (spec.baud != 0)
        return spec.baud;
    switch (spec.protocol) {
        case WireProtocol::V1:
            return kDefaultV1Baud;
        case WireProtocol::SerialTransfer:
            return serialtransfer::kDefaultBaud;
        case WireProtocol::SerialTransferMain2:
            return serialtransfer::kMain2Baud;
    }
    return kDefaultV1Baud;
}

serialtransfer::Layout effectiveLayout(const AmplifierSpec& spec) {
    if (spec.layout)
        return *spec.layout;
    return spec.protocol == WireProtocol::SerialTransferMain2 ? serialtransfer::Layout::main2()
                                                              : serialtransfer::Layout::standard();
}

Result<std::unique_ptr<AmplifierDriver>> openAmplifierDriver(const AmplifierSpec& spec) {
    if (isSerialTransfer(spec.protocol)) {
        if (Result<void> fs =
                serialtransfer::validateFullScale(spec.options.full_scale_A, "coils.full_scale_A");
            !fs)
            return fs.error();
    }
    const std::uint32_t baud = effectiveBaud(spec);
    AmplifierDriver::TransportFactory factory;
    if (spec.device.starts_with("tty:")) {
        const std::string path = spec.device.substr(4);
        if (path.empty()) {
            return makeError(ErrorCategory::InvalidArgument,
                             "tty: needs a path, e.g. tty:/dev/ttyACM0");
        }
        factory = [path, baud]() -> Result<std::unique_ptr<ByteTransport>> {
            auto t = PosixSerialTransport::open(path, baud);
            if (!t.ok())
                return t.error();
            return std::unique_ptr<ByteTransport>(std::move(t.value()));
        };
    } else if (spec.device.starts_with("usb:")) {
        auto id = UsbDeviceId::parse(spec.device.substr(4));
        if (!id.ok())
            return id.error();
        factory = [usb = *id, baud]() -> Result<std::unique_ptr<ByteTransport>> {
            auto t = LibusbCdcTransport::open(usb, baud);
            if (!t.ok())
                return t.error();
            return std::unique_ptr<ByteTransport>(std::move(t.value()));
        };
    } else {
        return makeError(
            ErrorCategory::InvalidArgument,
            "bad coil device '" + spec.device + "': use tty:/dev/ttyACM0 or usb:VID:PID[:serial]");
    }
    auto driver =
        std::make_unique<AmplifierDriver>(std::move(factory), spec.protocol, effectiveLayout(spec),
                                          spec.options, spec.device.substr(4));
    if (auto c = driver->waitConnected(spec.connect_timeout); !c.ok())
        return c.error();
    return driver;
}

Result<std::unique_ptr<CoilDriver>> openAmplifier(const AmplifierSpec& spec) {
    auto d = openAmplifierDriver(spec);
    if (!d.ok())
        return d.error();
    return std::unique_ptr<CoilDriver>(std::move(d.value()));
}

}  // namespace microsteer::coils
