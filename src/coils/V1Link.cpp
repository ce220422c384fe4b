#include "V1Link.h"

namespace microsteer::coils {

namespace {

// Toward zero, like every command: a waveform within a limit stays within it on the wire.
v1::WaveformInfo waveformInfo(const CoilWaveform_A& w) {
    v1::WaveformInfo info;
    info.frequency_mHz = v1::toMillihertz(w.frequency_Hz);
    for (std::size_t k = 0; k < kCoilCount; ++k) {
        info.coils[k] = {v1::toMilliampsTowardZero(w.bias_A[k]),
                         v1::toMilliampsTowardZero(w.cos_A[k]),
                         v1::toMilliampsTowardZero(w.sin_A[k])};
    }
    return info;
}

}  // namespace

std::uint16_t V1Link::encode(LinkRequest request, const CoilCurrents_A& currents_A,
                             std::vector<std::uint8_t>& out) {
    const std::uint16_t seq = next_sequence_++;
    switch (request) {
        case LinkRequest::Hello:
            v1::appendFrame(out, seq, v1::MessageType::Hello);
            break;
        case LinkRequest::Arm:
            v1::appendFrame(out, seq, v1::MessageType::Arm);
            break;
        case LinkRequest::Disarm:
            v1::appendFrame(out, seq, v1::MessageType::Disarm);
            break;
        case LinkRequest::Heartbeat:
            v1::appendFrame(out, seq, v1::MessageType::Heartbeat);
            break;
        case LinkRequest::StatusRequest:
            v1::appendFrame(out, seq, v1::MessageType::StatusRequest);
            break;
        case LinkRequest::SetCurrents: {
            v1::Milliamps6 mA{};
            for (std::size_t i = 0; i < kCoilCount; ++i)
                mA[i] = v1::toMilliampsTowardZero(currents_A[i]);
            v1::appendFrame(out, seq, v1::MessageType::SetCurrents, v1::encodeCurrents(mA));
            break;
        }
        case LinkRequest::SetWaveform: {
            // The driver checked every term against the limits (<= 1000 A): always encodable.
            const auto payload = v1::encodeWaveformInfo(waveformInfo(staged_waveform_));
            v1::appendFrame(out, seq, v1::MessageType::SetWaveform,
                            payload.value_or(std::vector<std::uint8_t>{}));
            break;
        }
    }
    return seq;
}

void V1Link::decode(std::span<const std::uint8_t> bytes, std::vector<LinkEvent>& out) {
    frames_.clear();
    decoder_.feed(bytes, frames_);
    for (const v1::Frame& f : frames_) {
        LinkEvent e;
        e.sequence = f.sequence;
        switch (f.type) {
            case v1::MessageType::HelloReply:
                e.kind = LinkEvent::Kind::HelloReply;
                e.hello = v1::decodeHelloInfo(f.payload);
                if (!e.hello) {
                    ++bad_payloads_;
                    continue;
                }
                break;
            case v1::MessageType::Ack: {
                const auto a = v1::decodeAck(f.payload);
                if (!a) {
                    ++bad_payloads_;
                    continue;
                }
                e.kind = LinkEvent::Kind::Ack;
                e.sequence = a->sequence;
                e.about = a->type;
                break;
            }
            case v1::MessageType::Nack: {
                const auto n = v1::decodeNack(f.payload);
                if (!n) {
                    ++bad_payloads_;
                    continue;
                }
                e.kind = LinkEvent::Kind::Nack;
                e.sequence = n->sequence;
                e.about = n->type;
                e.reason = n->reason;
                break;
            }
            case v1::MessageType::Status: {
                const auto s = v1::decodeStatusInfo(f.payload);
                if (!s) {
                    ++bad_payloads_;
                    continue;
                }
                e.kind = LinkEvent::Kind::Status;
                for (std::size_t i = 0; i < kCoilCount; ++i) {
                    e.measured_A[i] = v1::fromMilliamps(s->measured_mA[i]);
                }
                e.temperature_C = s->temperature_cC / 100.0;
                e.fault_flags = s->fault_flags;
                e.armed = s->armed;
                break;
            }
            default:
                ++bad_payloads_;
                continue;  // a host-bound frame type we never expect
        }
        out.push_back(std::move(e));
    }
}

}  // namespace microsteer::coils
