// microsteer's amplifier firmware for the lab's Arduino Mega 2560 board (docs/firmware.md):
// protocol v1 with its 200 ms watchdog, limits and rolling-field generator (SET_WAVEFORM,
// rendered once a pass of the main loop), from the same portable code the host's
// emulator runs (src/amplifier/portable), on the lab's pins and H-bridges, plus the
// ATmega2560's hardware watchdog for a hung MCU. Plain avr-libc, no Arduino core.

#include "BoardConfig.h"
#include "MegaBoard.h"
#include "microsteer/amplifier/portable/HBridgeDrive.h"
#include "microsteer/amplifier/portable/LabBoardWiring.h"
#include "microsteer/amplifier/portable/V1Peer.h"

namespace portable = microsteer::amplifier::portable;

namespace microsteer {
namespace firmware {

namespace {

// More than a whole frame (73 bytes) and more than a pass's worth of input at 500000 baud
// (a pass takes about 1 ms: 50 bytes), so input is never throttled while the host keeps to
// what the link carries.
constexpr int kMaxBytesPerPass = 96;

portable::V1PeerConfig peerConfig() {
    portable::V1PeerConfig c = {};
    const char name[] = "microsteer-mega";
    for (size_t i = 0; i < sizeof name; ++i)
        c.firmware_name[i] = name[i];
    c.version_major = kVersionMajor;
    c.version_minor = kVersionMinor;
    c.version_patch = kVersionPatch;
    for (size_t i = 0; i < portable::kCoils; ++i) {
        // The PWM cannot deliver more than full scale, so that is the limit HELLO reports.
        c.limit_mA[i] = static_cast<int32_t>(kFullScale_A[i] * 1000.0);
        c.hello_max_current_mA[i] = c.limit_mA[i];
    }
    c.watchdog_us = kWatchdog_us;
    c.slew_A_per_s = kSlew_A_per_s;
    c.waveform_max_frequency_mHz = kWaveformMaxFrequency_mHz;
    return c;
}

// The peer's surroundings on the board: replies to the UART, STATUS from the ACS712 sensors
// (signed by the direction each bridge drives, as main_new_arduino does), no log (nobody reads
// one on the MCU; the host sees every state change in STATUS).
class BoardIo : public portable::V1PeerIo {
  public:
    explicit BoardIo(MegaBoard& board) : board_(board) {}

    void write(const uint8_t* bytes, size_t count) override { board_.write(bytes, count); }

    void measure(int32_t measured_mA[portable::kCoils], int16_t& temperature_cC) override {
        for (size_t ch = 0; ch < portable::kCoils; ++ch) {
            const uint8_t coil = portable::labCoilFor(ch).number;
            const double lab_A = portable::acs712Current_A(
                board_.sensorSum(coil), MegaBoard::kSensorSamples, drive_[ch].direction);
            measured_mA[ch] =
                portable::nearestMilliamps(portable::channelCurrentFromLab(ch, lab_A));
        }
        temperature_cC = 0;  // the board has no temperature sensor
    }

    void onEvent(portable::PeerEvent, int64_t, int64_t) override {}

    // The peer's outputs onto the bridges; the bridges are enabled only while armed.
    void drive(const portable::V1Peer& peer) {
        for (size_t ch = 0; ch < portable::kCoils; ++ch) {
            drive_[ch] = portable::labBridgeDriveFor(ch, peer.output_A(ch), kFullScale_A[ch]);
            board_.setBridge(portable::labCoilFor(ch).number, drive_[ch]);
        }
        board_.enableBridges(peer.armed());
    }

  private:
    MegaBoard& board_;
    portable::HBridgeDrive drive_[portable::kCoils] = {};
};

}  // namespace

}  // namespace firmware
}  // namespace microsteer

// A pure virtual called through a broken object: stop feeding the hardware watchdog, so the
// MCU resets with every pin high-impedance.
extern "C" void __cxa_pure_virtual() {
    for (;;) {
    }
}

int main() {
    using namespace microsteer::firmware;
    MegaBoard board;
    BoardIo io(board);
    portable::V1Peer peer(peerConfig(), io);
    io.drive(peer);
    for (;;) {
        board.kickHardwareWatchdog();
        const int64_t now_us = board.now_us();
        // A bounded share of the input per pass, so a host that sends faster than the replies
        // can leave (STATUS replies are 4.7 times their requests) cannot hold the loop here
        // past the hardware watchdog; the rest waits in the receive buffer, or is dropped there.
        uint8_t byte = 0;
        for (int n = 0; n < kMaxBytesPerPass && board.readByte(byte); ++n)
            peer.receive(&byte, 1, now_us);
        peer.tick(now_us);
        io.drive(peer);
        board.pollCurrentSensors();
    }
}
