#include "microsteer/coils/SerialTransferProtocol.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>

#include "LittleEndian.h"
#include "microsteer/coils/Crc.h"
#include "microsteer/core/CurrentEncoding.h"

namespace microsteer::coils::serialtransfer {

namespace {

constexpr std::array<const char*, kFieldCount> kFieldNames{
    "amplitude",   "bx",         "by",    "bz",    "alpha", "gamma", "f",     "psi",   "gradient",
    "equal_field", "f_acoustic", "coil1", "coil2", "coil3", "coil4", "coil5", "coil6", "zero"};

std::string lower(std::string_view s) {
    std::string out(s);
    for (char& c : out)
        c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

std::string_view trim(std::string_view s) {
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front())))
        s.remove_prefix(1);
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back())))
        s.remove_suffix(1);
    return s;
}

}  // namespace

bool appendPacket(std::vector<std::uint8_t>& out, std::uint8_t id,
                  std::span<const std::uint8_t> payload) {
    if (payload.empty() || payload.size() > kMaxPayload)
        return false;
    std::vector<std::uint8_t> stuffed(payload.begin(), payload.end());
    std::uint8_t overhead = 0xFF;
    for (std::size_t i = 0; i < stuffed.size(); ++i) {
        if (stuffed[i] == kStartByte) {
            overhead = static_cast<std::uint8_t>(i);
            break;
        }
    }
    // Walk backwards: each 0x7E becomes the distance to the next one, the last one 0.
    std::size_t next = 0;
    bool have_next = false;
    for (std::size_t i = stuffed.size(); i-- > 0;) {
        if (stuffed[i] != kStartByte)
            continue;
        stuffed[i] = have_next ? static_cast<std::uint8_t>(next - i) : std::uint8_t{0};
        next = i;
        have_next = true;
    }
    out.push_back(kStartByte);
    out.push_back(id);
    out.push_back(overhead);
    out.push_back(static_cast<std::uint8_t>(stuffed.size()));
    out.insert(out.end(), stuffed.begin(), stuffed.end());
    out.push_back(crc8Poly9B(stuffed));
    out.push_back(kStopByte);
    return true;
}

std::vector<std::uint8_t> encodePacket(std::uint8_t id, std::span<const std::uint8_t> payload) {
    std::vector<std::uint8_t> out;
    appendPacket(out, id, payload);
    return out;
}

const char* toString(Field field) {
    const auto i = static_cast<std::size_t>(field);
    return i < kFieldNames.size() ? kFieldNames[i] : "?";
}

Layout Layout::standard() {
    Layout l;
    for (std::size_t i = 0; i <= static_cast<std::size_t>(Field::Coil6); ++i) {
        l.fields.push_back(static_cast<Field>(i));
    }
    return l;
}

Result<Layout> Layout::parse(std::string_view text) {
    Layout l;
    while (!text.empty()) {
        const std::size_t comma = text.find(',');
        const std::string name = lower(trim(text.substr(0, comma)));
        text = comma == std::string_view::npos ? std::string_view{} : text.substr(comma + 1);
        const auto it = std::find(kFieldNames.begin(), kFieldNames.end(), name);
        if (it == kFieldNames.end()) {
            return makeError(ErrorCategory::InvalidArgument,
                             "unknown SerialTransfer field '" + name +
                                 "' (use amplitude,bx,by,bz,alpha,gamma,f,psi,gradient,"
                                 "equal_field,f_acoustic,coil1..coil6,zero)");
        }
        l.fields.push_back(static_cast<Field>(it - kFieldNames.begin()));
    }
    if (l.fields.empty() || l.fields.size() * 4 > kMaxPayload) {
        return makeError(ErrorCategory::InvalidArgument,
                         "a SerialTransfer layout needs 1 to 63 fields");
    }
    return l;
}

std::string Layout::describe() const {
    std::string out;
    for (const Field f : fields) {
        if (!out.empty())
            out += ',';
        out += toString(f);
    }
    return out;
}

Layout Layout::main2() {
    return Layout{{Field::Bx, Field::By, Field::Bz, Field::Alpha, Field::Gamma, Field::Frequency,
                   Field::Psi, Field::FAcoustic, Field::Gradient, Field::EqualField}};
}

Result<void> validateFullScale(const CoilCurrents_A& full_scale_A, const std::string& source) {
    for (std::size_t i = 0; i < kCoilCount; ++i) {
        const double a = full_scale_A[i];
        if (!std::isfinite(a) || a <= 0.0) {
            return makeError(ErrorCategory::InvalidArgument,
                             source + ": the full-scale current of coil " + std::to_string(i) +
                                 " is " + std::to_string(a) +
                                 " A; it must be positive and finite (the current the coil "
                                 "carries at duty 1, docs/coils.md \"Duty cycle\")");
        }
    }
    return {};
}

namespace {

// Toward zero onto float32, so a duty is never above the ratio the limiter approved.
float dutyTowardZero(double current_A, double full_scale_A) {
    const double ratio = std::isfinite(current_A) ? current_A / full_scale_A : 0.0;
    // + 0.0f: a zero duty is +0, never -0 (bytes 00 00 00 80), as a host would send it.
    return static_cast<float>(quantiseTowardZero_A(CurrentEncoding::Float32, ratio)) + 0.0f;
}

}  // namespace

FieldValues dutiesForCurrents(const CoilCurrents_A& currents_A,
                              const CoilCurrents_A& full_scale_A) {
    FieldValues v{};
    for (std::size_t k = 0; k < kCoilCount; ++k) {
        const FirmwareCoil& coil = kFirmwareCoils[k];
        v[static_cast<std::size_t>(Field::Coil1) + k] =
            dutyTowardZero(coil.sign * currents_A[coil.channel], full_scale_A[coil.channel]);
    }
    return v;
}

FieldValues pairDutiesForCurrents(const CoilCurrents_A& currents_A,
                                  const CoilCurrents_A& full_scale_A) {
    // Each axis' pair duty: set2(Bx) and set4(-Bx) make +x with both host x channels positive.
    const auto pair = [&](std::size_t plus, std::size_t minus) {
        const double d =
            0.5 * (currents_A[plus] / full_scale_A[plus] + currents_A[minus] / full_scale_A[minus]);
        return static_cast<float>(
                   quantiseTowardZero_A(CurrentEncoding::Float32, std::isfinite(d) ? d : 0.0)) +
               0.0f;
    };
    FieldValues v{};
    v[static_cast<std::size_t>(Field::Bx)] = pair(0, 1);
    v[static_cast<std::size_t>(Field::By)] = pair(2, 3);
    v[static_cast<std::size_t>(Field::Bz)] = pair(4, 5);
    return v;
}

CoilCurrents_A hostChannelsFromFirmwareOrder(const CoilCurrents_A& firmware_order_A) {
    CoilCurrents_A host{};
    for (std::size_t k = 0; k < kCoilCount; ++k)
        host[kFirmwareCoils[k].channel] = kFirmwareCoils[k].sign * firmware_order_A[k];
    return host;
}

CoilCurrents_A firmwareOrderFromHostChannels(const CoilCurrents_A& host_A) {
    CoilCurrents_A firmware{};
    for (std::size_t k = 0; k < kCoilCount; ++k)
        firmware[k] = kFirmwareCoils[k].sign * host_A[kFirmwareCoils[k].channel];
    return firmware;
}

std::vector<std::uint8_t> encodeCommandPayload(const Layout& layout, const FieldValues& values) {
    std::vector<std::uint8_t> out;
    out.reserve(4 * layout.fields.size());
    for (const Field f : layout.fields) {
        le::putF32(out, f == Field::Zero ? 0.0f : values[static_cast<std::size_t>(f)]);
    }
    return out;
}

std::optional<FieldValues> decodeCommandPayload(const Layout& layout,
                                                std::span<const std::uint8_t> payload) {
    if (payload.size() != 4 * layout.fields.size())
        return std::nullopt;
    FieldValues v{};
    for (std::size_t i = 0; i < layout.fields.size(); ++i) {
        const float x = le::getF32(payload, 4 * i);
        if (!std::isfinite(x))
            return std::nullopt;
        if (layout.fields[i] != Field::Zero)
            v[static_cast<std::size_t>(layout.fields[i])] = x;
    }
    return v;
}

std::vector<std::uint8_t> encodeMeasured(const CoilCurrents_A& measured_A) {
    std::vector<std::uint8_t> out;
    for (const double a : measured_A)
        le::putF32(out, static_cast<float>(a));
    return out;
}

std::optional<CoilCurrents_A> decodeMeasured(std::span<const std::uint8_t> payload) {
    if (payload.size() != kMeasuredPayloadSize)
        return std::nullopt;
    CoilCurrents_A a{};
    for (std::size_t i = 0; i < kCoilCount; ++i) {
        const float x = le::getF32(payload, 4 * i);
        if (!std::isfinite(x))
            return std::nullopt;
        a[i] = x;
    }
    return a;
}

void Decoder::reset() {
    size_ = 0;
    in_garbage_ = false;
}

void Decoder::feed(std::span<const std::uint8_t> bytes, std::vector<Packet>& out) {
    for (const std::uint8_t b : bytes) {
        buffer_[size_++] = b;
        process(out);
    }
}

void Decoder::drop(std::size_t count) {
    std::memmove(buffer_.data(), buffer_.data() + count, size_ - count);
    size_ -= count;
}

void Decoder::dropAfterError(std::uint64_t& counter) {
    ++counter;
    ++stats_.discarded_bytes;
    in_garbage_ = true;
    drop(1);
}

void Decoder::process(std::vector<Packet>& out) {
    while (size_ > 0) {
        if (buffer_[0] != kStartByte) {
            if (!in_garbage_)
                ++stats_.garbage_runs;
            in_garbage_ = true;
            ++stats_.discarded_bytes;
            drop(1);
            continue;
        }
        if (size_ < kPreambleSize)
            return;
        const std::size_t length = buffer_[3];
        if (length == 0 || length > kMaxPayload) {
            dropAfterError(stats_.length_errors);
            continue;
        }
        const std::size_t total = kPreambleSize + length + kPostambleSize;
        if (size_ < total)
            return;
        const std::span<const std::uint8_t> stuffed(buffer_.data() + kPreambleSize, length);
        if (crc8Poly9B(stuffed) != buffer_[kPreambleSize + length]) {
            dropAfterError(stats_.crc_errors);
            continue;
        }
        if (buffer_[total - 1] != kStopByte) {
            dropAfterError(stats_.stop_errors);
            continue;
        }
        // Unstuff, following the chain from the overhead byte; a chain that leaves the
        // payload is malformed (the library would write past its buffer here).
        std::vector<std::uint8_t> payload(stuffed.begin(), stuffed.end());
        bool ok = true;
        std::size_t index = buffer_[2];
        if (index != 0xFF) {
            while (true) {
                if (index >= length) {
                    ok = false;
                    break;
                }
                const std::uint8_t delta = payload[index];
                payload[index] = kStartByte;
                if (delta == 0)
                    break;
                index += delta;
            }
        }
        if (!ok) {
            dropAfterError(stats_.stuffing_errors);
            continue;
        }
        out.push_back(Packet{buffer_[1], std::move(payload)});
        ++stats_.packets_ok;
        in_garbage_ = false;
        drop(total);
    }
}

}  // namespace microsteer::coils::serialtransfer
